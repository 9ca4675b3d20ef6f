"""The timeline picture: a Gantt chart of the executed actions, failed ones marked, replans shown."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # a file, never a window: the demo runs headless
import matplotlib.pyplot as plt

from plp_rosplan.report.journal import Journal

COLOURS = {
    "succeeded": "#3a8f3a",
    "failed": "#c0392b",
    "cancelled": "#999999",
    "precondition false": "#e67e22",
    "running": "#5dade2",
}


def draw_timeline(journal: Journal, path: Path, title: str = "Executed plan") -> Path:
    runs = journal.runs
    height = max(2.5, 0.4 * len(runs) + 1.5)
    figure, axes = plt.subplots(figsize=(11, height))
    for row, run in enumerate(runs):
        width = max(run.duration, 0.05)
        axes.barh(
            row,
            width,
            left=run.start,
            color=COLOURS.get(run.outcome, "#5dade2"),
            hatch="//" if run.outcome == "failed" else None,
            edgecolor="black",
            linewidth=0.5,
        )
        marker = "  FAILED" if run.outcome == "failed" else ""
        axes.text(run.start + width, row, f" {run.label}{marker}", va="center", fontsize=8)
    for replan in journal.replans():
        axes.axvline(replan["t"], color="#8e44ad", linestyle="--", linewidth=1)
        axes.text(replan["t"], -0.9, " replan", color="#8e44ad", fontsize=8)
    axes.set_yticks(range(len(runs)))
    axes.set_yticklabels([str(number) for number in range(1, len(runs) + 1)])
    axes.invert_yaxis()
    axes.set_ylim(len(runs) - 0.5 if runs else 0.5, -1.3)
    end = max([run.end or run.start for run in runs] + [1.0])
    axes.set_xlim(0, end * 1.45)
    axes.set_xlabel("time since start (s)")
    axes.set_ylabel("action")
    axes.set_title(title)
    handles = [plt.Rectangle((0, 0), 1, 1, color=colour) for colour in COLOURS.values()]
    axes.legend(handles, list(COLOURS), loc="upper right", fontsize=7)
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path
