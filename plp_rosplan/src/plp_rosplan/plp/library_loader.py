"""Loading PLP and glue files: one file, one pair, or a whole library folder.

Every ``check_*`` function returns the model (None when there is any error) and all the diagnostics
of the file; every ``load_*`` function returns the model or raises one :class:`PLPError` listing
every problem, so a PLP is never half-loaded.  A PLP's glue file is its ``glue_file_location``
(relative to the PLP file) or, failing that, ``<name>_glue.xml`` beside it.
"""

from __future__ import annotations

import os
import pickle
import signal
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import NoReturn

from lxml import etree

from plp_rosplan.plp.checks import check_plp_model
from plp_rosplan.plp.diagnostics import Diagnostic, DiagnosticSink, PLPError, has_errors, in_order
from plp_rosplan.plp.glue import Glue, check_against_plp, read_glue
from plp_rosplan.plp.model_builder import read_plp
from plp_rosplan.plp.plp_model import PLP
from plp_rosplan.plp.robot_scope import check_templates, sourced_by_namespace
from plp_rosplan.plp.success_routes import check_success_routes
from plp_rosplan.plp.xmlio import (
    GLUE_ROOT,
    SCHEMA_OF_ROOT,
    FileTooLarge,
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
        check_success_routes(glue, plp, sink)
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
    # how many PLP and glue files were read, loaded or not (for plp validate's summary)
    plp_files: int = 0
    glue_files: int = 0

    def glue_for(self, plp_name: str) -> Glue | None:
        return self.glues.get(plp_name)

    def message_tables(self) -> list[Path]:
        """The message tables the glues name, each once, in the order they are named."""
        return list(
            dict.fromkeys(table.path for glue in self.glues.values() for table in glue.message_tables)
        )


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
    except (OSError, etree.XMLSyntaxError, FileTooLarge):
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


@dataclass(frozen=True)
class _Candidate:
    """A file that may be checked: as given, or found in a given folder."""

    path: Path
    given: bool  # named itself, not found in a folder: checked whatever its root is


def _candidates(paths: Iterable[Path]) -> list[_Candidate]:
    """Every file given and every ``*.xml`` file under a folder given, in order, repeats included."""
    found = []
    for given in paths:
        if given.is_dir():
            found += [_Candidate(c, False) for c in sorted(given.rglob("*.xml"))]
        else:
            found.append(_Candidate(given, True))
    return found


@dataclass(frozen=True)
class _Loaded:
    """What checking one PLP file gave: the PLP (None when it has an error) and its diagnostics,
    and where its glue is, with the glue's model and diagnostics."""

    plp: PLP | None
    diagnostics: list[Diagnostic]
    glue_path: Path | None = None
    glue_resolved: Path | None = None
    glue_location_warnings: list[Diagnostic] = field(default_factory=list)
    glue: Glue | None = None
    glue_diagnostics: list[Diagnostic] = field(default_factory=list)


@dataclass
class _Checked:
    """Where each candidate of a share of the library really is, its root kind (None: not a PLP or
    glue file), and what checking each PLP file among them gave, by position in the share."""

    resolved: list[Path]
    kinds: list[str | None]
    loaded: dict[int, _Loaded]
    # Trees not used yet, by resolved path: kept only where the share was checked.
    trees: dict[Path, etree._ElementTree] = field(default_factory=dict)


def _check_share(candidates: list[_Candidate], check_imports: bool) -> _Checked:
    """Parses every candidate once and checks each PLP file with its glue.  A PLP file that turns
    out to repeat another, or to name a PLP already loaded, is checked all the same: the caller
    keeps only what the order of the whole library makes it keep."""
    resolved_of = _Resolved()
    resolved = [resolved_of[c.path] for c in candidates]
    kinds: list[str | None] = []
    trees: dict[Path, etree._ElementTree] = {}
    for candidate, where in zip(candidates, resolved):
        if candidate.given and not candidate.path.is_file():
            kinds.append(None)
            continue
        kind, tree = _scan(candidate.path)
        kinds.append(kind)
        if tree is not None:
            trees.setdefault(where, tree)
    loaded: dict[int, _Loaded] = {}
    for index, (candidate, where, kind) in enumerate(zip(candidates, resolved, kinds)):
        if kind == GLUE_ROOT or (kind is None and not candidate.given):
            continue
        plp, found = _check_plp(candidate.path, trees.pop(where, None))
        if plp is None:
            loaded[index] = _Loaded(None, found)
            continue
        glue_path = find_glue(plp)
        warnings = _glue_location_warnings(plp, glue_path)
        if glue_path is None:
            loaded[index] = _Loaded(plp, found, glue_location_warnings=warnings)
            continue
        glue_resolved = resolved_of[glue_path]
        glue, glue_found = _check_glue(glue_path, trees.pop(glue_resolved, None), plp, check_imports)
        loaded[index] = _Loaded(plp, found, glue_path, glue_resolved, warnings, glue, glue_found)
    return _Checked(resolved, kinds, loaded, trees)


def _shares(candidates: list[_Candidate], count: int) -> list[list[_Candidate]]:
    """The candidates in ``count`` runs of consecutive files (a PLP file and its glue file are
    mostly neighbours, so mostly in one share)."""
    size = max(1, -(-len(candidates) // count))
    return [candidates[i : i + size] for i in range(0, len(candidates), size)] or [[]]


def _take_shares(queue: int, shares: list[list[_Candidate]], check_imports: bool) -> dict[int, _Checked]:
    """Checks the shares whose numbers this process reads from ``queue`` (one byte each: every
    process reading it takes the next share not taken), until none is left."""
    checked: dict[int, _Checked] = {}
    while taken := os.read(queue, 1):
        checked[taken[0]] = _check_share(shares[taken[0]], check_imports)
    return checked


def _check_in_processes(candidates: list[_Candidate], workers: int, check_imports: bool) -> list[_Checked]:
    """:func:`_check_share` of every share of the candidates, in order; this process and
    ``workers - 1`` forked ones take the shares one at a time (several per process, so that one
    slowed down by other work on the machine takes fewer).  A share that a process fails to send
    back is checked here, so the result never depends on how it was made."""
    shares = _shares(candidates, min(workers * _SHARES_PER_PROCESS, 255))
    queue, queued = os.pipe()
    os.write(queued, bytes(range(len(shares))))
    os.close(queued)  # an empty queue then reads as its end
    children: list[tuple[int, int]] = []
    try:
        for _ in range(workers - 1):
            read_end, write_end = os.pipe()
            pid = os.fork()
            if pid == 0:
                _check_in_child(queue, read_end, write_end, shares, check_imports)
            os.close(write_end)
            children.append((pid, read_end))
        checked = _take_shares(queue, shares, check_imports)
        while children:
            checked.update(_received(*children.pop(0)))
        return [
            checked[i] if i in checked else _check_share(share, check_imports)
            for i, share in enumerate(shares)
        ]
    finally:
        os.close(queue)
        for pid, read_end in children:
            os.close(read_end)
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)


def _received(pid: int, read_end: int) -> dict[int, _Checked]:
    """The shares the process ``pid`` sent through ``read_end``; none when it failed."""
    try:
        with os.fdopen(read_end, "rb") as pipe:
            data = pipe.read()
    finally:
        _, status = os.waitpid(pid, 0)
    if status != 0 or not data:
        return {}
    try:
        received = pickle.loads(data)
    except Exception:  # shares that arrive broken are checked again rather than lost
        return {}
    return received if isinstance(received, dict) else {}


def _check_in_child(
    queue: int, read_end: int, write_end: int, shares: list[list[_Candidate]], check_imports: bool
) -> NoReturn:
    """A forked process's whole life: check the shares it takes, send them (without their parse
    trees) and end without running the parent's exit handlers or flushing its copy of the
    parent's output."""
    status = 1
    try:
        os.close(read_end)
        checked = _take_shares(queue, shares, check_imports)
        for share in checked.values():
            share.trees = {}
        with os.fdopen(write_end, "wb") as pipe:
            pipe.write(pickle.dumps(checked, pickle.HIGHEST_PROTOCOL))
        status = 0
    finally:
        os._exit(status)


def survey(
    paths: Iterable[str | Path], *, check_imports: bool = False, workers: int = 1
) -> tuple[Library, list[Diagnostic]]:
    """Checks every PLP and glue file in ``paths`` (files or folders), pairing PLPs with their glue.

    Returns the library of what loaded and every diagnostic, sorted by file and line.  Folders are
    searched recursively for ``*.xml`` files whose root is a PLP or glue element.  With ``workers``
    above 1, a big library is read by that many processes (forked: only for a process without
    threads); the result is the same.
    """
    given = [Path(p) for p in paths]
    diagnostics: list[Diagnostic] = []
    for missing in (p for p in given if not p.exists()):
        sink = DiagnosticSink(missing)
        sink.error(0, "no such file or folder")
        diagnostics += sink.diagnostics
    candidates = _candidates([p for p in given if p.exists()])
    workers = min(workers, len(candidates) // _FILES_PER_PROCESS) if hasattr(os, "fork") else 1
    if workers > 1:
        checked = _check_in_processes(candidates, workers, check_imports)
    else:
        checked = [_check_share(candidates, check_imports)]
    resolved = [where for share in checked for where in share.resolved]
    kinds = [kind for share in checked for kind in share.kinds]
    loaded = [share.loaded.get(i) for share in checked for i in range(len(share.kinds))]
    trees = {path: tree for share in checked for path, tree in share.trees.items()}
    # Each file once (by resolved path), in order; folders keep only PLP and glue files.
    files: dict[Path, tuple[Path, str | None, _Loaded | None]] = {}
    for candidate, where, kind, result in zip(candidates, resolved, kinds, loaded):
        if where not in files and (kind is not None or candidate.given):
            files[where] = (candidate.path, kind, result)
    plps: dict[str, PLP] = {}
    glues: dict[str, Glue] = {}
    paired: set[Path] = set()
    for path, kind, result in files.values():
        if kind == GLUE_ROOT or result is None:
            continue
        diagnostics += result.diagnostics
        plp = result.plp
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
        diagnostics += result.glue_location_warnings
        if result.glue_resolved is not None:
            paired.add(result.glue_resolved)
            diagnostics += result.glue_diagnostics
            if result.glue is not None:
                glues[plp.name] = result.glue
    for where, (path, kind, _) in files.items():
        if kind == GLUE_ROOT and where not in paired:
            diagnostics += _check_glue(path, trees.pop(where, None), None, check_imports)[1]
    unique = in_order(set(diagnostics))
    glue_files = sum(1 for _, kind, _ in files.values() if kind == GLUE_ROOT)
    plp_files = sum(1 for _, kind, _ in files.values() if kind in SCHEMA_OF_ROOT and kind != GLUE_ROOT)
    warnings = tuple(d for d in unique if not d.is_error)
    return Library(plps, glues, warnings, plp_files, glue_files), unique


# Below this many files per process, forking and sending the models back cost more than they save.
_FILES_PER_PROCESS = 200
_SHARES_PER_PROCESS = 8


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
