"""Loading PLP and glue files: one file, one pair, or a whole library folder.

Every ``check_*`` function returns the model (None when there is any error) and all the diagnostics
of the file; every ``load_*`` function returns the model or raises one :class:`PLPError` listing
every problem, so a PLP is never half-loaded.  A PLP's glue file is its ``glue_file_location``
(relative to the PLP file) or, failing that, ``<name>_glue.xml`` beside it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping

from lxml import etree

from plp_rosplan.plp.checks import check_plp_model
from plp_rosplan.plp.diagnostics import Diagnostic, DiagnosticSink, PLPError, has_errors
from plp_rosplan.plp.glue import Glue, check_against_plp, read_glue
from plp_rosplan.plp.model import PLP
from plp_rosplan.plp.reader import read_plp
from plp_rosplan.plp.xmlio import GLUE_ROOT, SCHEMA_OF_ROOT, local_name, read_document


def check_plp(path: str | Path) -> tuple[PLP | None, list[Diagnostic]]:
    """Reads and checks one PLP file (without its glue)."""
    path = Path(path)
    sink = DiagnosticSink(path)
    document = read_document(path, sink)
    if document is not None and document.kind == GLUE_ROOT:
        sink.error(document.root.sourceline or 0, "this is a glue file, not a PLP")
        document = None
    if document is None:
        return None, sorted(sink.diagnostics)
    plp = read_plp(document, sink)
    check_plp_model(plp, sink)
    return (None if sink.has_errors else plp), sorted(sink.diagnostics)


def check_glue(path: str | Path, plp: PLP | None = None, *,
               check_imports: bool = False) -> tuple[Glue | None, list[Diagnostic]]:
    """Reads and checks one glue file, against its PLP when given."""
    path = Path(path)
    sink = DiagnosticSink(path)
    document = read_document(path, sink)
    if document is not None and document.kind != GLUE_ROOT:
        sink.error(document.root.sourceline or 0, f"this is a {document.kind}, not a glue file")
        document = None
    if document is None:
        return None, sorted(sink.diagnostics)
    glue = read_glue(document, sink, check_imports=check_imports)
    if plp is not None:
        check_against_plp(glue, plp, sink)
    return (None if sink.has_errors else glue), sorted(sink.diagnostics)


def load_plp(path: str | Path) -> PLP:
    """The PLP in ``path``; raises :class:`PLPError` listing every problem if it has any error."""
    plp, diagnostics = check_plp(path)
    if plp is None:
        raise PLPError(diagnostics)
    return plp


def load_glue(path: str | Path, plp: PLP | None = None, *, check_imports: bool = False) -> Glue:
    """The glue in ``path`` (checked against ``plp`` when given); raises :class:`PLPError`."""
    glue, diagnostics = check_glue(path, plp, check_imports=check_imports)
    if glue is None:
        raise PLPError(diagnostics)
    return glue


def glue_candidates(plp: PLP) -> list[Path]:
    """Where the glue of ``plp`` may be, in the order they are tried."""
    folder = plp.source.parent if plp.source is not None else Path(".")
    candidates = [folder / plp.glue_file_location] if plp.glue_file_location else []
    return [*candidates, folder / f"{plp.name}_glue.xml"]


def find_glue(plp: PLP) -> Path | None:
    return next((p for p in glue_candidates(plp) if p.is_file()), None)


@dataclass(frozen=True)
class Library:
    """PLPs by name, the glue of each PLP that has one, and the warnings found while loading."""

    plps: Mapping[str, PLP] = field(default_factory=dict)
    glues: Mapping[str, Glue] = field(default_factory=dict)
    diagnostics: tuple[Diagnostic, ...] = ()

    def glue_for(self, plp_name: str) -> Glue | None:
        return self.glues.get(plp_name)


def _root_kind(path: Path) -> str | None:
    """The root element name, if the file looks like a PLP or glue file (or is broken XML)."""
    try:
        for _, element in etree.iterparse(str(path), events=("start",), resolve_entities=False,
                                          no_network=True, load_dtd=False):
            return local_name(element) if local_name(element) in SCHEMA_OF_ROOT else None
    except etree.XMLSyntaxError:
        return "broken"
    return None


def _files(paths: Iterable[str | Path]) -> list[tuple[Path, str | None]]:
    """Each file to check once, with its root kind; folders keep only PLP and glue files."""
    found: dict[Path, tuple[Path, str | None]] = {}
    for given in map(Path, paths):
        if given.is_dir():
            for candidate in sorted(given.rglob("*.xml")):
                kind = _root_kind(candidate)
                if kind is not None:
                    found.setdefault(candidate.resolve(), (candidate, kind))
        else:
            found.setdefault(given.resolve(), (given, _root_kind(given) if given.is_file() else None))
    return list(found.values())


def survey(paths: Iterable[str | Path], *,
           check_imports: bool = False) -> tuple[Library, list[Diagnostic]]:
    """Checks every PLP and glue file in ``paths`` (files or folders), pairing PLPs with their glue.

    Returns the library of what loaded and every diagnostic, sorted by file and line.  Folders are
    searched recursively for ``*.xml`` files whose root is a PLP or glue element.
    """
    paths = [Path(p) for p in paths]
    diagnostics: list[Diagnostic] = []
    for missing in (p for p in paths if not p.exists()):
        sink = DiagnosticSink(missing)
        sink.error(0, "no such file or folder")
        diagnostics += sink.diagnostics
    plps: dict[str, PLP] = {}
    glues: dict[str, Glue] = {}
    files = _files(p for p in paths if p.exists())
    glue_files = [path for path, kind in files if kind == GLUE_ROOT]
    paired: set[Path] = set()
    for path in (path for path, kind in files if kind != GLUE_ROOT):
        plp, found = check_plp(path)
        diagnostics += found
        if plp is None:
            continue
        if plp.name in plps:
            duplicate = DiagnosticSink(path)
            duplicate.error(plp.line, f"a second PLP named '{plp.name}' (the first is in "
                                      f"{plps[plp.name].source}); PLP names must be unique")
            diagnostics += duplicate.diagnostics
            continue
        plps[plp.name] = plp
        glue_path = find_glue(plp)
        diagnostics += _glue_location_warnings(plp, glue_path)
        if glue_path is not None:
            paired.add(glue_path.resolve())
            glue, found = check_glue(glue_path, plp, check_imports=check_imports)
            diagnostics += found
            if glue is not None:
                glues[plp.name] = glue
    for path in glue_files:
        if path.resolve() not in paired:
            diagnostics += check_glue(path, check_imports=check_imports)[1]
    unique = sorted(set(diagnostics))
    return Library(plps, glues, tuple(d for d in unique if not d.is_error)), unique


def _glue_location_warnings(plp: PLP, glue_path: Path | None) -> list[Diagnostic]:
    sink = DiagnosticSink(plp.source or plp.name)
    named = glue_candidates(plp)[0]
    if plp.glue_file_location and glue_path != named:
        sink.warning(plp.line, f"glue_file_location '{plp.glue_file_location}' does not exist "
                               f"(looked for {named})")
    if glue_path is None:
        looked = " or ".join(str(p) for p in dict.fromkeys(glue_candidates(plp)))
        unmapped = ", ".join(str(p.ref) for p in plp.execution_parameters)
        consequence = f"its execution parameters ({unmapped}) have no mapping" if unmapped \
            else "nothing says how to start the module"
        sink.warning(plp.line, f"no glue file for {plp.name} (looked for {looked}): {consequence}")
    return sink.diagnostics


def load_library(directory: str | Path, *, check_imports: bool = False) -> Library:
    """Every PLP under ``directory`` with its glue; raises one :class:`PLPError` listing every
    problem of every file if any file has an error."""
    library, diagnostics = survey([directory], check_imports=check_imports)
    if has_errors(diagnostics):
        raise PLPError(diagnostics)
    return library
