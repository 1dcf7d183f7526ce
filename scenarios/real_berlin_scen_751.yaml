# Berlin street crossing: Moving AI benchmark problem of moderate length (60.4 m optimal
# 8-connected, point robot) across the open middle of Berlin_0_256.
# Start and goal: Berlin_0_256.map.scen line index 751 (0-based).
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 61.226 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_berlin_scen_751
world:
  file: ../../shared/data/movingai/Berlin_0_256.map
  resolution: 0.2
problem: {scen: ../../shared/data/movingai/Berlin_0_256.map.scen, index: 751}
time_limit: 500
map: {side: 12}
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
