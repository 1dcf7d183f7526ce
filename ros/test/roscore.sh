# Sourced by the ROS tests: a roscore of their own on loopback, and every
# process they start (in the array pids) stopped at exit, SIGINT first.
# start_roscore WORKDIR PORT: ROS_* for loopback with ROS_HOME in WORKDIR,
# roscore on PORT, and a wait until it answers (exit 1 if it does not).
# begin_ros_test WORKDIR BASE_PORT: WORKDIR made anew, and start_roscore on a
# port from BASE_PORT that differs between concurrent tests.
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 1
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
start_roscore() {
  local work="$1" port="$2"
  mkdir -p "$work/ros_home"
  export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$work/ros_home"
  export PATH="/usr/bin:$PATH"  # roscore and rospy live with Debian's python3
  roscore -p "$port" > "$work/roscore.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 1 60); do
    if rosparam list > /dev/null 2>&1; then return 0; fi
    sleep 0.5
  done
  cat "$work/roscore.log"
  echo "FAIL: roscore did not start"
  exit 1
}
begin_ros_test() {
  rm -rf "$1"
  start_roscore "$1" $(($2 + ($$ % 500)))
}
