# People cross the robot's corridor at both crossings, up and down, one fast.
name: movers_crossing_corridors
world:
  generator: plus_corridors
  params: {size_x: 30, size_y: 20, width: 2.0, crossings: 2}
movers:
  - {radius: 0.3, speed: 0.8, mode: back_and_forth, waypoints: [[10, 2], [10, 18]]}
  - {radius: 0.3, speed: 1.1, mode: back_and_forth, waypoints: [[20, 18], [20, 2]], start_time: 3}
time_limit: 300
seed: 62
