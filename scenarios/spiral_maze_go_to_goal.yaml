# A 30 x 30 m nested spiral maze, as a go-to-goal mission, with 2.5 m corridors; the goal is its centre.
name: spiral_maze_go_to_goal
world:
  generator: spiral_maze
  params: {size: 30, corridor: 2.5}
map: {side: 9}
time_limit: 2000
seed: 33
# A plain go-to-goal mission: the global layer's cost-to-go (without a prior
# map: the robot explores the unseen maze optimistically) leads round the
# spiral, where the paper's straight-line sub-goals stall at the first wall
# (spiral_maze.yaml walks it as a turn-left mission instead).
