# Warehouse shelf rows: from the aisle between the first and second lower shelf rows to
# the next aisle; the straight line crosses the second row (x -3..-1 m, y -22..-4 m), the
# way is round its top or bottom end.
# Start and goal chosen by hand in the two aisles.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 21.450 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_warehouse_shelf_rows
world:
  file: ../../shared/data/ros_maps/warehouse.yaml
start: [-5.5, -20.0, 0.954]
goal: [3.0, -8.0]
time_limit: 300
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
