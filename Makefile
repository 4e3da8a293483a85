# The rescue stack. A new user needs two targets: `make demo` and `make test`; each does its own setup and build.
SHELL := /bin/bash
.PHONY: setup build test demo demo-rviz clean

setup:
	@bash scripts/setup.sh

build: setup
	@bash scripts/build.sh

test: build
	@bash scripts/test.sh

# The simulated mission with every component; writes out/report.md.
demo: build
	@bash scripts/demo.sh

# The same with rviz (needs a display).
demo-rviz: build
	@RVIZ=true bash scripts/demo.sh

clean:
	rm -rf catkin_ws/build catkin_ws/devel catkin_ws/ros_home out
