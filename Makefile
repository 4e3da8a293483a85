# The rescue stack. A new user needs two targets: `make demo` and `make test`; each does its own setup and build.
SHELL := /bin/bash
.PHONY: setup build test demo demo-rviz lint format clean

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

# Code style: clang-format (.clang-format) over the C++ sources, flake8 (.flake8) over the Python ones.
CXX_SOURCES = git ls-files '*.cpp' '*.h' '*.hpp'
PY_SOURCES = git ls-files '*.py'
lint: setup
	@$(CXX_SOURCES) | xargs clang-format --dry-run --Werror && echo "lint: C++ sources match .clang-format"
	@$(PY_SOURCES) | xargs /usr/bin/python3 -m flake8 && echo "lint: Python sources pass flake8"

# Rewrites the C++ sources in the style lint checks.
format: setup
	@$(CXX_SOURCES) | xargs clang-format -i

clean:
	rm -rf catkin_ws/build catkin_ws/devel catkin_ws/ros_home out
