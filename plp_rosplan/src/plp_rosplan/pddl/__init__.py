"""The PDDL we read and write: a typed model, a fast reader and one writer."""
