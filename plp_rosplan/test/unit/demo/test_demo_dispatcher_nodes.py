"""The dispatcher nodes the demo waits for before it asks for a plan."""

from pathlib import Path

from plp_rosplan.cli import run as plp
from plp_rosplan.session.preparation import dispatcher_nodes

ROOT = Path(__file__).resolve().parents[3]


def test_a_per_robot_plp_has_one_dispatcher_per_robot_in_its_namespace(tmp_path):
    assert plp(["generate", str(ROOT / "plps_fleet"), "-o", str(tmp_path)]) == 0
    assert dispatcher_nodes(ROOT / "plps_fleet", tmp_path, ["robot1", "robot2"]) == [
        f"/{robot}/plp_{name}_dispatcher"
        for name in ("grasp_cup", "navigate", "observe_cup", "place_cup")
        for robot in ("robot1", "robot2")
    ]


def test_the_one_robot_library_has_its_dispatchers_at_the_root(tmp_path):
    assert plp(["generate", str(ROOT / "plps"), "-o", str(tmp_path)]) == 0
    nodes = dispatcher_nodes(ROOT / "plps", tmp_path, [])
    assert "/plp_navigate_dispatcher" in nodes
    assert all(node.count("/") == 1 for node in nodes)
