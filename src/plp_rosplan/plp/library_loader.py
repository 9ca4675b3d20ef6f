"""Loading PLP and glue files: one file, one pair, or a whole library folder.

Every ``check_*`` function returns the model (None when there is any error) and all the diagnostics
of the file; every ``load_*`` function returns the model or raises one :class:`PLPError` listing
every problem, so a PLP is never half-loaded.  A PLP's glue file is its ``glue_file_location``
(relative to the PLP file) or, failing that, ``<name>_glue.xml`` beside it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from plp_rosplan.plp.checks import check_plp_model
from plp_rosplan.plp.diagnostics import Diagnostic, DiagnosticSink, PLPError, has_errors, in_order
from plp_rosplan.plp.glue import Glue, check_against_plp, read_glue
from plp_rosplan.plp.model_builder import read_plp
from plp_rosplan.plp.plp_model import PLP
from plp_rosplan.plp.robot_scope import check_templates, sourced_by_namespace
from plp_rosplan.plp.xmlio import (
    GLUE_ROOT,
    SCHEMA_OF_ROOT,
    line_of,
    local_name,
    parse_file,
    read_document,
)

# A tree the library scan parsed already, handed on so that every file is parsed once.
_Tree = etree._ElementTree | None


def check_plp(path: str | Path) -> tuple[PLP | None, list[Diagnostic]]:
    """Reads and checks one PLP file (without its glue)."""
    return _check_plp(Path(path), None)


def _check_plp(path: Path, tree: _Tree) -> tuple[PLP | None, list[Diagnostic]]:
    sink = DiagnosticSink(path)
    document = read_document(path, sink, tree)
    if document is not None and document.kind == GLUE_ROOT:
        sink.error(line_of(document.root), "this is a glue file, not a PLP")
        document = None
    if document is None:
        return None, in_order(sink.diagnostics)
    plp = read_plp(document, sink)
    check_plp_model(plp, sink)
    return (None if sink.has_errors else plp), in_order(sink.diagnostics)


def check_glue(
    path: str | Path, plp: PLP | None = None, *, check_imports: bool = False
) -> tuple[Glue | None, list[Diagnostic]]:
    """Reads and checks one glue file, against its PLP when given."""
    return _check_glue(Path(path), None, plp, check_imports)


def _check_glue(
    path: Path, tree: _Tree, plp: PLP | None, check_imports: bool
) -> tuple[Glue | None, list[Diagnostic]]:
    sink = DiagnosticSink(path)
    document = read_document(path, sink, tree)
    if document is not None and document.kind != GLUE_ROOT:
        sink.error(line_of(document.root), f"this is a {document.kind}, not a glue file")
        document = None
    if document is None:
        return None, in_order(sink.diagnostics)
    glue = read_glue(document, sink, check_imports=check_imports)
    if plp is not None:
        check_against_plp(glue, plp, sink, sourced=sourced_by_namespace(glue, plp))
        check_templates(glue, plp, sink)
    return (None if sink.has_errors else glue), in_order(sink.diagnostics)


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
        for _, element in etree.iterparse(
            str(path), events=("start",), resolve_entities=False, no_network=True, load_dtd=False
        ):
            return local_name(element) if local_name(element) in SCHEMA_OF_ROOT else None
    except etree.XMLSyntaxError:
        return "broken"
    return None


def _scan(path: Path) -> tuple[str | None, _Tree]:
    """The root kind as :func:`_root_kind` says, and the tree of a well-formed PLP or glue file."""
    try:
        tree = parse_file(path)
    except (OSError, etree.XMLSyntaxError):
        # Whether a broken file is a PLP or glue file to report depends on where it breaks.
        return _root_kind(path), None
    kind = local_name(tree.getroot())
    return (kind, tree) if kind in SCHEMA_OF_ROOT else (None, None)


class _Resolved(dict[Path, Path]):
    """``path.resolve()`` per path, each folder resolved once: resolving every file of a big library
    anew walks its whole folder chain again for each file."""

    def __missing__(self, path: Path) -> Path:
        if path.parent == path or path.name == ".." or path.is_symlink():
            resolved = path.resolve()
        else:
            resolved = self[path.parent] / path.name
        self[path] = resolved
        return resolved


def _files(paths: Iterable[str | Path], resolved_of: _Resolved) -> dict[Path, tuple[Path, str | None, _Tree]]:
    """Each file to check once (by resolved path), as given, with its root kind and tree; folders
    keep only PLP and glue files."""
    found: dict[Path, tuple[Path, str | None, _Tree]] = {}
    for given in map(Path, paths):
        if given.is_dir():
            for candidate in sorted(given.rglob("*.xml")):
                resolved = resolved_of[candidate]
                if resolved not in found:
                    kind, tree = _scan(candidate)
                    if kind is not None:
                        found[resolved] = (candidate, kind, tree)
        elif resolved_of[given] not in found:
            found[resolved_of[given]] = (given, *(_scan(given) if given.is_file() else (None, None)))
    return found


def survey(paths: Iterable[str | Path], *, check_imports: bool = False) -> tuple[Library, list[Diagnostic]]:
    """Checks every PLP and glue file in ``paths`` (files or folders), pairing PLPs with their glue.

    Returns the library of what loaded and every diagnostic, sorted by file and line.  Folders are
    searched recursively for ``*.xml`` files whose root is a PLP or glue element.
    """
    given = [Path(p) for p in paths]
    diagnostics: list[Diagnostic] = []
    for missing in (p for p in given if not p.exists()):
        sink = DiagnosticSink(missing)
        sink.error(0, "no such file or folder")
        diagnostics += sink.diagnostics
    plps: dict[str, PLP] = {}
    glues: dict[str, Glue] = {}
    resolved_of = _Resolved()
    files = _files((p for p in given if p.exists()), resolved_of)
    trees = {resolved: tree for resolved, (_, _, tree) in files.items()}
    glue_files = [path for path, kind, _ in files.values() if kind == GLUE_ROOT]
    paired: set[Path] = set()
    for resolved, (path, kind, _) in files.items():
        if kind == GLUE_ROOT:
            continue
        plp, found = _check_plp(path, trees.pop(resolved, None))
        diagnostics += found
        if plp is None:
            continue
        if plp.name in plps:
            duplicate = DiagnosticSink(path)
            duplicate.error(
                plp.line,
                f"a second PLP named '{plp.name}' (the first is in "
                f"{plps[plp.name].source}); PLP names must be unique",
            )
            diagnostics += duplicate.diagnostics
            continue
        plps[plp.name] = plp
        glue_path = find_glue(plp)
        diagnostics += _glue_location_warnings(plp, glue_path)
        if glue_path is not None:
            paired.add(resolved_of[glue_path])
            glue, found = _check_glue(glue_path, trees.pop(resolved_of[glue_path], None), plp, check_imports)
            diagnostics += found
            if glue is not None:
                glues[plp.name] = glue
    for path in glue_files:
        if resolved_of[path] not in paired:
            diagnostics += _check_glue(path, trees.pop(resolved_of[path], None), None, check_imports)[1]
    unique = in_order(set(diagnostics))
    return Library(plps, glues, tuple(d for d in unique if not d.is_error)), unique


def _glue_location_warnings(plp: PLP, glue_path: Path | None) -> list[Diagnostic]:
    sink = DiagnosticSink(plp.source or plp.name)
    named = glue_candidates(plp)[0]
    if plp.glue_file_location and glue_path != named:
        sink.warning(
            plp.line, f"glue_file_location '{plp.glue_file_location}' does not exist (looked for {named})"
        )
    if glue_path is None:
        looked = " or ".join(str(p) for p in dict.fromkeys(glue_candidates(plp)))
        unmapped = ", ".join(str(p.ref) for p in plp.execution_parameters)
        consequence = (
            f"its execution parameters ({unmapped}) have no mapping"
            if unmapped
            else "nothing says how to start the module"
        )
        sink.warning(plp.line, f"no glue file for {plp.name} (looked for {looked}): {consequence}")
    return sink.diagnostics


def load_library(directory: str | Path, *, check_imports: bool = False) -> Library:
    """Every PLP under ``directory`` with its glue; raises one :class:`PLPError` listing every
    problem of every file if any file has an error."""
    library, diagnostics = survey([directory], check_imports=check_imports)
    if has_errors(diagnostics):
        raise PLPError(diagnostics)
    return library
