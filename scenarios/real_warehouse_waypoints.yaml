# Warehouse slalom (waypoints): over the top end of the second lower shelf row and under
# the bottom end of the third; three legs.
# Start and goals chosen by hand in the aisles.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 46.909 m (sum of the legs);
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_warehouse_waypoints
world:
  file: ../../shared/data/ros_maps/warehouse.yaml
start: [-12.5, -12.0, 0.960]
goals: [[-5.5, -2.0], [2.0, -12.0], [10.0, -20.0]]
mission: waypoints
time_limit: 400
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
