# A 30 x 30 m nested spiral maze with 2.5 m corridors; the goal is its centre.
name: spiral_maze
world:
  generator: spiral_maze
  params: {size: 30, corridor: 2.5}
map: {side: 9}
time_limit: 2000
seed: 33
# The straight-line cost-to-goal of the sub-goal finder leads into the spiral's
# walls; the corridor-following mission walks it, with the centre as checkpoint.
mission: turn_left
