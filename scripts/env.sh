# Sourced by the build, test and demo scripts: Debian's ROS lives in /usr, and its Python must come first on PATH
# (a pyenv or venv python3 earlier on PATH has no catkin_pkg or rospy).
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="$REPO_ROOT/catkin_ws"
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}   # the machine's hostname may not resolve
export ROS_MASTER_URI=${ROS_MASTER_URI:-http://localhost:11311}
export ROS_HOME=${ROS_HOME:-$WS/ros_home}        # logs of tests and demo stay inside the workspace
source_workspace() {
  # shellcheck disable=SC1091
  source "$WS/devel/setup.bash"
}
# The report's Python: Debian's, plus what only PyPI has (evo, simplekml) in .venv (made by scripts/setup.sh).
REPORT_PYTHON="$REPO_ROOT/.venv/bin/python"
