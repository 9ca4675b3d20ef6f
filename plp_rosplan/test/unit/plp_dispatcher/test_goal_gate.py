"""Goals on their way to an action server: a cancel, or a newer goal, overtaking them."""

from plp_rosplan.plp_dispatcher.goal_gate import GoalGate


def test_a_cancel_that_overtakes_its_goal_withdraws_it():
    gate, sent, cancelled = GoalGate(), [], []
    gate.hand_over("/move_base", 1)
    gate.cancel("/move_base", lambda: cancelled.append(1))  # the goal's thread still waits
    assert gate.send("/move_base", 1, lambda: sent.append(1)) is False
    assert (sent, cancelled) == ([], [])


def test_a_cancel_after_the_send_cancels_the_sent_goal():
    gate, sent, cancelled = GoalGate(), [], []
    gate.hand_over("/move_base", 1)
    assert gate.send("/move_base", 1, lambda: sent.append(1)) is True
    gate.cancel("/move_base", lambda: cancelled.append(1))
    assert (sent, cancelled) == ([1], [1])


def test_a_goal_replaced_while_waiting_is_not_sent():
    gate, sent = GoalGate(), []
    gate.hand_over("/move_base", 1)
    gate.hand_over("/move_base", 2)
    assert gate.send("/move_base", 1, lambda: sent.append(1)) is False
    assert gate.send("/move_base", 2, lambda: sent.append(2)) is True
    assert sent == [2]
