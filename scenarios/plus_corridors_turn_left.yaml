# "+" corridors: turn left at the first intersection (paper Sec. VI-E, Fig. 12).
# The checkpoint up the left branch tells when the mission is complete.
name: plus_corridors_turn_left
world:
  generator: plus_corridors
  params: {size_x: 30, size_y: 20, width: 1.6, crossings: 2}
goal: [10, 17]
mission: turn_left
time_limit: 300
map: {side: 9}
seed: 31
