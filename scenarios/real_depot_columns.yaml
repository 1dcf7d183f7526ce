# Depot open hall: across the whole depot past the rotated pallet at (14.5, 12) and between
# the rows of columns at y 8, 10.5 and 13 m.
# Start and goal chosen by hand.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 27.450 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_depot_columns
world:
  file: ../../shared/data/ros_maps/depot.yaml
start: [2.0, 13.0, -0.134]
goal: [28.0, 9.5]
time_limit: 300
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
