# Walkers on the undulating Wave Field, and one crossing the robot's way.
name: movers_wave_field
world:
  generator: wave_field
  params: {size_x: 30, size_y: 20, amplitude: 1.5, wavelength: 10, ripple: 0.25}
movers:
  - {mode: random, count: 4, radius: 0.3, speed: 0.6, region: [2, 2, 28, 18]}
  - {radius: 0.3, speed: 0.8, mode: back_and_forth, waypoints: [[15, 3], [15, 17]]}
mission: go_to_goal
time_limit: 300
seed: 65
