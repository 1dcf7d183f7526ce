#!/usr/bin/python3
"""A small omnidirectional robot with a tf tree, for the move_base tests of
clfnav_node (ros/test/move_base_test.sh): a latched map (8 x 6 m, a box in the
middle), the tf map -> odom (static, identity), odom -> base_link at 100 Hz
from integrating cmd_vel (body frame), and a static frame rviz_frame (map
rotated by +90 deg about (2, 1)) for goals in another frame. Publishing True
on sim/freeze_tf stops the odom -> base_link broadcasts (a localiser that
died); False resumes them. Anything on sim/republish_map publishes the map
again (a map server's update). Prints the smallest clearance to the box at exit
and exits 1 if the robot's footprint (0.2 m) ever touched it."""
import math
import sys

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import OccupancyGrid
from std_msgs.msg import Bool

RES, W, H = 0.05, 160, 120
BOX = (3.6, 4.4, 2.2, 3.8)  # x0, x1, y0, y1
START = (1.0, 3.0, 0.0)
FOOTPRINT = 0.2


def box_distance(x, y):
    dx = max(BOX[0] - x, 0.0, x - BOX[1])
    dy = max(BOX[2] - y, 0.0, y - BOX[3])
    return math.hypot(dx, dy)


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
    grid = OccupancyGrid()
    grid.header.frame_id = "map"
    grid.info.resolution = RES
    grid.info.width, grid.info.height = W, H
    grid.info.origin.orientation.w = 1.0
    grid.data = [100 if box_distance((i % W + 0.5) * RES, (i // W + 0.5) * RES) == 0.0 else 0
                 for i in range(W * H)]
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
    rospy.Subscriber("sim/republish_map", Bool, lambda _: map_pub.publish(grid))
    rate, dt = rospy.Rate(100), 0.01
    closest = float("inf")
    while not rospy.is_shutdown():
        vx, vy, w = state["cmd"]
        c, s = math.cos(state["yaw"]), math.sin(state["yaw"])
        state["x"] += (c * vx - s * vy) * dt
        state["y"] += (s * vx + c * vy) * dt
        state["yaw"] += w * dt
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
