# Turn left at every intersection of the four-block scene (paper Sec. VI-E):
# from (-10, 0) heading +x, left at the T, left at the central cross, left at
# the far T, around the corner and back. The checkpoints only tell when the
# loop is complete; the turns choose where to go.
name: four_block_turn_left
world:
  generator: four_block_loop
start: [-10, 0, 0]
goals: [[-7, 4.5], [-14, 4.5], [-14, 0], [-10, 0]]
mission: turn_left
map: {side: 9}
time_limit: 900
seed: 35
