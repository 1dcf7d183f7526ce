"""Plan on a real map with the clfnav Python module and draw the result.

    PYTHONPATH=build/python python3 examples/plan_on_map.py

Loads the turtlebot3 SLAM map (ROS map_server format) from ../shared/data,
crops the robot-centric local map, runs the anytime CLF-RRT* for half a
second, and writes plan_on_map.png (cost layer, tree, plan, wayposes) with
the module's own image output.
"""
import os
import pathlib

import clfnav

root = pathlib.Path(__file__).resolve().parents[1]
world = clfnav.GridMap.load(str(root.parent / "shared" / "data" / "ros_maps" / "turtlebot3_world.yaml"))
start, goal = (-2.0, -0.5, 0.0), (1.8, 0.5)
local = clfnav.LocalMap(world, start, side=8.0)
planner = clfnav.Planner(footprint_radius=0.12)
plan = planner.plan(local, start, goal, seed=1, time_budget=0.5)
if plan.status != "exact":
    raise SystemExit(f"no exact plan: {plan.status}: {plan.reason}")
print(f"{plan.status}: cost {plan.cost:.2f} m after {plan.iterations} iterations, "
      f"{len(plan.wayposes)} wayposes")
out = pathlib.Path(os.environ.get("CLFNAV_EXAMPLE_OUT", "."))
out.mkdir(parents=True, exist_ok=True)
clfnav.save_plan_png(str(out / "plan_on_map.png"), local, planner, plan, "turtlebot3_world")
print(out / "plan_on_map.png")
