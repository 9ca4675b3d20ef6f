#!/usr/bin/env python3
"""ROSPlan's Python action interface node, run by plp_rosplan."""

from plp_rosplan.yaml_interfaces.action_interface_manager_node import main

main()
