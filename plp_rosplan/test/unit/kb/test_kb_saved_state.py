"""What a KB database would resume, read from outside the KB: counts, domain digest, removal."""

import pytest
from kb_fixtures import NOW, load

from plp_rosplan.kb.base import KnowledgeBase
from plp_rosplan.kb.items import ADD_KNOWLEDGE, fact
from plp_rosplan.kb.store import StoreError, domain_digest, open_database, remove_database, saved_state
from plp_rosplan.pddl.reader import read_domain


def test_no_file_and_a_file_no_kb_initialised_resume_nothing(tmp_path):
    assert saved_state(str(tmp_path / "missing.sqlite")) is None
    empty = tmp_path / "empty.sqlite"
    empty.write_bytes(b"")
    assert saved_state(str(empty)) is None
    open_database(str(tmp_path / "fresh.sqlite")).close()  # tables, but no KB ever loaded a problem
    assert saved_state(str(tmp_path / "fresh.sqlite")) is None


def test_the_counts_are_what_a_restart_resumes(tmp_path):
    path = str(tmp_path / "kb.sqlite")
    kb = load("rich/domain.pddl", "rich/problem.pddl", path)
    kb.update(ADD_KNOWLEDGE, fact("charging", "r2"), NOW)
    saved = saved_state(path)
    resumed = load("rich/domain.pddl", None, path)
    assert resumed.resumed
    counts = resumed.state.counts()
    assert saved is not None
    assert (saved.count("fact"), saved.count("function"), saved.count("goal")) == (
        counts["facts"],
        counts["functions"],
        counts["goals"],
    )
    assert saved.count("fact") > 0 and saved.count("no such collection") == 0


def test_the_digest_is_the_domain_text_the_kb_was_given(tmp_path):
    path = str(tmp_path / "kb.sqlite")
    text = "(define (domain d) (:predicates (p)))"
    KnowledgeBase(read_domain(text, "d.pddl"), path, domain_text=text).load_problem(None, NOW)
    saved = saved_state(path)
    assert saved is not None and saved.domain_sha256 == domain_digest(text) != domain_digest(text + " ")


def test_looking_changes_nothing_and_removing_takes_the_log_too(tmp_path):
    path = tmp_path / "kb.sqlite"
    kb = load("rich/domain.pddl", "rich/problem.pddl", str(path))
    before = path.read_bytes()
    saved_state(str(path))
    assert path.read_bytes() == before
    assert (tmp_path / "kb.sqlite-wal").exists()  # the KB still has it open
    del kb
    removed = remove_database(str(path))
    assert str(path) in removed and not path.exists()
    assert not (tmp_path / "kb.sqlite-wal").exists() and not (tmp_path / "kb.sqlite-shm").exists()
    assert remove_database(str(path)) == []


def test_a_file_that_is_not_a_database_is_an_error_naming_it(tmp_path):
    path = tmp_path / "kb.sqlite"
    path.write_text("not a database, but long enough to be read as a header by sqlite3" * 20)
    with pytest.raises(StoreError, match=f"^{path}: cannot read the KB state"):
        saved_state(str(path))
