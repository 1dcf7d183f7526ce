#!/usr/bin/python3
"""move_base compatibility of clfnav_node, checked by a plain actionlib client
against ros/test/move_base_sim.py (ros/test/move_base_test.sh runs both):

  succeeds          a move_base goal is reached: SUCCEEDED, robot at the goal
  preempted         a second goal preempts the first (PREEMPTED), then SUCCEEDED
  cancel_stops      a cancel ends the goal (PREEMPTED) and cmd_vel is zero within
                    the reactive watchdog's time (reactive/max_pose_age)
  rviz_topics       while walking: ~local_plan and ~global_plan end near the goal,
                    ~local_costmap is the 8 m local map around the robot with the
                    box blocked, ~global_costmap has the goal cheapest, markers hold
                    the tree
  map_update        an updated map while a goal is walked: the goal goes on in
                    it and SUCCEEDED (not aborted)
  goal_in_obstacle  a goal inside the box is ABORTED with a reason
  rviz_goal         a move_base_simple/goal (RViz's topic) in another tf frame is
                    transformed into map and reached
  stale_tf_stops    tf going stale (the localiser stops) stops the robot within
                    the watchdog's time of the last transform (the node passes the
                    transform's age on); it walks on, and arrives, once tf resumes

Exits 0 when every case passes; prints one line per case."""
import math
import sys
import threading

import actionlib
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseActionResult, MoveBaseGoal
from nav_msgs.msg import OccupancyGrid, Path
from std_msgs.msg import Bool
from visualization_msgs.msg import MarkerArray

TOLERANCE = 0.55  # system.goal_tolerance 0.5 m, and the pose's last step


class Harness:
    def __init__(self):
        self.lock = threading.Lock()
        self.commands = []  # (arrival time, vx, vy, wz)
        self.results = []   # MoveBaseActionResult
        self.buffer = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.buffer)
        rospy.Subscriber("cmd_vel", Twist, self.on_cmd)
        rospy.Subscriber("move_base/result", MoveBaseActionResult, self.on_result)
        self.simple_goal = rospy.Publisher("move_base_simple/goal", PoseStamped, queue_size=1)
        self.freeze = rospy.Publisher("sim/freeze_tf", Bool, queue_size=1, latch=True)
        self.republish = rospy.Publisher("sim/republish_map", Bool, queue_size=1)
        self.latest = {}
        for topic, kind in (("local_plan", Path), ("global_plan", Path),
                            ("local_costmap", OccupancyGrid), ("global_costmap", OccupancyGrid),
                            ("markers", MarkerArray)):
            rospy.Subscriber("move_base/" + topic, kind, self.on_latest, topic)

    def on_latest(self, msg, topic):
        with self.lock:
            self.latest[topic] = msg

    def on_cmd(self, t):
        with self.lock:
            self.commands.append((rospy.get_time(), t.linear.x, t.linear.y, t.angular.z))

    def on_result(self, r):
        with self.lock:
            self.results.append(r)

    def client(self):
        c = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        if not c.wait_for_server(rospy.Duration(30.0)):
            raise RuntimeError("no move_base action server")
        return c

    def position(self):
        t = self.buffer.lookup_transform("map", "base_link", rospy.Time(0), rospy.Duration(1.0))
        return t.transform.translation.x, t.transform.translation.y

    def near(self, x, y):
        px, py = self.position()
        return math.hypot(px - x, py - y)

    def commands_since(self, t0):
        with self.lock:
            return [c for c in self.commands if c[0] >= t0]

    def moving(self, within=0.3):
        return any(abs(c[1]) + abs(c[2]) + abs(c[3]) > 1e-6
                   for c in self.commands_since(rospy.get_time() - within))


def goal(x, y, frame="map"):
    g = MoveBaseGoal()
    g.target_pose.header.frame_id = frame
    g.target_pose.header.stamp = rospy.Time.now()
    g.target_pose.pose.position.x, g.target_pose.pose.position.y = x, y
    g.target_pose.pose.orientation.w = 1.0
    return g


def last_nonzero(commands):
    moving = [c[0] for c in commands if abs(c[1]) + abs(c[2]) + abs(c[3]) > 1e-9]
    return max(moving) if moving else None


def stop_latency(commands, t0):
    """Seconds from t0 to the first stop command after the last walking one (when
    a robot that holds its last cmd_vel stands); inf when none came."""
    last = last_nonzero(commands)
    stops = [c[0] for c in commands
             if c[1:] == (0.0, 0.0, 0.0) and (last is None or c[0] > last)]
    return stops[0] - t0 if stops else float("inf")


def wait_moving(h, timeout=15.0):
    deadline = rospy.get_time() + timeout
    while not h.moving() and rospy.get_time() < deadline:
        rospy.sleep(0.05)
    return h.moving()


