# The project's commands. Each target installs what is missing (Debian's ROS 1 packages, the
# virtualenv), builds the catkin workspace, then does its job; a second run with nothing changed is fast.
SHELL := /bin/bash
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
VENV := $(ROOT)/.venv

.PHONY: build test unit rostest lint demo bench deps

deps:
	@bash $(ROOT)/tools/install_deps.sh

build: deps
	@bash $(ROOT)/tools/build.sh

unit: build
	@bash $(ROOT)/tools/run_tests.sh unit

rostest: build
	@bash $(ROOT)/tools/run_tests.sh rostest

lint: build
	@bash $(ROOT)/tools/lint.sh

test: build
	@bash $(ROOT)/tools/run_tests.sh all

demo: build
	@bash $(ROOT)/tools/demo.sh

bench: build
	@bash $(ROOT)/tools/bench.sh
