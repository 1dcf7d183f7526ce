# A 30 x 30 m nested spiral maze with 2.5 m corridors; the goal is its centre.
name: spiral_maze
world:
  generator: spiral_maze
  params: {size: 30, corridor: 2.5}
map: {side: 9}
time_limit: 1200
seed: 33
