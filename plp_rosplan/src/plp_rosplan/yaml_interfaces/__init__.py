"""ROSPlan's two YAML-configured Python programs, on plp_rosplan's nodes: the action interface
manager (``rosplan_action_interface/ActionInterfaceManager.py``: ``action_config``,
``action_tracking``, ``action_interface_manager_node``) and the sensing interface
(``rosplan_sensing_interface/scripts/sensing_interface.py``: ``sensing_config``,
``sensing_interface_node``).  Their catkin packages are in the repository's folder rosplan_packages."""
