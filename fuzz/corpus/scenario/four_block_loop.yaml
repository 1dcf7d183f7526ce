# Four blocks with a central cross and perimeter corridors: a loop of goals
# (0,0) -> (0,9) -> (-14,9) -> (-14,0) -> (-10,0) as in the original.
name: four_block_loop
world:
  generator: four_block_loop
start: [-10, 0, 0]
goals: [[0, 0], [0, 9], [-14, 9], [-14, 0], [-10, 0]]
mission: waypoints
map: {side: 9}
seed: 32
