# Dead-end corridor: the corridor between the two long upper shelf rows of the nav2
# warehouse points at the goal and ends in the wall at x = -10 m; the goal is 2.5 m behind
# that wall in the bay on the left. The way round is out of the corridor to the east, north
# round the top shelf row and back west along the top aisle, then down into the bay.
# Start and goal chosen by hand (scripts/find_real_map_cases.py greedy stops at
# (-8.6, 11.5), against the end wall).
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 40.455 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_warehouse_dead_end
world:
  file: ../../shared/data/ros_maps/warehouse.yaml
start: [10.0, 13.5, -3.075]
goal: [-12.5, 12.0]
time_limit: 350
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
