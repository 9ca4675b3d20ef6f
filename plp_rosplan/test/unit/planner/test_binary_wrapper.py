import os
import signal
import subprocess
import sys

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


CRASH = PlanningResult(Outcome.CRASHED, "", "planner process killed by signal SIGSEGV", "embedded tamer", 0.1)


def test_a_crash_is_not_reported_as_unsolvable(monkeypatch, tmp_path, capsys):
    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text("(define (domain d))")
    problem.write_text("(define (problem p) (:domain d))")
    monkeypatch.setattr(binary_wrapper, "plan_files", lambda d, p, limit: CRASH)
    for program in ("/x/popf", "/x/ff"):
        arguments = (
            [program, str(domain), str(problem)]
            if program.endswith("popf")
            else [program, "-o", str(domain), "-f", str(problem)]
        )
        assert binary_wrapper.main(arguments) == 3
        output = capsys.readouterr()
        assert output.out == ""
        assert "no plan, and no proof there is none" in output.err
        assert "planner crashed" in output.err and "SIGSEGV" in output.err
    timed_out = PlanningResult(Outcome.TIMEOUT, "", "no plan within 60 s", "embedded tamer", 60.0)
    monkeypatch.setattr(binary_wrapper, "plan_files", lambda d, p, limit: timed_out)
    assert binary_wrapper.main(["/x/popf", str(domain), str(problem)]) == 124
    assert "Problem unsolvable" not in capsys.readouterr().out


def _wrapper_process(tmp_path, plan_files_source):
    """The popf wrapper in a process of its own, its planner replaced by ``plan_files_source``."""
    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text("(define (domain d))")
    problem.write_text("(define (problem p) (:domain d))")
    script = (
        "import sys, time\n"
        "from plp_rosplan.planner import binary_wrapper\n"
        "from plp_rosplan.planner.backends import Outcome, PlanningResult\n"
        f"{plan_files_source}\n"
        "binary_wrapper.plan_files = plan_files\n"
        f"sys.exit(binary_wrapper.main(['popf', {str(domain)!r}, {str(problem)!r}]))\n"
    )
    return subprocess.Popen(
        [sys.executable, "-c", script],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)},
    )


def test_a_closed_stdout_ends_the_wrapper_silently(tmp_path):
    process = _wrapper_process(
        tmp_path,
        "def plan_files(d, p, limit):\n"
        "    sys.stdin.readline()\n"
        f"    return PlanningResult(Outcome.PLAN_FOUND, {PLAN!r} * 2000, '', 'embedded tamer', 0.1)\n",
    )
    process.stdout.close()  # the reader gives up before the plan is written
    _, errors = process.communicate(b"go\n", timeout=60)
    assert process.returncode == 141
    assert errors == b""


def test_sigterm_ends_the_wrapper_and_its_search_by_the_signal(tmp_path):
    process = _wrapper_process(
        tmp_path,
        "from plp_rosplan.planner.forked import run_forked\n"
        "def search():\n"
        "    time.sleep(120)\n"
        "def plan_files(d, p, limit):\n"
        "    import os, threading\n"
        "    threading.Timer(0.5, lambda: print('searching', flush=True)).start()\n"
        "    return run_forked(search, 120.0, 'sleeper')\n",
    )
    assert process.stdout.readline() == b"searching\n"
    children = _children(process.pid)
    assert len(children) == 1
    process.send_signal(signal.SIGTERM)
    _, errors = process.communicate(timeout=60)
    assert process.returncode == -signal.SIGTERM
    assert errors == b""
    assert not os.path.exists(f"/proc/{children[0]}")


def _children(pid):
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as stat:
                    fields = stat.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry))
    return found
