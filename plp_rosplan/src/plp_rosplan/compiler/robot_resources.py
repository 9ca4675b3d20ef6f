"""Locks of a per-robot module belong to its robot.

A PLP with a robot parameter (:func:`plp_rosplan.plp.robot_scope.robot_parameter`) is one module
on every robot.  Its exclusive resources and its busy lock take the robot as argument,
``(free_arm ?robot)`` and ``(idle_grasp_cup ?robot)``, so the planner runs two robots' modules at
the same time but never gives one robot's arm two grasps at once.  A mutex partner that is per
robot too is waited for on the same robot (``(idle_pass_door ?robot)``); one that is not stays
the one shared lock.  A resource one module holds per robot and another as a whole takes two
arities, which the compiler reports as an error at both places.

The per-robot facts are written as the PLP's own start conditions and effects (taken at start,
given back at end), so the emitted action, the PO rewriting and the dispatcher see ordinary
literals.  The initial state needs one of each per robot: :func:`with_robot_locks` adds them for
every object of type ``robot`` in the problem ``plp compile --problem`` completes.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from plp_rosplan.compiler import naming
from plp_rosplan.compiler.formulas import declared_atom
from plp_rosplan.compiler.scope import Scope
from plp_rosplan.pddl.model import Atom, Constant, Domain, InitFact, Not, Problem
from plp_rosplan.plp.plp_model import PLP
from plp_rosplan.plp.robot_scope import ROBOT_TYPE, robot_parameter

if TYPE_CHECKING:
    from plp_rosplan.compiler.actions import ActionSchema


def robot_term(plp: PLP, scope: Scope) -> str | None:
    """The PLP name of ``plp``'s robot parameter when it is an action parameter, else None."""
    robot = robot_parameter(plp)
    return robot.name if robot is not None and robot.name in scope.parameters else None


def hold_per_robot(schema: ActionSchema, predicate: str, robot: str, scope: Scope, line: int) -> None:
    """``(predicate ?robot)`` is needed and taken at start, given back at end."""
    atom = declared_atom(predicate, (robot,), scope, line)
    if atom is None or atom in schema.start_conditions:
        return
    schema.start_conditions.append(atom)
    schema.start_effects.insert(0, Not(atom))
    schema.end_effects.insert(0, atom)


def lock_per_robot(schema: ActionSchema, mutex_partners: tuple[str, ...], robot: str, scope: Scope) -> None:
    """The module's busy lock on its robot, and the locks of the modules it is mutex with."""
    plp = schema.plp
    hold_per_robot(schema, naming.idle_module(plp.name), robot, scope, plp.line)
    for partner in mutex_partners:
        lock = naming.idle_module(partner)
        if partner not in scope.vocabulary.robot_scoped:
            schema.mutex_locks.append(lock)
            continue
        atom = declared_atom(lock, (robot,), scope, plp.line)
        if atom is not None and atom not in schema.start_conditions:
            schema.start_conditions.append(atom)


def robot_lock_predicates(domain: Domain) -> list[str]:
    """The compiler's lock predicates that take one robot."""
    return [
        p.name
        for p in domain.predicates
        if p.name.startswith((naming.FREE_RESOURCE_PREFIX, naming.IDLE_MODULE_PREFIX))
        and len(p.params) == 1
        and p.params[0].type == ROBOT_TYPE
    ]


def with_robot_locks(domain: Domain, problem: Problem) -> Problem:
    """``problem`` with every per-robot lock fact of every robot, where the problem does not state it."""
    robots = [o.name for o in problem.objects if o.type == ROBOT_TYPE]
    robots += [c.name for c in domain.constants if c.type == ROBOT_TYPE and c.name not in robots]
    stated = {fact.atom for fact in problem.facts}
    added = [
        InitFact(atom)
        for predicate in robot_lock_predicates(domain)
        for robot in robots
        if (atom := Atom(predicate, (Constant(robot),))) not in stated
    ]
    return replace(problem, facts=[*problem.facts, *added]) if added else problem
