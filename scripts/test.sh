#!/usr/bin/env bash
# Builds and runs every gtest, pytest, rostest and bag-replay test of the workspace, then prints one summary.
# Exit status: 0 only if at least one test ran and none failed.
set -eo pipefail
source "$(dirname "$0")/env.sh"
cd "$WS"
source_workspace
JOBS=${JOBS:-$(nproc)}
rm -rf build/test_results
# run_tests builds the test targets first; its own exit status is 0 even when tests fail, so the results decide.
set +e
catkin_make run_tests -j"$JOBS" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" > "$WS/build/run_tests.log" 2>&1 &
runner=$!
# Progress: one line per finished test file, while the full log goes to build/run_tests.log.
tail -n +1 -f "$WS/build/run_tests.log" --pid=$runner 2>/dev/null \
  | grep -E --line-buffered '^-- run_tests.py: verify result|error:|\*\*\* ' \
  | sed -u -E 's|^-- run_tests.py: verify result ".*/test_results/([^"]*)"|test: done \1|'
wait $runner
status=$?
set -e
if [ "$status" != 0 ]; then
  echo "test: building or starting the tests failed (exit $status); last lines of $WS/build/run_tests.log:" >&2
  tail -40 "$WS/build/run_tests.log" >&2
fi
/usr/bin/python3 "$REPO_ROOT/scripts/test_summary.py" build/test_results || status=1
exit $status
