#!/usr/bin/env bash
# A screenshot of RViz (ros/rviz/clfnav.rviz, a real window under Xvfb with
# Mesa's software OpenGL) while clfnav_node walks a scenario's simulated biped
# to its goal (ros/launch/sim.launch). Usage:
#   scripts/ros_rviz_screenshot.sh BUILD_DIR OUT.png [SCENARIO] [SECONDS]
# SECONDS: how long after the goal the picture is taken (default 25).
set -euo pipefail
build="$(cd "$1" && pwd)"
out="$2"
scenario="${3:-scenarios/indoor_cluttered_a.yaml}"
seconds="${4:-25}"
here="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
port=$((12011 + ($$ % 500)))
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$work"
export ROS_PACKAGE_PATH="$build/ros/package"
export PATH="/usr/bin:$PATH" LIBGL_ALWAYS_SOFTWARE=1
cat > "$work/run.sh" <<INNER
set -euo pipefail
cd "$here"
roslaunch -p $port ros/launch/sim.launch scenario:="$scenario" rviz:=true > "$work/launch.log" 2>&1 &
launch=\$!
/usr/bin/python3 ros/scripts/send_goal.py --scenario-goal --timeout 600 > "$work/goal.log" 2>&1 &
sleep 8  # the nodes and RViz start
for _ in \$(seq 1 60); do
  if timeout 2 rostopic echo -n1 /move_base/local_plan > /dev/null 2>&1; then break; fi
  sleep 1
done
sleep "$seconds"
import -window root "$out"
kill -INT \$launch
wait \$launch || true
INNER
xvfb-run -a -s "-screen 0 1280x800x24" bash "$work/run.sh"
echo "wrote $out"
rm -rf "$work"
