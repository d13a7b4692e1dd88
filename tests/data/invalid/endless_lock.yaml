# invalid: a lock time of a million seconds (its matrices overflowed, naming no field)
format: yardopt/1
name: small
units: {length: m, time: s}
terminal:
  rails_length: 120
  tracks:
    - id: T1
      y: 4
      deck_height: 1.2
      flatcars:
        - {id: W01, x: 10, length: 14.6, slots: [A]}
        - {id: W02, x: 30, length: 26.5, slots: {A: 6.7, B: 19.8}}
  lanes:
    - {id: L1, y: 20}
  blocks:
    - {id: B1, x: 70, y: 8, bays: 5, rows: 3, tiers: 2}
cranes:
  - id: C1
    start: {x: 0, y: 10}
    gantry: {speed: 2, acceleration: 0.3}
    trolley: {speed: 1.5, acceleration: 0.3}
    hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.3}
    travel_height: 10
    lock_time: 1.0e+6
moves:
  - {id: M1, container: C001, from: lane L1 x 12, to: flatcar W01 slot A, release: 5, due: 900}
  - {id: M2, container: C002, from: block B1 bay 2 row 1 tier 1, to: flatcar W02 slot B}
  - {id: M3, container: C003, from: {flatcar: W02, slot: A}, to: {block: B1, bay: 4, row: 3, tier: 2}}
