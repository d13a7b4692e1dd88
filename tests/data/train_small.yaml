# A train worked in place: three boxes come off its wagons, three go on into the same
# slots (each waits for the slot to be emptied), trucks and a yard block on the side.
format: yardopt/1
name: train_small
units: {length: m, time: s}
terminal:
  rails_length: 160
  trains:
    - {id: TR1, track: T1, arrival: 100, departure: 2400}
  tracks:
    - id: T1
      y: 4
      deck_height: 1.2
      flatcars:
        - {id: W01, x: 20, length: 26.5, slots: {A: 6.7, B: 19.8}, train: TR1}
        - {id: W02, x: 48, length: 14.6, slots: [A], train: TR1}
  lanes:
    - {id: L1, y: 20}
  blocks:
    - {id: B1, x: 20, y: 24, bays: 10, rows: 3, tiers: 2}
cranes:
  - id: C1
    start: {x: 5, y: 12}
    gantry: {speed: 1.92, acceleration: 0.1}
    trolley: {speed: 1.67, acceleration: 0.3}
    hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.2}
    travel_height: 10
moves:
  - {id: U1, container: UNLD0001, from: flatcar W01 slot A, to: block B1 bay 2 row 1 tier 1}
  - {id: U2, container: UNLD0002, from: flatcar W01 slot B, to: lane L1 x 40, truck: T01, release: 300}
  - {id: U3, container: UNLD0003, from: flatcar W02 slot A, to: block B1 bay 7 row 2 tier 1}
  - {id: L1, container: LOAD0001, from: block B1 bay 3 row 3 tier 1, to: flatcar W01 slot A}
  - {id: L2, container: LOAD0002, from: lane L1 x 44, to: flatcar W01 slot B, truck: T02, release: 200}
  - {id: L3, container: LOAD0003, from: lane L1 x 55, to: flatcar W02 slot A, truck: T03, release: 0, due: 1800}
  - {id: Y1, container: YARD0001, from: lane L1 x 70, to: block B1 bay 9 row 1 tier 1, truck: T04, release: 50}
