#!/usr/bin/env python3
"""ROSPlan's sensing interface node, run by plp_rosplan."""

from plp_rosplan.yaml_interfaces.sensing_interface_node import main

main()
