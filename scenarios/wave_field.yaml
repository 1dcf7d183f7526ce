# The Wave Field (paper Sec. VI-E, Fig. 10): sinusoidal humps about 1.5 m
# valley-to-crest across the walking direction, with an orthogonal 0.25 m ripple.
name: wave_field
world:
  generator: wave_field
  resolution: 0.05
  params: {size_x: 30, size_y: 20, amplitude: 1.5, wavelength: 10, ripple: 0.25}
mission: go_to_goal
seed: 1