def walking_to(h, x, y):
    """A goal (x, y) sent and the robot walking for 1 s: (client, walking, now)."""
    c = h.client()
    c.send_goal(goal(x, y))
    walking = wait_moving(h) and (rospy.sleep(1.0) or True)
    return c, walking, rospy.get_time()


def stopped_since(h, t0, wait):
    """After `wait` s: the stop command's latency since t0, and whether the last
    command stands."""
    rospy.sleep(wait)
    after = h.commands_since(t0)
    return stop_latency(after, t0), bool(after) and after[-1][1:] == (0.0, 0.0, 0.0)


def check(name, ok, detail):
    print(f"{'PASS' if ok else 'FAIL'} {name}: {detail}", flush=True)
    return ok


def succeeds(h, watchdog):
    c = h.client()
    feedback = []
    start = rospy.get_time()
    c.send_goal(goal(6.5, 3.0), feedback_cb=lambda f: feedback.append(f.base_position))
    done = c.wait_for_result(rospy.Duration(60.0))
    took = rospy.get_time() - start
    state, d = c.get_state(), h.near(6.5, 3.0)
    rate = len(feedback) / took if took > 0 else 0.0
    # Feedback is the pose in map at ~feedback_rate (5 Hz).
    fed = rate >= 3.0 and all(f.header.frame_id == "map" for f in feedback) and \
        math.hypot(feedback[-1].pose.position.x - 6.5, feedback[-1].pose.position.y - 3.0) < 1.0
    return check("succeeds", done and state == GoalStatus.SUCCEEDED and d < TOLERANCE and fed,
                 f"state {state} '{c.get_goal_status_text()}', {d:.2f} m from the goal, "
                 f"feedback {rate:.1f} Hz")


def preempted(h, watchdog):
    a, b = h.client(), h.client()
    a.send_goal(goal(6.5, 0.8))
    rospy.sleep(2.0)
    b.send_goal(goal(6.5, 5.2))
    a.wait_for_result(rospy.Duration(5.0))
    done = b.wait_for_result(rospy.Duration(60.0))
    sa, sb, d = a.get_state(), b.get_state(), h.near(6.5, 5.2)
    return check("preempted",
                 sa == GoalStatus.PREEMPTED and done and sb == GoalStatus.SUCCEEDED
                 and d < TOLERANCE,
                 f"first {sa} '{a.get_goal_status_text()}', second {sb}, {d:.2f} m from it")


def cancel_stops(h, watchdog):
    c, walking, t0 = walking_to(h, 1.0, 5.0)
    c.cancel_goal()
    c.wait_for_result(rospy.Duration(5.0))
    latency, still = stopped_since(h, t0, 1.0)
    p0 = h.position()
    rospy.sleep(0.5)
    p1 = h.position()
    drift = math.hypot(p1[0] - p0[0], p1[1] - p0[1])
    return check("cancel_stops",
                 walking and c.get_state() == GoalStatus.PREEMPTED and latency <= watchdog
                 and still and drift < 1e-6,
                 f"state {c.get_state()}, stop command {latency * 1e3:.0f} ms after the "
                 f"cancel (watchdog {watchdog * 1e3:.0f} ms), stands: {still}, "
                 f"drift {drift:.3f} m")


def cell(grid, x, y):
    i = int((x - grid.info.origin.position.x) / grid.info.resolution)
    j = int((y - grid.info.origin.position.y) / grid.info.resolution)
    if 0 <= i < grid.info.width and 0 <= j < grid.info.height:
        return grid.data[j * grid.info.width + i]
    return None


def rviz_topics(h, watchdog):
    gx, gy = 1.0, 1.0  # from (1, 5) after cancel_stops: around the box's left side
    c = h.client()
    with h.lock:
        h.latest.clear()
    c.send_goal(goal(gx, gy))
    rospy.sleep(3.0)
    with h.lock:
        m = dict(h.latest)
    c.wait_for_result(rospy.Duration(60.0))
    problems = []
    for name in ("local_plan", "global_plan"):
        path = m.get(name)
        if path is None or not path.poses:
            problems.append(f"no {name}")
        elif path.header.frame_id != "map":
            problems.append(f"{name} in '{path.header.frame_id}'")
    gp = m.get("global_plan")
    if gp is not None and gp.poses:
        end = gp.poses[-1].pose.position
        if math.hypot(end.x - gx, end.y - gy) > 0.1:
            problems.append(f"global plan ends at ({end.x:.2f}, {end.y:.2f})")
    local = m.get("local_costmap")
    if local is None:
        problems.append("no local_costmap")
    else:
        side = local.info.width * local.info.resolution
        if not 7.0 <= side <= 9.0:
            problems.append(f"local map {side:.1f} m wide")
        if cell(local, 4.0, 3.0) not in (100, None):
            problems.append(f"box cell {cell(local, 4.0, 3.0)} in the local map")
    field = m.get("global_costmap")
    if field is None:
        problems.append("no global_costmap")
    else:
        at_goal, far = cell(field, gx, gy), cell(field, 1.0, 4.0)  # on the way
        if cell(field, 4.0, 3.0) != 100 or at_goal is None or far is None or \
                not 0 <= at_goal < far <= 99:
            problems.append(f"cost-to-go box {cell(field, 4.0, 3.0)}, goal {at_goal}, far {far}")
    markers = m.get("markers")
    if markers is None or not any(k.ns == "clfnav_tree" and k.points for k in markers.markers):
        problems.append("no tree markers")
    return check("rviz_topics", not problems and c.get_state() == GoalStatus.SUCCEEDED,
                 "; ".join(problems) or f"all five topics as expected, state {c.get_state()}")


