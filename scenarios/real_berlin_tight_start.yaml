# Tight start: the start is in a dead-end street three cells (0.6 m) wide, one cell wider
# than the 0.4 m robot, cut 1 m deep into the block at the top of Berlin_0_256
# (free band y 47.8..48.4 m); the start, 0.07 m below the street's centre line, has
# clearance 0.230 m to the occupied squares below it: the 0.2 m disc does not overlap
# them but has less than 0.2 + 0.15 + 0.141 m (and less than the footprint plus half a
# 0.05 m local-map cell diagonal). The way out is 0.8 m west into the wide street at
# x < 35.6 m, then south-west. (At the centre line, clearance 0.300 m, it completes today.)
# Street from scripts/find_real_map_cases.py tight --narrow (Berlin, --resolution 0.2),
# start moved off the centre line by hand; goal chosen by hand in the open street to the
# south-west.
# Referee: /work/shared/tools/footprint_optimum.py (radius 0.2 m) gives 9.857 m;
# time_limit = max(300, 4 x optimum / 0.5 m/s).
name: real_berlin_tight_start
world:
  file: ../../shared/data/movingai/Berlin_0_256.map
  resolution: 0.2
start: [36.3, 48.03, -2.690]
goal: [28.0, 44.0]
time_limit: 300
seed: 1
global: {prior_map: true}  # the map is known, as with a map server
