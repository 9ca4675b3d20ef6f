"""Plans as the planning system passes them on, without ROS: the actions a parser produces and a
dispatcher sends (``plan_model``), the knowledge-base updates of an action's effects
(``action_effects``), POPF's plan lines and the planner outputs they are cut from (``plan_lines``),
ROSPlan's Esterel graph (``esterel``) and its Graphviz form (``dot``)."""
