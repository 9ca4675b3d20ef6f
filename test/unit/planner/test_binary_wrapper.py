from plp_rosplan.planner import binary_wrapper
from plp_rosplan.planner.backends import Outcome, PlanningResult
from plp_rosplan.plans.plan_lines import read_planner_output

PLAN = "0.000: (goto_waypoint kenny wp0 wp2)  [2.000]\n2.001: (pick_parcel kenny letter wp2)  [1.000]\n"
FOUND = PlanningResult(Outcome.PLAN_FOUND, PLAN, "", "embedded tamer", 0.4)
NONE = PlanningResult(Outcome.NO_PLAN, "", "goal unreachable", "embedded tamer", 0.2)


def test_popf_output_reads_back_as_the_plan():
    text = binary_wrapper.popf_output(FOUND)
    assert text.startswith("; Plan found")
    assert read_planner_output(text).plan == PLAN


def test_ff_output_reads_back_as_the_same_actions():
    text = binary_wrapper.ff_output(FOUND)
    assert "ff: found legal plan as follows" in text
    assert "step    0: GOTO_WAYPOINT KENNY WP0 WP2" in text
    parsed = read_planner_output(text)
    assert parsed.solved
    assert [line.split(": ", 1)[1].split("  [")[0] for line in parsed.plan.splitlines()] == [
        "(goto_waypoint kenny wp0 wp2)",
        "(pick_parcel kenny letter wp2)",
    ]


def test_no_plan_is_not_read_as_solved():
    assert not read_planner_output(binary_wrapper.popf_output(NONE)).solved
    assert not read_planner_output(binary_wrapper.ff_output(NONE)).solved


def test_the_command_line_picks_the_format_and_exit_status(monkeypatch, tmp_path, capsys):
    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text("(define (domain d))")
    problem.write_text("(define (problem p) (:domain d))")
    asked = []
    monkeypatch.setattr(binary_wrapper, "plan_files", lambda d, p, limit: asked.append((d, p)) or FOUND)
    assert binary_wrapper.main(["/x/Metric-FF", "-o", str(domain), "-f", str(problem)]) == 0
    assert "ff: found legal plan" in capsys.readouterr().out
    assert binary_wrapper.main(["/x/popf", "-n", str(domain), str(problem)]) == 0
    assert "; Plan found" in capsys.readouterr().out
    assert asked == [(str(domain), str(problem))] * 2
    assert binary_wrapper.main(["/x/popf", "-n", str(domain), str(tmp_path / "missing.pddl")]) == 2
    assert "missing.pddl" in capsys.readouterr().err
    monkeypatch.setattr(binary_wrapper, "plan_files", lambda d, p, limit: NONE)
    assert binary_wrapper.main(["/x/popf", str(domain), str(problem)]) == 1
