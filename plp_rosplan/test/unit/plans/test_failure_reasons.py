"""How a failed action's feedback information reads in a dispatch's failure reason."""

import pytest

from plp_rosplan.plans.plan_model import describe_failure


@pytest.mark.parametrize(
    "information, text",
    [
        (
            [("reason", "gripper reports empty"), ("failure_mode", "cup_slipped")],
            "failure mode 'cup_slipped': gripper reports empty",
        ),
        # the PLP dispatchers' reasons already name the mode: it is not repeated
        (
            [("reason", "failure mode 'cup_slipped': (not (holding cup1))"), ("failure_mode", "cup_slipped")],
            "failure mode 'cup_slipped': (not (holding cup1))",
        ),
        (
            [("reason", "timeout: no termination within 12 s"), ("failure_mode", "timeout")],
            "timeout: no termination within 12 s",
        ),
        (
            [("reason", "the dispatch lacks parameter(s) ?cup"), ("failure_mode", "parameters")],
            "parameters: the dispatch lacks parameter(s) ?cup",
        ),
        (
            [
                ("reason", "progress measure at line 14 did not hold over 1 s: moving"),
                ("failure_mode", "progress_measure"),
            ],
            "progress measure at line 14 did not hold over 1 s: moving",
        ),
        ([("failure_mode", "maintained_condition")], "maintained condition"),
        ([("reason", "simulated failure")], "simulated failure"),
        ([("reason", "arm stalled"), ("joint", "elbow")], "arm stalled (joint: elbow)"),
        ([], ""),
    ],
)
def test_failure_information_in_words(information, text):
    assert describe_failure(information) == text
