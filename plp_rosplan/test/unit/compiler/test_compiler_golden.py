"""Golden files: the reference examples compiled in every form, byte for byte; and every compiled
output re-read by every reader (``--check``).

Regenerate the golden files after an intended change with
``python test/unit/compiler/test_compiler_golden.py`` and review the diff.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from compiler_support import COFFEE, FIXTURES, GOLDEN, REFERENCE, every_construct

from plp_rosplan.compiler.check import check_written
from plp_rosplan.compiler.compilation import (
    DOMAIN_FILE,
    PROBLEM_FILE,
    TEMPLATE_FILE,
    compile_library,
    write_outputs,
)
from plp_rosplan.compiler.options import CompileOptions, Mode
from plp_rosplan.pddl.reader import read_problem_file
from plp_rosplan.plp.library_loader import load_library

VARIANTS = {
    "nfo-temporal": CompileOptions(),
    "nfo-classical": CompileOptions(temporal=False),
    "po-temporal": CompileOptions(mode=Mode.PO),
    "po-classical": CompileOptions(mode=Mode.PO, temporal=False),
}
PROBLEMS = {
    True: FIXTURES / "compiler" / "gateway_problem.pddl",
    False: FIXTURES / "compiler" / "gateway_problem_classical.pddl",
}


def compile_into(library: Path, options: CompileOptions, out: Path, problem: Path | None) -> list[Path]:
    compilation = compile_library(load_library(library), options)
    assert compilation.ok, compilation.report.diagnostics
    user = read_problem_file(str(problem), compilation.domain) if problem else None
    return write_outputs(compilation, out, user)


def reference_outputs(variant: str, out: Path) -> list[Path]:
    options = VARIANTS[variant]
    return compile_into(REFERENCE, options, out, PROBLEMS[options.temporal] if options.po else None)


@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_reference_examples_match_the_golden_files(variant, tmp_path):
    written = reference_outputs(variant, tmp_path)
    expected = GOLDEN / variant
    assert sorted(p.name for p in written) == sorted(p.name for p in expected.iterdir())
    for path in written:
        assert path.read_bytes() == (expected / path.name).read_bytes(), (
            f"{variant}/{path.name} differs from the golden file"
        )


def test_compiling_twice_gives_the_same_bytes(tmp_path):
    first = reference_outputs("po-temporal", tmp_path / "first")
    second = reference_outputs("po-temporal", tmp_path / "second")
    assert [p.read_bytes() for p in first] == [p.read_bytes() for p in second]


@pytest.mark.parametrize("library", [REFERENCE, COFFEE], ids=["reference", "coffee"])
@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_every_reader_accepts_every_compiled_output(library, variant, tmp_path):
    options = VARIANTS[variant]
    problem = COFFEE / "problem.pddl" if library == COFFEE and options.temporal else None
    compile_into(library, options, tmp_path, problem)
    problems = [tmp_path / TEMPLATE_FILE] + ([tmp_path / PROBLEM_FILE] if options.po else [])
    assert check_written(tmp_path / DOMAIN_FILE, problems, classical=not options.temporal) == []


@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_every_reader_accepts_every_construct(variant, tmp_path):
    options = VARIANTS[variant]
    compilation = compile_library({p.name: p for p in every_construct()}, options)
    assert compilation.ok, compilation.report.diagnostics
    write_outputs(compilation, tmp_path)
    problems = [tmp_path / TEMPLATE_FILE] + ([tmp_path / PROBLEM_FILE] if options.po else [])
    assert check_written(tmp_path / DOMAIN_FILE, problems, classical=not options.temporal) == []
    requirements = set(compilation.domain.requirements)
    assert {
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":universal-preconditions",
        ":existential-preconditions",
        ":conditional-effects",
        ":numeric-fluents",
        ":action-costs",
        ":typing",
    } <= requirements


def test_the_check_reports_what_a_reader_rejects(tmp_path):
    (tmp_path / DOMAIN_FILE).write_text(
        "(define (domain d) (:predicates (p)) (:action a :parameters () :precondition (q) :effect (p)))\n"
    )
    (tmp_path / TEMPLATE_FILE).write_text("(define (problem t) (:domain d) (:init) (:goal (and)))\n")
    rejections = check_written(tmp_path / DOMAIN_FILE, [tmp_path / TEMPLATE_FILE], classical=True)
    assert rejections[0].startswith("plp_rosplan PDDL reader: ")
    assert "'q'" in rejections[0]
    assert any(r.startswith("unified-planning PDDL reader: ") for r in rejections)


def regenerate() -> None:
    for variant in VARIANTS:
        folder = GOLDEN / variant
        folder.mkdir(parents=True, exist_ok=True)
        for stale in folder.iterdir():
            stale.unlink()
        for path in reference_outputs(variant, folder):
            print(path)


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "src"))
    regenerate()
