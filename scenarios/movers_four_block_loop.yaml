# A person walks the loop the other way round, keeping to their right, in
# 3 m corridors: the robot meets them head-on on every side.
name: movers_four_block_loop
world:
  generator: four_block_loop
  params: {width: 3.0}
start: [-10, 0, 0]
goals: [[0, 0], [0, 9], [-14, 9], [-14, 0], [-10, 0]]
mission: waypoints
movers:
  - {radius: 0.3, speed: 0.7, mode: loop,
     waypoints: [[-0.6, -0.6], [-13.4, -0.6], [-13.4, 9.6], [-0.6, 9.6]]}
map: {side: 9}
time_limit: 400
seed: 68
