#!/usr/bin/env python3
"""Compiler benchmark: ``plp compile`` of 1,000 PLPs, as a user runs it.

Two libraries of 1,000 PLPs each are written into a temporary folder:

- generated: PLP files of every kind (achieve, observe a parameter, observe a condition, maintain,
  detect, some repeat, some with exclusive resources, numeric fluents and conditional tables);
- reference: 1,000 renamed copies of the reference ``walk_through_gateway`` PLP and its glue file,
  whose runtime and probability expressions are the long ones real PLPs have (the same few texts
  in every copy, which is what a library of similar modules looks like).

For each, the whole command (a fresh ``python -m plp_rosplan.cli compile`` process: start-up, loading
and checking, compiling, writing) is timed for temporal NFO, classical NFO and temporal PO output,
without ``--check``.  To show where the time goes, the command's steps (imports, loading and
checking with one process and with one per core, compiling, writing) are also timed one by one in
a fresh process.  Prints a table of the times and their ratio to the 2 s target; it never passes or
fails.
"""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "plp_rosplan"  # the catkin package
sys.path.insert(0, str(ROOT / "src"))
REFERENCE = ROOT / "test" / "fixtures" / "reference" / "plp-examples"
REFERENCE_PLP = "walk_through_gateway"

PLPS = 1_000
ROOMS = 40
BUDGET = 2.0
RUNS = 3

HEADER = '<?xml version="1.0" encoding="utf-8"?>\n'


def _params(*names_types: tuple[str, str]) -> str:
    return "".join(f'<param name="{n}" type="{t}"/>' for n, t in names_types)


def _runtime(i: int) -> str:
    return (
        f'<runtime_given_success><distribution><uniform><lower_bound value="{1 + i % 5}"/>'
        f'<upper_bound value="{3 + i % 5 + i % 3}"/></uniform></distribution>'
        f"</runtime_given_success>"
    )


def _achieve(i: int) -> str:
    here, there = f"at_{i % ROOMS}", f"at_{(i + 1) % ROOMS}"
    repeat = '<repeat period="2"/>' if i % 25 == 0 else ""
    return (
        f'<plps:achieve_plp xmlns:plps="PLP-schemas" name="move_{i}" version="1">{repeat}'
        f"<parameters><execution_parameters>{_params(('from', 'room'), ('to', 'room'))}"
        f'</execution_parameters><input_parameters><param name="map_{i % 10}"/>'
        f'<param name="battery"/></input_parameters><non_observable>'
        f'<param name="clear_path"/></non_observable></parameters>'
        f'<required_resources><resource name="base"><status type="exclusive"/></resource>'
        f"</required_resources>"
        f'<preconditions><predicate_condition name="{here}"><field value="from"/>'
        f'</predicate_condition><formula_condition key_description="charged">'
        f'<expression value="battery"/><operator type="greater"/><expression value="10"/>'
        f"</formula_condition></preconditions>"
        f'<side_effects><not_effect><predicate_effect name="{here}"><field value="from"/>'
        f'</predicate_effect></not_effect><assignment_effect key_description="drain">'
        f'<param name="battery"/><expression value="battery - 1"/></assignment_effect>'
        f"</side_effects>"
        f'<achievement_goal><predicate_condition name="{there}"><field value="to"/>'
        f"</predicate_condition></achievement_goal>"
        f"<success_probability><conditional_probability><formula_condition "
        f'key_description="clear"><expression value="clear_path"/><operator type="="/>'
        f'<expression value="TRUE"/></formula_condition><probability value="0.9"/>'
        f"</conditional_probability><conditional_probability><formula_condition "
        f'key_description="blocked"><expression value="clear_path"/><operator type="="/>'
        f'<expression value="FALSE"/></formula_condition><probability value="0.2"/>'
        f"</conditional_probability></success_probability>{_runtime(i)}"
        f"</plps:achieve_plp>"
    )


