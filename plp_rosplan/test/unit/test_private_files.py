"""Files written whole or not at all, owner-only: what a killed node leaves its successor."""

import os
import stat

import pytest

from plp_rosplan.private_files import replace_whole


@pytest.mark.parametrize("durable", [True, False])
def test_the_file_is_replaced_whole_and_only_its_owner_may_read_it(tmp_path, durable):
    path = tmp_path / "state.json"
    path.write_text("old")
    replace_whole(path, '{"new": 1}', durable=durable)
    assert path.read_text() == '{"new": 1}'
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o600
    assert os.listdir(tmp_path) == ["state.json"]


def test_a_write_that_fails_keeps_the_old_file_and_leaves_no_temporary_file(tmp_path):
    path = tmp_path / "state.json"
    path.write_text("old")
    with pytest.raises(UnicodeEncodeError):
        replace_whole(path, "half \udcff")
    assert path.read_text() == "old"
    assert os.listdir(tmp_path) == ["state.json"]


def test_a_folder_that_is_not_there_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        replace_whole(tmp_path / "gone" / "state.json", "{}")
