#!/usr/bin/env bash
# The main job: runs the default scenario headless with every stack component and writes out/report.md.
#   RVIZ=true scripts/demo.sh   also opens rviz (needs a display)
#   EMULATED_DRIVERS=false      the robots' sensor topics straight from the simulator instead of through the real
#                               drivers and their device emulators (launch/drivers.launch)
#   DEMO_OUT=dir                where the report, bag, maps and logs go (default out/; its demo products are replaced)
#   SCENARIO=file.yaml          another scenario (rescue_sim/scenarios/*.yaml; default demo.yaml)
set -eo pipefail
source "$(dirname "$0")/env.sh"
source_workspace
# Paths as the caller gave them, made absolute: the nodes run in other working directories.
OUT=$(realpath -m "${DEMO_OUT:-$REPO_ROOT/out}")
EMULATED_DRIVERS=${EMULATED_DRIVERS:-true}
SCENARIO=$(realpath -m "${SCENARIO:-$REPO_ROOT/rescue_sim/scenarios/demo.yaml}")
if [ ! -f "$SCENARIO" ]; then echo "demo: no scenario file $SCENARIO" >&2; exit 2; fi
RVIZ=${RVIZ:-false}
# Only the demo's own products: out/ also holds the benches' and the fuzzers' results.
rm -rf "$OUT/logs" "$OUT/maps" "$OUT/victims" "$OUT/demo.bag" "$OUT"/demo.bag.active "$OUT/report.md" "$OUT/map_trajectories.png" "$OUT/odometry_error.png" \
  "$OUT/params.yaml" "$OUT/trajectories" "$OUT/export" "$OUT/status_page.png"
mkdir -p "$OUT/logs" "$OUT/maps"
# A private master on a free port, so that the demo never meets another ROS system on this machine.
PORT=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$PORT ROS_HOSTNAME=127.0.0.1 ROS_LOG_DIR="$OUT/logs"
echo "demo: running $(basename "$SCENARIO") (master on port $PORT, logs in out/logs)"
set +e
# The team link's ports: the broker, Toxiproxy's API and five agents' proxies (consecutive), and the command post's
# GPX server, all free now and below the ephemeral range (a node's own ephemeral bind once took the command post's
# port before it started: "address already in use").
read -r BROKER_PORT TOXI_PORT PROXY_PORT COMMAND_PORT < <(/usr/bin/python3 - <<'PY'
import random, socket
def free(p):
    s = socket.socket()
    try:
        s.bind(("127.0.0.1", p)); return True
    except OSError:
        return False
    finally:
        s.close()
ports = []
while len(ports) < 4:
    base = random.randrange(20000, 32000)  # below the ephemeral ports: a connection attempt cannot take one
    if all(free(base + i) for i in range(5)) and not any(abs(base - q) < 8 for q in ports):
        ports.append(base)
print(*ports)
PY
)
# Toxiproxy as make setup builds it; without it the radio gate relays the links itself (and the report says so).
[ -x "$REPO_ROOT/.tools/bin/toxiproxy-server" ] && export TOXIPROXY_SERVER="$REPO_ROOT/.tools/bin/toxiproxy-server"
roslaunch -p "$PORT" rescue_launch demo.launch scenario:="$SCENARIO" bag:="$OUT/demo.bag" rviz:="$RVIZ" map_dir:="$OUT/maps" \
  emulated_drivers:="$EMULATED_DRIVERS" command_post_port:="$COMMAND_PORT" \
  broker_port:="$BROKER_PORT" toxiproxy_port:="$TOXI_PORT" first_proxy_port:="$PROXY_PORT" \
  > "$OUT/logs/roslaunch.log" 2>&1 &
LAUNCH=$!
# The parameters the stack runs with, for the report: roslaunch sets them all before it starts the first node.
(for _ in $(seq 600); do
   if rosnode list 2>/dev/null | grep -q '^/sim/'; then rosparam dump "$OUT/params.yaml" / && exit 0; fi
   kill -0 $LAUNCH 2>/dev/null || exit 0
   sleep 0.2
 done) &
tail -n +1 -f "$OUT/logs/roslaunch.log" --pid=$LAUNCH 2>/dev/null \
  | grep --line-buffered -E 'rescue_sim: |radio_gate: |ERROR|FATAL' \
  | sed -u -E 's/\x1b\[[0-9;]*m//g; s/^\[ *([A-Z]+)\] \[[^]]*\]: /\1 /; s/^INFO //'
wait $LAUNCH
set -e
for i in $(seq 50); do [ -f "$OUT/demo.bag" ] && break; sleep 0.2; done   # rosbag renames .active on close
if [ ! -f "$OUT/demo.bag" ] && [ -f "$OUT/demo.bag.active" ]; then
  # The recorder was killed before it closed the bag (roslaunch escalates to SIGKILL on a loaded machine): what it
  # wrote is all there, only the index is missing.
  echo "demo: the recorder did not close the bag; reindexing it" >&2
  rosbag reindex -q "$OUT/demo.bag.active" > /dev/null 2>&1 \
    && mv "$OUT/demo.bag.active" "$OUT/demo.bag" && rm -f "$OUT/demo.bag.orig.active"
fi
if [ ! -f "$OUT/demo.bag" ]; then
  echo "demo: no bag was recorded; see $OUT/logs/roslaunch.log" >&2
  exit 1
fi
# A real building's grid from a corrected laser log, when the developers' data set is beside the clone (optional).
LOG="${RESCUE_DATA:-$REPO_ROOT/../shared/data}/laser_logs/corrected/intel-corrected.log.gz"
if [ -f "$LOG" ]; then
  zcat "$LOG" | "$WS/devel/lib/rescue_mapping/render_laser_log" - --out "$OUT/maps/intel_corrected" --max-range 10 \
    > "$OUT/maps/intel_corrected.json" || echo "demo: rendering $LOG failed" >&2
fi
"$REPORT_PYTHON" "$REPO_ROOT/scripts/demo_report.py" --bag "$OUT/demo.bag" --scenario "$SCENARIO" --out "$OUT"
echo "demo: done. Open out/report.md"