def map_update(h, watchdog):
    c = h.client()
    c.send_goal(goal(1.0, 5.0))  # from (1, 1) after rviz_topics
    walking = wait_moving(h)
    while h.republish.get_num_connections() == 0:
        rospy.sleep(0.1)
    h.republish.publish(Bool(True))
    done = c.wait_for_result(rospy.Duration(60.0))
    d = h.near(1.0, 5.0)
    return check("map_update",
                 walking and done and c.get_state() == GoalStatus.SUCCEEDED and d < TOLERANCE,
                 f"state {c.get_state()} '{c.get_goal_status_text()}', {d:.2f} m from the goal")


def goal_in_obstacle(h, watchdog):
    c = h.client()
    c.send_goal(goal(4.0, 3.0))
    done = c.wait_for_result(rospy.Duration(10.0))
    text = c.get_goal_status_text()
    return check("goal_in_obstacle",
                 done and c.get_state() == GoalStatus.ABORTED and text.startswith("invalid: ")
                 and len(text) > len("invalid: "),
                 f"state {c.get_state()} '{text}'")


def rviz_goal(h, watchdog):
    # rviz_frame is map rotated by +90 deg about (2, 1): (0, -4) there is (6, 1) in map.
    # From (1, 5) after map_update: around the box.
    with h.lock:
        seen = len(h.results)
    g = PoseStamped()
    g.header.frame_id = "rviz_frame"
    g.header.stamp = rospy.Time.now()
    g.pose.position.x, g.pose.position.y = 0.0, -4.0
    g.pose.orientation.w = 1.0
    while h.simple_goal.get_num_connections() == 0:
        rospy.sleep(0.1)
    h.simple_goal.publish(g)
    deadline = rospy.get_time() + 60.0
    result = None
    while rospy.get_time() < deadline and result is None:
        with h.lock:
            if len(h.results) > seen:
                result = h.results[-1]
        rospy.sleep(0.1)
    d = h.near(6.0, 1.0)
    ok = result is not None and result.status.status == GoalStatus.SUCCEEDED and d < TOLERANCE
    return check("rviz_goal", ok,
                 f"result {None if result is None else result.status.status}, "
                 f"{d:.2f} m from (6, 1) in map")


def stale_tf_stops(h, watchdog):
    c, walking, t0 = walking_to(h, 1.0, 1.0)
    h.freeze.publish(Bool(True))
    latency, stands = stopped_since(h, t0, 1.5)
    bound = watchdog + 0.1  # tf's own latency and the poll period
    stopped = stands and latency <= bound
    h.freeze.publish(Bool(False))
    done = c.wait_for_result(rospy.Duration(60.0))
    d = h.near(1.0, 1.0)
    return check("stale_tf_stops",
                 walking and stopped and done and c.get_state() == GoalStatus.SUCCEEDED
                 and d < TOLERANCE,
                 f"stop command {latency * 1e3:.0f} ms after tf stopped (bound "
                 f"{bound * 1e3:.0f} ms), then state {c.get_state()}, {d:.2f} m from the goal")


def main():
    rospy.init_node("move_base_client_test")
    # With poses from tf the watchdog is ~transform_tolerance (0.2 s) unless
    # ~reactive/max_pose_age is set.
    watchdog = float(rospy.get_param("/move_base/reactive/max_pose_age",
                                     rospy.get_param("/move_base/transform_tolerance", 0.2)))
    h = Harness()
    deadline = rospy.get_time() + 30.0
    while rospy.get_time() < deadline:
        try:
            h.position()
            break
        except tf2_ros.TransformException:
            rospy.sleep(0.2)
    rospy.sleep(2.0)  # the node has the map and a pose
    results = [succeeds(h, watchdog), preempted(h, watchdog), cancel_stops(h, watchdog),
               rviz_topics(h, watchdog), map_update(h, watchdog), goal_in_obstacle(h, watchdog),
               rviz_goal(h, watchdog),
               stale_tf_stops(h, watchdog)]
    print(f"{sum(results)} of {len(results)} cases passed")
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main())
