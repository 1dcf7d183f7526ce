# A person walks down a 3 m corridor towards the robot (moving obstacles,
# docs/reactive.md "Moving obstacles"): the robot passes them on the side.
name: movers_oncoming_corridor
world:
  generator: plus_corridors
  params: {size_x: 30, size_y: 12, width: 3.0, crossings: 1}
movers:
  - {radius: 0.3, speed: 0.7, mode: back_and_forth, waypoints: [[27, 6], [3, 6]]}
time_limit: 300
seed: 61