def _observe_parameter(i: int) -> str:
    return (
        f'<plps:observe_plp xmlns:plps="PLP-schemas" name="map_room_{i}" version="1">'
        f"<parameters><execution_parameters>{_params(('room', 'room'))}</execution_parameters>"
        f'<output_parameters><param name="map_{i % 10}"/></output_parameters></parameters>'
        f'<preconditions><predicate_condition name="at_{i % ROOMS}"><field value="room"/>'
        f"</predicate_condition></preconditions>"
        f'<observation_goal_parameter><param name="map_{i % 10}"/></observation_goal_parameter>'
        f'<failure_to_observe_probability><probability value="0.05"/>'
        f"</failure_to_observe_probability>{_runtime(i)}</plps:observe_plp>"
    )


def _observe_condition(i: int) -> str:
    return (
        f'<plps:observe_plp xmlns:plps="PLP-schemas" name="look_{i}" version="1">'
        f"<parameters><execution_parameters>{_params(('room', 'room'))}</execution_parameters>"
        f'</parameters><required_resources><resource name="camera"><status type="exclusive"/>'
        f"</resource></required_resources>"
        f'<observation_goal_condition result_parameter_name="seen_{i % 10}">'
        f'<predicate_condition name="clear_{i % ROOMS}"><field value="room"/>'
        f"</predicate_condition></observation_goal_condition>"
        f'<failure_to_observe_probability><probability value="0.1"/>'
        f"</failure_to_observe_probability>{_runtime(i)}</plps:observe_plp>"
    )


def _maintain(i: int) -> str:
    initially = "<initially_true/>" if i % 2 else "<initially_false/>"
    return (
        f'<plps:maintain_plp xmlns:plps="PLP-schemas" name="keep_{i}" version="1">'
        f"<parameters><execution_parameters>{_params(('room', 'room'))}</execution_parameters>"
        f'</parameters><maintained_condition><predicate_condition name="lit_{i % ROOMS}">'
        f'<field value="room"/></predicate_condition>{initially}</maintained_condition>'
        f'<success_probability><probability value="0.97"/></success_probability>{_runtime(i)}'
        f"</plps:maintain_plp>"
    )


def _detect(i: int) -> str:
    return (
        f'<plps:detect_plp xmlns:plps="PLP-schemas" name="spot_{i}" version="1">'
        f"<parameters><execution_parameters>{_params(('room', 'room'))}</execution_parameters>"
        f'</parameters><detection_goal result_parameter_name="person_{i % 10}">'
        f'<predicate_condition name="person_{i % ROOMS}"><field value="room"/>'
        f"</predicate_condition></detection_goal>"
        f'<success_prob_given_condition><probability value="0.8"/>'
        f"</success_prob_given_condition></plps:detect_plp>"
    )


KINDS = (
    _achieve,
    _achieve,
    _achieve,
    _achieve,
    _achieve,
    _observe_parameter,
    _observe_parameter,
    _observe_condition,
    _maintain,
    _detect,
)


def write_library(folder: Path) -> None:
    for i in range(PLPS):
        (folder / f"plp_{i:04d}.xml").write_text(HEADER + KINDS[i % len(KINDS)](i), encoding="utf-8")


def write_reference_copies(folder: Path) -> None:
    """1,000 copies of the reference PLP, each named apart and paired with its own glue file."""
    plp = (REFERENCE / f"{REFERENCE_PLP}.xml").read_text(encoding="utf-8-sig")
    glue = (REFERENCE / f"{REFERENCE_PLP}_glue.xml").read_bytes()
    for i in range(PLPS):
        name = f"{REFERENCE_PLP}_{i:04d}"
        copy = plp.replace(f'name="{REFERENCE_PLP}"', f'name="{name}"', 1).replace(
            f'glue_file_location="{REFERENCE_PLP}_glue.xml"', f'glue_file_location="{name}_glue.xml"', 1
        )
        (folder / f"{name}.xml").write_text(copy, encoding="utf-8")
        (folder / f"{name}_glue.xml").write_bytes(glue)


