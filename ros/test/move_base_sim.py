#!/usr/bin/python3
"""A small omnidirectional robot with a tf tree, for the move_base tests of
clfnav_node (ros/test/move_base_test.sh): a latched map (8 x 6 m, a box in the
middle), the tf map -> odom (static, identity), odom -> base_link at 100 Hz
from integrating cmd_vel (body frame), and a static frame rviz_frame (map
rotated by +90 deg about (2, 1)) for goals in another frame. Publishing True
on sim/freeze_tf stops the odom -> base_link broadcasts (a localiser that
died); False resumes them. Anything on sim/republish_map publishes an
updated map (a map server's update: one more obstacle cell in a corner). Prints the smallest clearance to the box at exit
and exits 1 if the robot's footprint (0.2 m) ever touched it."""
import math
import sys

import rospy
import tf2_ros
from box_world import FOOTPRINT, box_distance, integrate, occupancy_grid
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import Bool

START = (1.0, 3.0, 0.0)


def transform(parent, child, x, y, yaw, stamp):
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y = x, y
    t.transform.rotation.z = math.sin(yaw / 2)
    t.transform.rotation.w = math.cos(yaw / 2)
    return t


def main():
    rospy.init_node("move_base_sim")
    grid = occupancy_grid()
    map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True)
    map_pub.publish(grid)
    static = tf2_ros.StaticTransformBroadcaster()
    now = rospy.Time.now()
    static.sendTransform([transform("map", "odom", 0.0, 0.0, 0.0, now),
                          transform("map", "rviz_frame", 2.0, 1.0, math.pi / 2, now)])
    broadcaster = tf2_ros.TransformBroadcaster()
    state = {"x": START[0], "y": START[1], "yaw": START[2], "cmd": (0.0, 0.0, 0.0),
             "frozen": False}

    def on_cmd(t):
        state["cmd"] = (t.linear.x, t.linear.y, t.angular.z)

    def on_freeze(b):
        state["frozen"] = b.data
        rospy.loginfo("tf %s", "frozen" if b.data else "resumed")

    rospy.Subscriber("cmd_vel", Twist, on_cmd)
    rospy.Subscriber("sim/freeze_tf", Bool, on_freeze)

    def on_republish(_):
        # An updated map: a new small obstacle in a corner no test walks to.
        i, j = int(7.7 / 0.05), int(0.2 / 0.05)
        grid.data = list(grid.data)
        grid.data[j * grid.info.width + i] = 100
        map_pub.publish(grid)

    rospy.Subscriber("sim/republish_map", Bool, on_republish)
    rate, dt = rospy.Rate(100), 0.01
    closest = float("inf")
    while not rospy.is_shutdown():
        integrate(state, dt)
        closest = min(closest, box_distance(state["x"], state["y"]))
        if not state["frozen"]:
            broadcaster.sendTransform(transform("odom", "base_link", state["x"], state["y"],
                                                state["yaw"], rospy.Time.now()))
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break
    print(f"closest approach to the box {closest:.3f} m (footprint {FOOTPRINT} m)")
    return 0 if closest >= FOOTPRINT else 1


if __name__ == "__main__":
    sys.exit(main())
