# A corridor loop with thin glass walls: the floor behind them is mapped as
# walkable; the Bresenham cleanup (paper Sec. VI-D) removes it. Goals are the
# generator's loop corners; the mission returns to the start.
name: glass_loop
world:
  generator: glass_loop
mission: return_to_start
map: {side: 9, glass_wall_cleanup: true}
seed: 34