def time_command(library: Path, out: Path, *flags: str) -> tuple[float, float]:
    """Median wall and processor seconds of the command; on a busy machine the processor time is
    what it would take alone (the command runs on one core)."""
    walls, processors = [], []
    for _ in range(RUNS):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        started = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "plp_rosplan.cli", "compile", str(library), "-o", str(out), *flags],
            check=True,
            stdout=subprocess.DEVNULL,
            env={"PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin"},
        )
        walls.append(time.perf_counter() - started)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        processors.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
    return statistics.median(walls), statistics.median(processors)


OUTPUTS = (
    ("temporal NFO", ()),
    ("classical NFO", ("--classical",)),
    ("temporal PO", ("--mode", "po")),
)


# One run of the command's steps in a fresh process, each timed: what the table's times are made of.
BREAKDOWN = """
import gc, json, sys, time
clock = time.perf_counter
started = clock()
gc.disable()  # as the command runs
from plp_rosplan.cli import build_parser
build_parser()
from plp_rosplan.compiler.compilation import compile_library, write_outputs
from plp_rosplan.compiler.compile_command import summary
from plp_rosplan.plp.library_loader import survey
library_folder, out, workers = sys.argv[1], sys.argv[2], int(sys.argv[3])
imported = clock()
library, diagnostics = survey([library_folder], workers=workers)
loaded = clock()
compilation = compile_library(library)
compiled = clock()
report = summary(compilation)
write_outputs(compilation, out)
written = clock()
print(json.dumps({
    "plps": len(library.plps), "findings": len(compilation.report.diagnostics) + len(diagnostics),
    "imports": imported - started, "loading": loaded - imported, "compiling": compiled - loaded,
    "writing": written - compiled,
}))
"""


def breakdown(label: str, library: Path, out: Path) -> None:
    """Where the time of a temporal NFO run goes, loading with one process and with as many as
    the command uses (one per core)."""
    cores = len(os.sched_getaffinity(0))
    for workers in sorted({1, cores}):
        done = subprocess.run(
            [sys.executable, "-c", BREAKDOWN, str(library), str(out), str(workers)],
            check=True,
            capture_output=True,
            text=True,
            env={"PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin"},
        )
        times = json.loads(done.stdout)
        print(
            f"{label}: {times['plps']} PLPs, {times['findings']} findings; loading with {workers} "
            f"process(es): imports {times['imports']:.2f} s, loading and checking {times['loading']:.2f} s, "
            f"compiling {times['compiling']:.2f} s, report and writing {times['writing']:.2f} s"
        )


def main() -> None:
    with tempfile.TemporaryDirectory() as temporary:
        out = Path(temporary) / "out"
        libraries = {
            "generated": Path(temporary) / "generated",
            f"{REFERENCE_PLP} x{PLPS}": Path(temporary) / "reference",
        }
        for folder in libraries.values():
            folder.mkdir()
        write_library(libraries["generated"])
        write_reference_copies(libraries[f"{REFERENCE_PLP} x{PLPS}"])
        for label, library in libraries.items():
            breakdown(label, library, out)
        rows = [
            (label, output, *time_command(library, out, *flags))
            for label, library in libraries.items()
            for output, flags in OUTPUTS
        ]
    width = max(len(label) for label in libraries)
    print(f"\nplp compile of {PLPS:,} PLPs in a fresh process (median of {RUNS} runs)")
    print(f"{'library':<{width}}  {'output':<13}  {'wall s':>6}  {'cpu s':>6}  {'target':>6}  {'ratio':>5}")
    for label, output, wall, processor in rows:
        print(
            f"{label:<{width}}  {output:<13}  {wall:>6.2f}  {processor:>6.2f}  {BUDGET:>6.1f}  "
            f"{wall / BUDGET:>5.2f}{'' if wall <= BUDGET else '  over target'}"
        )


if __name__ == "__main__":
    main()
