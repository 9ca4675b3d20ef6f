"""The planning system: problem, planner, plan text, Esterel graph, dispatch and replanning cores."""
