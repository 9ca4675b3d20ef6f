#!/usr/bin/env python3
"""ROSPlan's Esterel plan viewer, as plp_rosplan's mission dashboard: a web page on 127.0.0.1."""

from plp_rosplan.node_start.starter import start_node

start_node("plp_rosplan.dashboard.dashboard_node:plan_viewer_main")
