"""The monitor ends a done_when_sent run as the dispatcher does: after the glue's settle time."""

from pathlib import Path

from plp_rosplan.monitor.monitor import Monitor
from plp_rosplan.monitor.tracker import Outcome
from plp_rosplan.plp.library_loader import load_library
from plp_rosplan.runs.truth import NoFacts

KINDS = Path(__file__).resolve().parents[2] / "fixtures" / "dispatch" / "kinds"


def test_a_command_that_answers_nothing_succeeds_unconfirmed_after_the_settle_time():
    library = load_library(KINDS)
    records = []
    monitor = Monitor(library, NoFacts(), records.append)
    plp = library.plps["pass_door"]
    monitor.trigger("pass_door", {plp.parameter("door"): "door1"}, 100.0, "/door/pass")
    monitor.tick(100.4)
    assert records == []
    monitor.tick(100.6)
    [record] = records
    assert record.outcome is Outcome.SUCCESS
    assert record.reason.startswith("done when sent: the command was published 0.5 s ago")
    assert "(unconfirmed: the module answers nothing (done_when_sent)" in record.reason
