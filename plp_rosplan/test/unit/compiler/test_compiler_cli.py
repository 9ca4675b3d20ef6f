"""`plp compile`: files written, the report, exit statuses, --check."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from compiler_support import COFFEE, REFERENCE

from plp_rosplan.cli import build_parser, run
from plp_rosplan.compiler.options import CompileOptions, Mode, compile_options

FINDING = re.compile(r"^  (?P<file>[^:]+\.xml):(?P<line>\d+): warning: .+$")


def test_compile_writes_the_domain_and_template_and_reports_located_findings(tmp_path, capsys):
    out = tmp_path / "out"
    assert run(["compile", str(REFERENCE), "-o", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["domain.pddl", "problem_template.pddl"]
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "plp compile: 2 durative action(s), NFO mode"
    assert lines[1] == "  observe_gateway (observe): 8 s, p = 0.4275, cost 850"
    assert lines[2] == "  walk_through_gateway (achieve): 10 s, p = 0.475, cost 744"
    findings = [line for line in lines if FINDING.match(line)]
    assert len(findings) == 9
    assert any(
        "walk_through_gateway.xml:81: warning: condition 'arm_moving = FALSE' "
        "(arm_not_moving) is monitored at run time" in line
        for line in findings
    )
    assert "(:goal (and))" in (out / "problem_template.pddl").read_text()


def test_po_mode_writes_the_knowledge_problem_and_assumptions(tmp_path, capsys):
    out = tmp_path / "out"
    problem = COFFEE / "problem.pddl"
    assert (
        run(
            [
                "compile",
                str(COFFEE),
                "-o",
                str(out),
                "--mode",
                "po",
                "--problem",
                str(problem),
                "--assume",
                "person_at=false",
            ]
        )
        == 0
    )
    assert sorted(p.name for p in out.iterdir()) == [
        "assumptions.json",
        "domain.pddl",
        "problem.pddl",
        "problem_template.pddl",
    ]
    assert '"reason": "set by --assume"' in (out / "assumptions.json").read_text()


def test_check_rereads_the_output(tmp_path, capsys):
    assert run(["compile", str(REFERENCE), "-o", str(tmp_path), "--classical", "--check"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "check: every reader accepts the output"


def test_a_plp_error_writes_nothing_and_exits_1(tmp_path, capsys):
    library = tmp_path / "plps"
    library.mkdir()
    for name, arity in (("one", '<field value="a"/>'), ("two", '<field value="a"/><field value="a"/>')):
        (library / f"{name}.xml").write_text(
            f'<plps:achieve_plp xmlns:plps="PLP-schemas" name="{name}" version="1"><parameters>'
            f'<execution_parameters><param name="a"/></execution_parameters></parameters>'
            f'<achievement_goal><predicate_condition name="at">{arity}</predicate_condition>'
            f"</achievement_goal></plps:achieve_plp>"
        )
    out = tmp_path / "out"
    assert run(["compile", str(library), "-o", str(out)]) == 1
    printed = capsys.readouterr().out
    assert "two.xml:1: error: predicate 'at' takes 2 argument(s) here but 1 at one.xml:1" in printed
    assert printed.splitlines()[-1] == "plp compile: nothing written: fix the errors above"
    assert not out.exists()


def test_an_unloadable_plp_is_reported_with_its_line_and_nothing_written(tmp_path, capsys):
    library = tmp_path / "plps"
    library.mkdir()
    (library / "bad.xml").write_text(
        '<plps:achieve_plp xmlns:plps="PLP-schemas" name="bad">'
        '<success_probability><probability value="2"/>'
        "</success_probability></plps:achieve_plp>"
    )
    assert run(["compile", str(library), "-o", str(tmp_path / "out")]) == 1
    printed = capsys.readouterr().out
    assert "bad.xml:1: error: probability 2 is outside [0, 1]" in printed
    assert not (tmp_path / "out").exists()


def test_assume_is_refused_outside_po_mode(tmp_path, capsys):
    assert run(["compile", str(REFERENCE), "-o", str(tmp_path), "--assume", "at=true"]) == 1
    assert "--assume is for --mode po" in capsys.readouterr().out


def test_a_users_problem_is_completed_with_the_templates_locks_cost_and_metric(tmp_path, capsys):
    mine = tmp_path / "mine.pddl"
    mine.write_text(
        "(define (problem mine) (:domain plp_domain) (:objects a b g)\n"
        "  (:init (at a) (connected a b g) (idle_observe_gateway))\n"
        "  (:goal (and (at b))))\n"
    )
    out = tmp_path / "out"
    assert run(["compile", str(REFERENCE), "-o", str(out), "--problem", str(mine), "--check"]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "check: every reader accepts the output"
    text = (out / "problem.pddl").read_text()
    assert text == (
        "(define (problem mine)\n  (:domain plp_domain)\n  (:objects\n    a b g\n  )\n"
        "  (:init\n    (at a)\n    (connected a b g)\n    (idle_observe_gateway)\n"
        "    (free_robot_wheels)\n    (idle_walk_through_gateway)\n"
        "    (= (total-cost) 0)\n  )\n  (:goal (and\n    (at b)\n  ))\n"
        "  (:metric minimize (total-cost))\n)\n"
    )


def test_a_users_problem_naming_an_unknown_predicate_is_refused_with_its_line(tmp_path, capsys):
    mine = tmp_path / "mine.pddl"
    mine.write_text(
        "(define (problem mine) (:domain plp_domain) (:objects a)\n"
        "  (:init (at a)\n   (flying a))\n  (:goal (and)))\n"
    )
    assert run(["compile", str(REFERENCE), "-o", str(tmp_path / "out"), "--problem", str(mine)]) == 1
    printed = capsys.readouterr().out.splitlines()[-1]
    assert printed.startswith(f"plp compile: {mine}:3: ") and "flying" in printed
    assert not (tmp_path / "out").exists()


def test_a_problem_for_another_domain_is_refused(tmp_path, capsys):
    problem = tmp_path / "other.pddl"
    problem.write_text("(define (problem p) (:domain other) (:init) (:goal (and)))\n")
    assert (
        run(
            [
                "compile",
                str(REFERENCE),
                "-o",
                str(tmp_path / "out"),
                "--mode",
                "po",
                "--problem",
                str(problem),
            ]
        )
        == 1
    )
    assert "the problem is for domain 'other' but the domain read is 'plp_domain'" in capsys.readouterr().out
    assert not (tmp_path / "out").exists()


def _program(*arguments):
    """``plp`` as a program (its own process, as users run it), with what it printed and its status."""
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[3] / "src"))
    return subprocess.run(
        [sys.executable, "-m", "plp_rosplan.cli", *arguments], capture_output=True, text=True, env=env
    )


def test_the_program_prints_its_whole_report_and_exits_with_its_status(tmp_path, capsys):
    out = tmp_path / "out"
    assert run(["compile", str(REFERENCE), "-o", str(out)]) == 0
    in_process = capsys.readouterr().out
    done = _program("compile", str(REFERENCE), "-o", str(out))
    assert (done.returncode, done.stdout, done.stderr) == (0, in_process, "")
    assert done.stdout.endswith(f"(6 loader warning(s): 'plp validate {REFERENCE}' lists them)\n")
    refused = _program("compile", str(REFERENCE), "-o", str(out), "--assume", "p=true")
    assert (refused.returncode, refused.stdout) == (1, "plp compile: --assume is for --mode po\n")


def _compile_options_help(command: str) -> str:
    """The help of ``plp COMMAND`` from its first compile option to the end (the group comes last)."""
    subcommands = next(a for a in build_parser(command)._actions if a.dest == "command")
    help_text = subcommands.choices[command].format_help()
    return help_text[help_text.index("  --mode {nfo,po}") :]


def test_compile_and_generate_list_the_compile_options_with_the_same_help():
    compile_help, generate_help = _compile_options_help("compile"), _compile_options_help("generate")
    for flag in ("--mode {nfo,po}", "--classical", "--no-numeric", "--domain-name NAME"):
        assert f"  {flag}" in compile_help
    assert "the domain's name (default: plp_domain)" in compile_help
    assert compile_help == generate_help


@pytest.mark.parametrize(
    "flags, expected",
    [
        ([], CompileOptions()),
        (
            ["--mode", "po", "--classical", "--no-numeric", "--domain-name", "house"],
            CompileOptions(Mode.PO, temporal=False, numeric=False, domain_name="house"),
        ),
        (["--no-numeric"], CompileOptions(numeric=False)),
    ],
)
def test_compile_and_generate_build_the_same_compile_options_from_the_same_flags(flags, expected):
    built = [
        compile_options(build_parser(command).parse_args([command, "plps", "-o", "out", *flags]))
        for command in ("compile", "generate")
    ]
    assert built == [expected, expected]
