# Long street mission (> 100 m) on Boston_1_1024 (205 m square at 0.2 m per cell).
# Start and goal: Boston_1_1024.map.scen line index 1250 (0-based), scen optimal length
# 503.6 cells = 100.7 m.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 100.660 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_boston_scen_1250
world:
  file: ../../shared/data/movingai/Boston_1_1024.map
  resolution: 0.2
problem: {scen: ../../shared/data/movingai/Boston_1_1024.map.scen, index: 1250}
time_limit: 850
map: {side: 12}
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
