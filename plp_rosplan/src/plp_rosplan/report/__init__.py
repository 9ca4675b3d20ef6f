"""What happened during an execution: the journal (JSON lines), the summary table and the timeline."""
