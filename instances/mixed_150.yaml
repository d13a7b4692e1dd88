format: yardopt/1
name: mixed_150
description: 'Mixed loading and unloading of a train with a yard block and trucks: 150 moves (generated, seed 7).'
units: {length: m, time: s, speed: m/s, acceleration: m/s^2, mass: t, angle: deg}
assumptions:
- 'crane: Liebherr RMG (Felixstowe North Rail Terminal datasheet): gantry 1.92 m/s, trolley 1.67 m/s, hoist 0.5 m/s loaded and 1.0 m/s empty, lift 9.8 m'
- 'accelerations are assumed (no datasheet gives them): gantry 0.1, trolley 0.3, hoist 0.2 m/s^2'
- spreader lock and unlock take 10 s each (assumed)
- 2 loading track(s) 4.5 m apart from y = 3 m, truck lane at y = 13.5 m, yard block of 143 bays x 2 rows x 3 tiers beyond it
- move kinds drawn with shares flatcar->block 35%, flatcar->lane 10%, block->flatcar 30%, lane->flatcar 10%, lane->block 8%, block->lane 4%, block->block 3%
- 'the yard block''s stacking order is not modelled: any cell can be picked or filled'
- each truck parks in the lane beside the flatcar or bay its box comes from or goes to
- truck arrivals uniform over 22500 s; loading moves due at the cut-off 28125 s
terminal:
  rails_length: 972
  container_height: 2.591
  tracks:
  - id: T1
    y: 3
    deck_height: 1.2
    flatcars:
    - {id: W001, x: 20, length: 14.6, slots: {A: 7.3}}
    - {id: W002, x: 35.6, length: 14.6, slots: {A: 7.3}}
    - {id: W003, x: 51.2, length: 14.6, slots: {A: 7.3}}
    - {id: W004, x: 66.8, length: 14.6, slots: {A: 7.3}}
    - {id: W005, x: 82.4, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W006, x: 109.9, length: 14.6, slots: {A: 7.3}}
    - {id: W007, x: 125.5, length: 14.6, slots: {A: 7.3}}
    - {id: W008, x: 141.1, length: 14.6, slots: {A: 7.3}}
    - {id: W009, x: 156.7, length: 14.6, slots: {A: 7.3}}
    - {id: W010, x: 172.3, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W011, x: 199.8, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W012, x: 227.3, length: 14.6, slots: {A: 7.3}}
    - {id: W013, x: 242.9, length: 14.6, slots: {A: 7.3}}
    - {id: W014, x: 258.5, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W015, x: 286, length: 14.6, slots: {A: 7.3}}
    - {id: W016, x: 301.6, length: 14.6, slots: {A: 7.3}}
    - {id: W017, x: 317.2, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W018, x: 344.7, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W019, x: 372.2, length: 14.6, slots: {A: 7.3}}
    - {id: W020, x: 387.8, length: 14.6, slots: {A: 7.3}}
    - {id: W021, x: 403.4, length: 14.6, slots: {A: 7.3}}
    - {id: W022, x: 419, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W023, x: 446.5, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W024, x: 474, length: 14.6, slots: {A: 7.3}}
    - {id: W025, x: 489.6, length: 14.6, slots: {A: 7.3}}
    - {id: W026, x: 505.2, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W027, x: 532.7, length: 14.6, slots: {A: 7.3}}
    - {id: W028, x: 548.3, length: 14.6, slots: {A: 7.3}}
    - {id: W029, x: 563.9, length: 14.6, slots: {A: 7.3}}
    - {id: W030, x: 579.5, length: 14.6, slots: {A: 7.3}}
    - {id: W031, x: 595.1, length: 14.6, slots: {A: 7.3}}
    - {id: W032, x: 610.7, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W033, x: 638.2, length: 14.6, slots: {A: 7.3}}
    - {id: W034, x: 653.8, length: 14.6, slots: {A: 7.3}}
    - {id: W035, x: 669.4, length: 14.6, slots: {A: 7.3}}
    - {id: W036, x: 685, length: 14.6, slots: {A: 7.3}}
    - {id: W037, x: 700.6, length: 14.6, slots: {A: 7.3}}
    - {id: W038, x: 716.2, length: 14.6, slots: {A: 7.3}}
    - {id: W039, x: 731.8, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W040, x: 759.3, length: 14.6, slots: {A: 7.3}}
    - {id: W041, x: 774.9, length: 14.6, slots: {A: 7.3}}
    - {id: W042, x: 790.5, length: 14.6, slots: {A: 7.3}}
    - {id: W043, x: 806.1, length: 14.6, slots: {A: 7.3}}
    - {id: W044, x: 821.7, length: 14.6, slots: {A: 7.3}}
    - {id: W045, x: 837.3, length: 14.6, slots: {A: 7.3}}
    - {id: W046, x: 852.9, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W047, x: 880.4, length: 26.5, slots: {A: 6.7, B: 19.8}}
  - id: T2
    y: 7.5
    deck_height: 1.2
    flatcars:
    - {id: W048, x: 20, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W049, x: 47.5, length: 14.6, slots: {A: 7.3}}
    - {id: W050, x: 63.1, length: 14.6, slots: {A: 7.3}}
    - {id: W051, x: 78.7, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W052, x: 106.2, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W053, x: 133.7, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W054, x: 161.2, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W055, x: 188.7, length: 14.6, slots: {A: 7.3}}
    - {id: W056, x: 204.3, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W057, x: 231.8, length: 14.6, slots: {A: 7.3}}
    - {id: W058, x: 247.4, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W059, x: 274.9, length: 14.6, slots: {A: 7.3}}
    - {id: W060, x: 290.5, length: 14.6, slots: {A: 7.3}}
    - {id: W061, x: 306.1, length: 14.6, slots: {A: 7.3}}
    - {id: W062, x: 321.7, length: 14.6, slots: {A: 7.3}}
    - {id: W063, x: 337.3, length: 14.6, slots: {A: 7.3}}
    - {id: W064, x: 352.9, length: 14.6, slots: {A: 7.3}}
    - {id: W065, x: 368.5, length: 14.6, slots: {A: 7.3}}
    - {id: W066, x: 384.1, length: 14.6, slots: {A: 7.3}}
    - {id: W067, x: 399.7, length: 14.6, slots: {A: 7.3}}
    - {id: W068, x: 415.3, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W069, x: 442.8, length: 14.6, slots: {A: 7.3}}
    - {id: W070, x: 458.4, length: 14.6, slots: {A: 7.3}}
    - {id: W071, x: 474, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W072, x: 501.5, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W073, x: 529, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W074, x: 556.5, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W075, x: 584, length: 14.6, slots: {A: 7.3}}
    - {id: W076, x: 599.6, length: 14.6, slots: {A: 7.3}}
    - {id: W077, x: 615.2, length: 14.6, slots: {A: 7.3}}
    - {id: W078, x: 630.8, length: 14.6, slots: {A: 7.3}}
    - {id: W079, x: 646.4, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W080, x: 673.9, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W081, x: 701.4, length: 14.6, slots: {A: 7.3}}
    - {id: W082, x: 717, length: 14.6, slots: {A: 7.3}}
    - {id: W083, x: 732.6, length: 14.6, slots: {A: 7.3}}
    - {id: W084, x: 748.2, length: 14.6, slots: {A: 7.3}}
    - {id: W085, x: 763.8, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W086, x: 791.3, length: 14.6, slots: {A: 7.3}}
    - {id: W087, x: 806.9, length: 14.6, slots: {A: 7.3}}
    - {id: W088, x: 822.5, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W089, x: 850, length: 14.6, slots: {A: 7.3}}
    - {id: W090, x: 865.6, length: 14.6, slots: {A: 7.3}}
    - {id: W091, x: 881.2, length: 26.5, slots: {A: 6.7, B: 19.8}}
    - {id: W092, x: 908.7, length: 14.6, slots: {A: 7.3}}
    - {id: W093, x: 924.3, length: 26.5, slots: {A: 6.7, B: 19.8}}
  lanes:
  - {id: L1, y: 13.5, chassis_height: 1.5}
  blocks:
  - {id: B1, x: 20, y: 17.5, bays: 143, rows: 2, tiers: 3, bay_pitch: 6.5, row_pitch: 2.8, tier_height: 2.591, ground_height: 0}
cranes:
- id: RMG1
  start: {x: 10, y: 13.5, z: 9.8}
  gantry: {speed: 1.92, acceleration: 0.1}
  trolley: {speed: 1.67, acceleration: 0.3}
  hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.2}
  reach:
    x: [0, 972]
    y: [0, 24.1]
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
moves_csv: mixed_150.moves.csv
