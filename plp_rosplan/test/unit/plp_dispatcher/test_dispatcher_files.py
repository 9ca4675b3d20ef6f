"""Generated dispatcher files read without running them, and several configured at once."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from plp_rosplan.generator.codegen import generate
from plp_rosplan.plp.diagnostics import PLPError
from plp_rosplan.plp_dispatcher import configure as configure_module
from plp_rosplan.plp_dispatcher.configure import (
    Configuration,
    ConfigurationError,
    DispatcherSettings,
    configure_all,
    read_dispatcher_file,
)

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "dispatch"


def test_a_generated_file_is_read_back_with_its_settings(tmp_path):
    shutil.copytree(FIXTURES / "fetch", tmp_path / "plps")
    generate(tmp_path / "plps", tmp_path / "out")
    dispatcher = read_dispatcher_file(str(tmp_path / "out" / "plp_grasp_cup_dispatcher.py"))
    assert (dispatcher.plp, dispatcher.action, dispatcher.node_name) == (
        "grasp_cup",
        "grasp_cup",
        "plp_grasp_cup_dispatcher",
    )
    settings = dispatcher.settings(lambda name, default: 7.5 if name == "default_timeout" else default, "r2")
    assert Path(settings.plp_dir) == (tmp_path / "plps").resolve()
    assert settings.timeouts.default == 7.5
    assert settings.timeouts.quantile == dispatcher.timeout_quantile
    assert settings.robot == "r2"


def test_a_file_that_is_not_a_generated_dispatcher_says_to_generate_again(tmp_path):
    old = tmp_path / "plp_grasp_cup_dispatcher.py"
    old.write_text("from os import path\n\nif __name__ == '__main__':\n    raise SystemExit(3)\n")
    with pytest.raises(ConfigurationError, match=r"plp_grasp_cup_dispatcher.py: not a dispatcher file.*"
                       r"run plp generate again"):  # fmt: skip
        read_dispatcher_file(str(old))
    broken = tmp_path / "broken.py"
    broken.write_text("DISPATCHER = (\n")
    with pytest.raises(ConfigurationError, match=r"broken.py: cannot read this dispatcher file"):
        read_dispatcher_file(str(broken))
    with pytest.raises(ConfigurationError, match=r"missing.py: cannot read"):
        read_dispatcher_file(str(tmp_path / "missing.py"))


def test_configuring_several_loads_and_compiles_each_library_once(monkeypatch):
    loads, compiles = [], []
    load, compile_ = configure_module.load_library, configure_module.compile_library
    monkeypatch.setattr(configure_module, "load_library", lambda d: loads.append(d) or load(d))
    monkeypatch.setattr(
        configure_module, "compile_library", lambda lib, o: compiles.append(o) or compile_(lib, o)
    )
    fetch = str(FIXTURES / "fetch")
    wanted = [
        ("goto_cup", "goto_cup"),
        ("grasp_cup", "grasp_cup"),
        ("no_such_plp", "x"),
        ("locate_cup", "locate_cup"),
    ]
    results = configure_all([DispatcherSettings(fetch, plp, action) for plp, action in wanted])
    assert loads == [fetch] and len(compiles) == 1
    assert [r.binding.action if isinstance(r, Configuration) else type(r) for r in results] == [
        "goto_cup",
        "grasp_cup",
        ConfigurationError,
        "locate_cup",
    ]
    assert "has no PLP named 'no_such_plp'" in str(results[2])


def test_a_library_with_errors_stops_only_its_own_dispatchers(tmp_path):
    shutil.copytree(FIXTURES / "fetch", tmp_path / "broken")
    plp_file = next(p for p in (tmp_path / "broken").glob("*.xml") if "glue" not in p.name)
    plp_file.write_text(plp_file.read_text().replace("</parameters>", "", 1))
    broken = str(tmp_path / "broken")
    results = configure_all(
        [
            DispatcherSettings(broken, "goto_cup", "goto_cup"),
            DispatcherSettings(str(FIXTURES / "fetch"), "goto_cup", "goto_cup"),
            DispatcherSettings(broken, "grasp_cup", "grasp_cup"),
        ]
    )
    assert isinstance(results[0], PLPError) and results[2] is results[0]
    assert plp_file.name in str(results[0])
    assert isinstance(results[1], Configuration) and results[1].binding.action == "goto_cup"
