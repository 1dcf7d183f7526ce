# U-pocket: a U-shaped (inverted V) building block of Berlin_0_256 opens towards the start;
# the straight line start->goal enters the U at y ~ 35 m and its bottom (apex at (43.5, 39.8)) blocks it.
# The way is round either arm (left arm ends near x = 38 m, right arm near x = 48 m).
# Start and goal chosen by hand on the map (scripts/find_real_map_cases.py greedy: the
# straight-line sub-goal model is trapped at (43.8, 37.6), inside the U).
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 20.397 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_berlin_u_pocket
world:
  file: ../../shared/data/movingai/Berlin_0_256.map
  resolution: 0.2
start: [44.5, 30.0, 1.630]
goal: [43.5, 47.0]
time_limit: 300
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
