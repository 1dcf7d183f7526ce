#!/usr/bin/python3
"""Sends one move_base goal with a plain actionlib client and waits for the result,
as move_base users' code does:

    ros/scripts/send_goal.py X Y [--frame map] [--timeout 300]
    ros/scripts/send_goal.py --scenario-goal   (the first goal clfnav_sim_node set in ~goals)

Exits 0 when the goal SUCCEEDED, 1 otherwise (printing the state and the server's text)."""
import argparse
import sys
import time

import actionlib
import rosgraph
import rospy
from actionlib_msgs.msg import GoalStatus
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal

STATES = {getattr(GoalStatus, n): n for n in (
    "PENDING", "ACTIVE", "PREEMPTED", "SUCCEEDED", "ABORTED", "REJECTED", "PREEMPTING",
    "RECALLING", "RECALLED", "LOST")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("x", type=float, nargs="?")
    parser.add_argument("y", type=float, nargs="?")
    parser.add_argument("--frame", default="map")
    parser.add_argument("--timeout", type=float, default=300.0, help="[s] to wait for the result")
    parser.add_argument("--scenario-goal", action="store_true",
                        help="the first of /clfnav_sim/goals instead of X Y")
    args = parser.parse_args(rospy.myargv()[1:])
    for _ in range(120):  # a roslaunch started with us brings the master up first
        if rosgraph.is_master_online():
            break
        time.sleep(0.5)
    else:
        print(f"no ROS master at {rosgraph.get_master_uri()} within 60 s")
        return 1
    rospy.init_node("send_goal", anonymous=True)
    if args.scenario_goal:
        deadline = rospy.get_time() + 60.0
        while not rospy.has_param("/clfnav_sim/goals") and rospy.get_time() < deadline:
            rospy.sleep(0.2)  # clfnav_sim_node sets it when its world is built
        goals = rospy.get_param("/clfnav_sim/goals")
        args.x, args.y = goals[0], goals[1]
    if args.x is None or args.y is None:
        parser.error("give X Y or --scenario-goal")
    client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
    if not client.wait_for_server(rospy.Duration(60.0)):
        print("no move_base action server within 60 s")
        return 1
    goal = MoveBaseGoal()
    goal.target_pose.header.frame_id = args.frame
    goal.target_pose.header.stamp = rospy.Time.now()
    goal.target_pose.pose.position.x = args.x
    goal.target_pose.pose.position.y = args.y
    goal.target_pose.pose.orientation.w = 1.0
    start = rospy.get_time()
    client.send_goal(goal)
    if not client.wait_for_result(rospy.Duration(args.timeout)):
        client.cancel_goal()
        print(f"no result within {args.timeout:.0f} s: cancelled")
        return 1
    state = client.get_state()
    name = STATES.get(state, "?")
    print(f"goal ({args.x:.2f}, {args.y:.2f}) in {args.frame}: state {name} ({state}) after "
          f"{rospy.get_time() - start:.1f} s: {client.get_goal_status_text()}")
    return 0 if state == GoalStatus.SUCCEEDED else 1


if __name__ == "__main__":
    sys.exit(main())
