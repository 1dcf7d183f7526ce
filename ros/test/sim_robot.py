#!/usr/bin/python3
"""A small simulated omnidirectional robot for the clfnav_node integration
test: publishes a latched map (8 x 6 m, a box in the middle) and odometry at
100 Hz, integrates cmd_vel (body frame), sends a goal, and exits 0 once the
robot is within 0.55 m of it (system.goal_tolerance 0.5 m) with a "completed" status and never inside the
box; exits 1 on timeout or collision."""
import math
import sys

import rospy
from box_world import FOOTPRINT, box_distance, integrate, occupancy_grid
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from std_msgs.msg import String

GOAL = (6.5, 3.0)


def main():
    rospy.init_node("sim_robot")
    grid = occupancy_grid()
    map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True)
    odom_pub = rospy.Publisher("odom", Odometry, queue_size=10)
    goal_pub = rospy.Publisher("move_base_simple/goal", PoseStamped, queue_size=1, latch=True)
    state = {"x": 1.0, "y": 3.0, "yaw": 0.0, "cmd": (0.0, 0.0, 0.0), "status": "", "cmds": 0}

    def on_cmd(t):
        state["cmd"] = (t.linear.x, t.linear.y, t.angular.z)
        state["cmds"] += 1

    def on_status(s):
        state["status"] = s.data
        rospy.loginfo("status: %s", s.data)

    rospy.Subscriber("cmd_vel", Twist, on_cmd)
    rospy.Subscriber("clfnav/mission_status", String, on_status)
    map_pub.publish(grid)
    rate, dt = rospy.Rate(100), 0.01
    start = rospy.get_time()
    goal_sent = False
    collided = False
    closest = float("inf")
    while not rospy.is_shutdown():
        integrate(state, dt)
        closest = min(closest, box_distance(state["x"], state["y"]))
        collided |= closest < FOOTPRINT
        odom = Odometry()
        odom.header.stamp = rospy.Time.now()
        odom.header.frame_id = "map"
        odom.pose.pose.position.x, odom.pose.pose.position.y = state["x"], state["y"]
        odom.pose.pose.orientation.z = math.sin(state["yaw"] / 2)
        odom.pose.pose.orientation.w = math.cos(state["yaw"] / 2)
        odom_pub.publish(odom)
        elapsed = rospy.get_time() - start
        if not goal_sent and elapsed > 2.0:
            g = PoseStamped()
            g.header.frame_id = "map"
            g.pose.position.x, g.pose.position.y = GOAL
            g.pose.orientation.w = 1.0
            goal_pub.publish(g)
            goal_sent = True
        near = math.hypot(state["x"] - GOAL[0], state["y"] - GOAL[1]) < 0.55  # system.goal_tolerance 0.5
        if near and state["status"].startswith("completed"):
            print(f"reached the goal in {elapsed:.1f} s after {state['cmds']} commands; "
                  f"closest approach to the box {closest:.3f} m, collided: {collided}")
            return 1 if collided else 0
        if elapsed > 90.0 or state["status"].startswith(("failed", "invalid", "timeout")):
            print(f"FAIL at ({state['x']:.2f}, {state['y']:.2f}) after {elapsed:.1f} s: "
                  f"status '{state['status']}', {state['cmds']} commands")
            return 1
        rate.sleep()
    return 1


if __name__ == "__main__":
    sys.exit(main())
