# Depot crossing: along the 1 m corridor between the two rows of boxes of the nav2 depot
# (y 3.8..4.8 m); a small fixture at (22.6, 4.0) narrows it, so the way may leave the
# corridor through an aisle between boxes.
# Start and goal chosen by hand at the two ends of the corridor.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 15.666 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_depot_crossing
world:
  file: ../../shared/data/ros_maps/depot.yaml
start: [13.0, 4.3, 0.000]
goal: [28.5, 4.3]
time_limit: 300
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
