# Warehouse crossing: up the west aisle past the lower shelf rows and diagonally over the
# open floor to the east side (straight line free of shelves for the most part).
# Start and goal chosen by hand.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 41.785 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_warehouse_open_floor
world:
  file: ../../shared/data/ros_maps/warehouse.yaml
start: [-12.5, -20.0, 0.732]
goal: [12.0, 2.0]
time_limit: 350
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
