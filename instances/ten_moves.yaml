# A 10-move case with round numbers, small enough to time by hand
# (tests/test_evaluate.py does exactly that). Every unit is SI.
format: yardopt/1
name: ten_moves
description: >
  One RMG over one loading track, a truck lane and a small yard block works ten moves of
  every kind: trucks to flatcars (direct transshipment), yard to flatcar, flatcar to yard,
  flatcar to truck, truck to yard and one yard-to-yard reshuffle.
units: {length: m, time: s, speed: m/s, acceleration: m/s^2, mass: t, angle: deg}
assumptions:
  - round crane figures chosen for hand checking, not taken from a datasheet
  - container height 2.5 m (a round stand-in for 2.591 m)
terminal:
  rails_length: 200
  container_height: 2.5
  tracks:
    - id: T1
      y: 4
      deck_height: 1.0
      flatcars:
        - {id: W01, x: 10, length: 20, slots: {A: 5, B: 15}}
        - {id: W02, x: 32, length: 14, slots: {A: 7}}
        - {id: W03, x: 48, length: 14, slots: {A: 7}}
        - {id: W04, x: 64, length: 20, slots: {A: 5, B: 15}}
        - {id: W05, x: 86, length: 20, slots: {A: 5, B: 15}}
  lanes:
    - {id: L1, y: 20, chassis_height: 1.5}
  blocks:
    - {id: B1, x: 100, y: 8, bays: 4, rows: 2, tiers: 2, bay_pitch: 6, row_pitch: 3,
       tier_height: 2.5, ground_height: 0}
cranes:
  - id: RMG1
    start: {x: 0, y: 12, z: 8}
    gantry: {speed: 2.0, acceleration: 0.5}
    trolley: {speed: 1.0, acceleration: 0.5}
    hoist: {speed_loaded: 0.5, speed_empty: 1.0, acceleration: 0.5}
    reach: {x: [0, 200], y: [0, 24]}
    travel_height: 8
    lock_time: 5
    unlock_time: 5
    swing_limit_deg: 2
    residual_swing_deg: 0.5
    motion: kinematic
    capacity: 41
moves:
  - {id: M01, container: ABCU0000001, from: lane L1 x 20, to: flatcar W01 slot A, weight: 20, release: 0, truck: TR01}
  - {id: M02, container: ABCU0000002, from: lane L1 x 40, to: flatcar W02 slot A, weight: 22, release: 100, truck: TR02}
  - {id: M03, container: ABCU0000003, from: block B1 bay 1 row 1 tier 1, to: flatcar W01 slot B, weight: 18}
  - {id: M04, container: ABCU0000004, from: flatcar W03 slot A, to: block B1 bay 2 row 2 tier 1, weight: 25}
  - {id: M05, container: ABCU0000005, from: lane L1 x 70, to: flatcar W04 slot A, weight: 15, release: 300, truck: TR05}
  - {id: M06, container: ABCU0000006, from: block B1 bay 3 row 1 tier 2, to: flatcar W04 slot B, weight: 24, due: 1500}
  - {id: M07, container: ABCU0000007, from: flatcar W05 slot A, to: lane L1 x 90, weight: 12, release: 500, truck: TR07}
  - {id: M08, container: ABCU0000008, from: lane L1 x 110, to: block B1 bay 4 row 1 tier 1, weight: 19, release: 200, truck: TR08}
  - {id: M09, container: ABCU0000009, from: flatcar W05 slot B, to: block B1 bay 1 row 2 tier 1, weight: 21}
  - {id: M10, container: ABCU0000010, from: block B1 bay 2 row 1 tier 2, to: block B1 bay 4 row 2 tier 2, weight: 23}
