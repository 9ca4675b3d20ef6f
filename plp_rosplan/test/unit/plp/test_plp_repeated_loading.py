"""A library whose PLPs repeat each other's sections, and a library read by several processes: what
is built once and shared must still be every file's own, and the result the same as reading alone."""

import shutil

import pytest

from plp_rosplan.plp import library_loader
from plp_rosplan.plp.library_loader import check_plp, survey
from plp_rosplan.plp.plp_model import AchievePLP


def _copy(fixtures, name, folder, new_name, *, shift=0):
    """The fixture PLP ``name`` as ``new_name`` in ``folder``, with ``shift`` blank lines added
    after its root element's first line."""
    text = (fixtures / "broken" / f"{name}.xml").read_text(encoding="utf-8")
    text = text.replace(f'name="{name}"', f'name="{new_name}"', 1)
    head, root, rest = text.partition("<plps:")
    first, newline, body = rest.partition("\n")
    path = folder / f"{new_name}.xml"
    path.write_text(head + root + first + newline + "\n" * shift + body, encoding="utf-8")
    return path


def _report(diagnostics, path):
    """The diagnostics of ``path``, the PLP's name (its file's) written as NAME."""
    return [
        (d.line, d.severity.value, d.message.replace(path.stem, "NAME"))
        for d in diagnostics
        if d.file == str(path)
    ]


def test_copies_of_a_plp_each_report_their_own_file_and_lines(fixtures, tmp_path):
    same = [_copy(fixtures, "warnings", tmp_path, f"copy_{i}") for i in range(2)]
    shifted = _copy(fixtures, "warnings", tmp_path, "shifted", shift=3)
    checked = {path: check_plp(path) for path in (*same, shifted)}
    first, second = (checked[p][1] for p in same)
    assert {d.file for d in first} == {str(same[0])}
    assert {d.file for d in second} == {str(same[1])}
    assert _report(first, same[0]) == _report(second, same[1])
    assert len(first) == 3
    assert [(line + 3, severity, message) for line, severity, message in _report(first, same[0])] == (
        _report(checked[shifted][1], shifted)
    )
    plps = [checked[p][0] for p in (*same, shifted)]
    assert all(isinstance(p, AchievePLP) for p in plps)
    assert plps[0].preconditions is plps[1].preconditions
    assert [c.line for c in plps[2].preconditions] == [c.line + 3 for c in plps[0].preconditions]


def test_a_copy_whose_names_differ_reads_bare_words_by_its_own_names(fixtures, tmp_path):
    plain = _copy(fixtures, "warnings", tmp_path, "plain")
    declared = tmp_path / "declared.xml"
    declared.write_text(
        plain.read_text(encoding="utf-8")
        .replace('name="plain"', 'name="declared"')
        .replace('<var name="speed" type="real" />', '<var name="speed" type="real" /><var name="spede" />'),
        encoding="utf-8",
    )
    assert any("'spede' is used but declared nowhere" in d.message for d in check_plp(plain)[1])
    assert not any("'spede'" in d.message for d in check_plp(declared)[1])


def _library(fixtures, folder):
    """Good PLPs with their glue, broken files, two PLPs of one name and a glue file no PLP uses."""
    shutil.copytree(fixtures / "good", folder / "good")
    shutil.copytree(fixtures / "broken", folder / "broken")
    glue = (fixtures / "good" / "navigate_glue.xml").read_text(encoding="utf-8")
    (folder / "orphan_glue.xml").write_text(
        glue.replace('"outcome.text"', '"outcome..text"'), encoding="utf-8"
    )
    for i in range(3):
        _copy(fixtures, "warnings", folder, f"warnings_{i}")
    return folder


def _everything(library, diagnostics):
    return (
        [repr(library.plps[name]) for name in library.plps],
        [repr(library.glues[name]) for name in library.glues],
        [str(d) for d in diagnostics],
    )


@pytest.mark.parametrize("child_fails", [False, True])
def test_several_processes_read_a_library_as_one_does(fixtures, tmp_path, monkeypatch, child_fails):
    folder = _library(fixtures, tmp_path)
    alone = _everything(*survey([folder, folder / "good" / "navigate.xml"]))
    monkeypatch.setattr(library_loader, "_FILES_PER_PROCESS", 1)
    forked = []
    check_in_processes = library_loader._check_in_processes
    monkeypatch.setattr(
        library_loader,
        "_check_in_processes",
        lambda candidates, workers, check_imports: (
            forked.append(workers) or check_in_processes(candidates, workers, check_imports)
        ),
    )
    if child_fails:
        # A process that cannot send its share back: the share is read again here.
        monkeypatch.setattr(library_loader.pickle, "dumps", lambda *_: 1 / 0)
    together = _everything(*survey([folder, folder / "good" / "navigate.xml"], workers=3))
    assert forked == [3]
    assert together == alone
    assert any("a second PLP named" in d for d in alone[2])
    assert any("orphan_glue.xml" in d for d in alone[2])
