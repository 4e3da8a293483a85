# The rescue stack. A new user needs two targets: `make demo` and `make test`; each does its own setup and build.
SHELL := /bin/bash
.PHONY: setup build test demo clean

setup:
	@bash scripts/setup.sh

build: setup
	@bash scripts/build.sh

test: build
	@bash scripts/test.sh

# The simulated mission with every component (rescue_sim, issue 3) will run here.
demo: build
	@echo "make demo: the simulated mission arrives with rescue_sim; nothing to run yet." >&2; exit 2

clean:
	rm -rf catkin_ws/build catkin_ws/devel catkin_ws/ros_home
