"""ROSPlan's launch paths and arguments, loaded with roslaunch's own loader (no master needed)."""

import pytest

roslaunch = pytest.importorskip("roslaunch")
rospkg = pytest.importorskip("rospkg")
from roslaunch.config import ROSLaunchConfig
from roslaunch.xmlloader import XmlLoader

try:
    RPS = rospkg.RosPack().get_path("rosplan_planning_system")
    RKB = rospkg.RosPack().get_path("rosplan_knowledge_base")
except rospkg.ResourceNotFound:
    pytest.skip("the workspace is not sourced (source env.sh)", allow_module_level=True)


def load(path, **args):
    config = ROSLaunchConfig()
    argv = [f"{key}:={value}" for key, value in args.items()]
    XmlLoader().load(path, config, argv=argv, verbose=False)
    return config


def nodes(config):
    return {f"{n.namespace}{n.name}": (n.package, n.type) for n in config.nodes}


def test_interfaced_planning_system_with_rosplan_arguments():
    config = load(
        f"{RPS}/launch/interfaced_planning_system.launch",
        domain_path="/tmp/d.pddl",
        problem_path="/tmp/p.pddl",
        autom_gen_problem_path="/tmp/gen.pddl",
        data_path="/tmp/",
        use_problem_topic="true",
        planner_command=f"timeout 3 {RPS}/common/bin/popf -n DOMAIN PROBLEM",
        planner_interface="popf_planner_interface",
    )
    assert nodes(config) == {
        "/rosplan_knowledge_base": ("plp_rosplan", "knowledgeBase"),
        "/rosplan_problem_interface": ("plp_rosplan", "problemInterface"),
        "/rosplan_planner_interface": ("plp_rosplan", "popf_planner_interface"),
        "/rosplan_parsing_interface": ("plp_rosplan", "pddl_esterel_plan_parser"),
        "/rosplan_plan_dispatcher": ("plp_rosplan", "pddl_esterel_plan_dispatcher"),
    }
    params = {name: p.value for name, p in config.params.items()}
    assert (
        params["/rosplan_planner_interface/planner_command"]
        == f"timeout 3 {RPS}/common/bin/popf -n DOMAIN PROBLEM"
    )
    assert params["/rosplan_planner_interface/problem_path"] == "/tmp/gen.pddl"
    assert params["/rosplan_knowledge_base/domain_path"] == "/tmp/d.pddl"


def test_the_default_planner_is_rosplans_popf_command():
    config = load(f"{RPS}/launch/interfaced_planning_system.launch")
    command = config.params["/rosplan_planner_interface/planner_command"].value
    assert command == f"timeout 10 {RPS}/common/bin/popf DOMAIN PROBLEM"


def test_request_planner_commands_are_refused_unless_the_launch_argument_allows_them():
    plp_rosplan = rospkg.RosPack().get_path("plp_rosplan")
    name = "/rosplan_planner_interface/allow_request_planner_commands"
    for path in (
        f"{RPS}/launch/interfaced_planning_system.launch",
        f"{RPS}/launch/includes/planner_interface.launch",
        f"{plp_rosplan}/launch/interfaced_planning_system.launch",
        f"{plp_rosplan}/launch/includes/planner_interface.launch",
    ):
        assert load(path).params[name].value is False, path
    allowing = load(
        f"{plp_rosplan}/launch/interfaced_planning_system.launch", allow_request_planner_commands="true"
    )
    assert allowing.params[name].value is True


def test_includes_take_rosplans_arguments():
    planner = load(
        f"{RPS}/launch/includes/planner_interface.launch", node_name="my_planner", data_path="/tmp/"
    )
    assert nodes(planner) == {"/my_planner": ("plp_rosplan", "popf_planner_interface")}
    dispatch = load(f"{RPS}/launch/includes/dispatch_interface.launch", timeout_actions="true")
    assert dispatch.params["/rosplan_plan_dispatcher/timeout_actions"].value is True
    parsing = load(f"{RPS}/launch/includes/parsing_interface.launch", epsilon_time="0.05")
    assert parsing.params["/rosplan_parsing_interface/epsilon_time"].value == 0.05
    problem = load(f"{RPS}/launch/includes/problem_interface.launch", planning_language="PDDL")
    assert nodes(problem) == {"/rosplan_problem_interface": ("plp_rosplan", "problemInterface")}
    kb = load(f"{RKB}/launch/rosplan_knowledge_base.launch", kb_rate="50")
    assert kb.params["/rosplan_knowledge_base/kb_rate"].value == 50


