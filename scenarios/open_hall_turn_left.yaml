# Turn left at every intersection, across an open hall (paper Sec. VI-E: the
# turn mission crosses an atrium). Corridor A enters a 12 x 16 m hall; in the
# hall every ring candidate is free, so no branch can be told from another and
# the checkpoint guides as in a goal-directed mission; corridor B leaves the
# hall to a T junction, where the robot turns left to the checkpoint.
# The map (scenarios/maps/open_hall.pgm) was drawn for this scenario.
name: open_hall_turn_left
world:
  file: maps/open_hall.yaml
start: [2, 12, 0]
goal: [33, 16]
mission: turn_left
map: {side: 9}
time_limit: 300
seed: 51
