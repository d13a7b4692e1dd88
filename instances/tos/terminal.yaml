# The layout, cranes and trains a TOS export (export.csv) is imported onto:
#   yardopt import instances/tos/export.csv --mapping instances/tos/mapping.yaml \
#       --terminal instances/tos/terminal.yaml --out day.yaml
format: yardopt/1
start: 2026-05-04T06:00
timezone: Europe/Berlin
name: tos_example
description: 'The terminal of day_800_3rmg (4 tracks, one truck lane, yard block B1, 3 RMGs) with its trains on the clock: the layout a TOS export is imported onto.'
units: {length: m, time: s, speed: m/s, acceleration: m/s^2, mass: t, angle: deg}
assumptions:
- 'crane: Liebherr RMG (Felixstowe North Rail Terminal datasheet): gantry 1.92 m/s, trolley 1.67 m/s, hoist 0.5 m/s loaded and 1.0 m/s empty, lift 9.8 m'
- 'accelerations are assumed (no datasheet gives them): gantry 0.1, trolley 0.3, hoist 0.2 m/s^2'
- spreader lock and unlock take 10 s each (assumed)
- '4 tracks of 700 m (European rail-road terminals: 600-750 m, domain brief section 7), 4.5 m apart; truck lane and a yard block of 107 bays x 3 rows x 3 tiers beside them (a wide-span RMG: Chinese practice 15-60 m between rails, domain brief section 2)'
- 20 wagons a train, 80 ft (26.4 m) with two 40 ft slots (section 7)
- trains arrive through the day, 2 per track one after the other, and stay 3 to 5 h ('a few hours', section 7), at least 30 min apart on a track
- each slot brings a box with probability 0.85 and takes one away with the same (assumed); the box it brings comes off first
- '35% of train boxes go straight to or from a truck, the rest via the yard block, in a cell near the wagon (the TOS pre-plans it: section 7)'
- train trucks come by appointment while their train stands there; gate trucks uniformly over the day (assumed)
- unloading released at the train's arrival; every train box due at its departure; RMGs 25 m apart at least (portal plus gap, assumed)
terminal:
  rails_length: 860
  container_height: 2.591
  safety_distance: 25
  tracks:
  - id: T1
    y: 3
    deck_height: 1.2
    flatcars: []
  - id: T2
    y: 7.5
    deck_height: 1.2
    flatcars:
    - {id: TR02W01, x: 228.47, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W02, x: 254.87, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W03, x: 281.27, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W04, x: 307.67, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W05, x: 334.07, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W06, x: 360.47, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W07, x: 386.87, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W08, x: 413.27, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W09, x: 439.67, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W10, x: 466.07, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W11, x: 492.47, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W12, x: 518.87, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W13, x: 545.27, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W14, x: 571.67, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W15, x: 598.07, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W16, x: 624.47, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W17, x: 650.87, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W18, x: 677.27, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W19, x: 703.67, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
    - {id: TR02W20, x: 730.07, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR02}
  - id: T3
    y: 12
    deck_height: 1.2
    flatcars: []
  - id: T4
    y: 16.5
    deck_height: 1.2
    flatcars:
    - {id: TR04W01, x: 188.62, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W02, x: 215.02, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W03, x: 241.42, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W04, x: 267.82, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W05, x: 294.22, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W06, x: 320.62, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W07, x: 347.02, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W08, x: 373.42, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W09, x: 399.82, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W10, x: 426.22, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W11, x: 452.62, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W12, x: 479.02, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W13, x: 505.42, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W14, x: 531.82, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W15, x: 558.22, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W16, x: 584.62, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W17, x: 611.02, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W18, x: 637.42, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W19, x: 663.82, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
    - {id: TR04W20, x: 690.22, length: 26.4, slots: {A: 6.6, B: 19.8}, train: TR04}
  trains:
  - {id: TR02, track: T2, arrival: '2026-05-04T06:07:22', departure: '2026-05-04T09:09:21'}
  - {id: TR04, track: T4, arrival: '2026-05-04T07:49:11', departure: '2026-05-04T12:16:44'}
  lanes:
  - {id: L1, y: 22.5, chassis_height: 1.5}
  blocks:
  - {id: B1, x: 80, y: 26.5, bays: 107, rows: 3, tiers: 3, bay_pitch: 6.5, row_pitch: 2.8, tier_height: 2.591, ground_height: 0}
cranes:
- id: RMG1
  start: {x: 196.7, y: 22.5, z: 9.8}
  gantry: {speed: 1.92, acceleration: 0.1}
  trolley: {speed: 1.67, acceleration: 0.3}
  hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.2}
  reach:
    x: [0, 860]
    y: [0, 35.9]
  travel_height: 9.8
  lock_time: 10
  unlock_time: 10
  swing_limit_deg: 2
  residual_swing_deg: 0.5
  motion: zv
  capacity: 41
  trolley_mass: 30
  spreader_mass: 10
  cable_length: 6
  payload_offset: 1.3
- id: RMG2
  start: {x: 430, y: 22.5, z: 9.8}
  gantry: {speed: 1.92, acceleration: 0.1}
  trolley: {speed: 1.67, acceleration: 0.3}
  hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.2}
  reach:
    x: [0, 860]
    y: [0, 35.9]
  travel_height: 9.8
  lock_time: 10
  unlock_time: 10
  swing_limit_deg: 2
  residual_swing_deg: 0.5
  motion: zv
  capacity: 41
  trolley_mass: 30
  spreader_mass: 10
  cable_length: 6
  payload_offset: 1.3
- id: RMG3
  start: {x: 663.3, y: 22.5, z: 9.8}
  gantry: {speed: 1.92, acceleration: 0.1}
  trolley: {speed: 1.67, acceleration: 0.3}
  hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.2}
  reach:
    x: [0, 860]
    y: [0, 35.9]
  travel_height: 9.8
  lock_time: 10
  unlock_time: 10
  swing_limit_deg: 2
  residual_swing_deg: 0.5
  motion: zv
  capacity: 41
  trolley_mass: 30
  spreader_mass: 10
  cable_length: 6
  payload_offset: 1.3
