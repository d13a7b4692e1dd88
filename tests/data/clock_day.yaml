# ten_moves' layout with clock times: the day starts at 06:00 in Berlin
format: yardopt/1
name: clock_day
start: 2026-05-04T06:00
timezone: Europe/Berlin
terminal:
  rails_length: 200
  tracks:
    - id: T1
      y: 4
      flatcars:
        - {id: W01, x: 10, length: 14.6, slots: {A: 7.3}, train: IC1}
        - {id: W02, x: 30, length: 14.6, slots: {A: 7.3}, train: IC1}
  trains:
    - {id: IC1, track: T1, arrival: "2026-05-04T06:00", departure: "07:10"}
  lanes:
    - {id: L1, y: 20}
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
    motion: kinematic
moves:
  - {id: M1, container: ABCU0000001, from: lane L1 x 20, to: flatcar W01 slot A, truck: TR1, release: "06:05"}
  - {id: M2, container: ABCU0000002, from: lane L1 x 40, to: flatcar W02 slot A, truck: TR2, release: "2026-05-04T06:10:30+02:00"}
  - {id: M3, container: ABCU0000003, from: lane L1 x 60, to: lane L1 x 80, release: 900, due: 2026-05-04 06:40:00}