@pytest.mark.parametrize("package_dir", [RPS, rospkg.RosPack().get_path("plp_rosplan")])
def test_simulated_action_include(package_dir):
    config = load(
        f"{package_dir}/launch/includes/simulated_action.launch",
        pddl_action_name="goto_waypoint",
        action_duration="0.5",
        action_probability="0.9",
    )
    assert nodes(config) == {"/rosplan_interface_goto_waypoint": ("plp_rosplan", "simulatedAction")}
    assert config.params["/rosplan_interface_goto_waypoint/action_duration"].value == 0.5
    assert config.params["/rosplan_interface_goto_waypoint/action_probability"].value == 0.9


PLANNING_NODES = {
    "/rosplan_knowledge_base",
    "/rosplan_problem_interface",
    "/rosplan_planner_interface",
    "/rosplan_parsing_interface",
    "/rosplan_plan_dispatcher",
    "/rosplan_plan_supervisor",
}


def respawning(config) -> dict[str, tuple[bool, float]]:
    return {f"{n.namespace}{n.name}": (n.respawn, n.respawn_delay) for n in config.nodes}


def test_rosplan_named_files_keep_dead_nodes_dead_and_set_no_deadline():
    for path in (
        f"{RPS}/launch/interfaced_planning_system.launch",
        *(f"{RPS}/launch/includes/{name}_interface.launch" for name in ("problem", "planner", "parsing")),
        f"{RPS}/launch/includes/dispatch_interface.launch",
        f"{RKB}/launch/rosplan_knowledge_base.launch",
    ):
        config = load(path, persist_path="/tmp/kb.sqlite") if "knowledge_base" in path else load(path)
        assert {respawn for respawn, _ in respawning(config).values()} == {False}, path
    rosplan = load(f"{RPS}/launch/interfaced_planning_system.launch", persist_path="/tmp/kb.sqlite")
    assert not any(respawn for respawn, _ in respawning(rosplan).values())
    assert rosplan.params["/rosplan_plan_dispatcher/action_deadline_factor"].value == 0
    asking = load(f"{RPS}/launch/interfaced_planning_system.launch", respawn="true", persist_path="/tmp/k")
    assert respawning(asking)["/rosplan_knowledge_base"] == (True, 1.0)


def test_plp_rosplans_system_restarts_its_nodes_and_gives_actions_a_deadline():
    plp_rosplan = rospkg.RosPack().get_path("plp_rosplan")
    config = load(
        f"{plp_rosplan}/launch/interfaced_planning_system.launch",
        supervise="true",
        persist_path="/tmp/kb.sqlite",
    )
    assert respawning(config) == {name: (True, 1.0) for name in PLANNING_NODES}
    params = {name: p.value for name, p in config.params.items()}
    assert params["/rosplan_plan_dispatcher/action_deadline_factor"] == 3
    assert params["/rosplan_plan_dispatcher/action_deadline_margin"] == 10
    assert params["/rosplan_plan_supervisor/state_path"] == "/tmp/kb.sqlite.supervisor.json"
    assert (
        params["/rosplan_plan_supervisor/launch_id"]
        != load(f"{plp_rosplan}/launch/interfaced_planning_system.launch", supervise="true")
        .params["/rosplan_plan_supervisor/launch_id"]
        .value
    )


def test_a_knowledge_base_that_keeps_no_state_is_not_restarted():
    """It would come back with the initial problem, and the next plan would start from a world that
    is not there."""
    plp_rosplan = rospkg.RosPack().get_path("plp_rosplan")
    for path in (
        f"{plp_rosplan}/launch/interfaced_planning_system.launch",
        f"{plp_rosplan}/launch/knowledge_base.launch",
    ):
        assert respawning(load(path))["/rosplan_knowledge_base"][0] is False, path
        assert respawning(load(path, persist_path="/tmp/kb.sqlite"))["/rosplan_knowledge_base"][0] is True, (
            path
        )
    supervised = load(f"{plp_rosplan}/launch/interfaced_planning_system.launch", supervise="true")
    assert supervised.params["/rosplan_plan_supervisor/state_path"].value == ""
