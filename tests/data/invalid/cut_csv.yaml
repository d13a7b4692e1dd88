# invalid: the moves CSV cut mid-row (a copy interrupted)
name: small_csv
terminal:
  rails_length: 120
  tracks:
    - {id: T1, y: 4, flatcars: [{id: W01, x: 10, length: 14.6, slots: [A]}, {id: W02, x: 40, length: 14.6, slots: [A]}]}
  lanes: [{id: L1, y: 20}]
cranes:
  - id: C1
    start: {x: 0, y: 10}
    gantry: {speed: 2, acceleration: 0.3}
    trolley: {speed: 1.5, acceleration: 0.3}
    hoist: {speed_loaded: 0.5, speed_empty: 1, acceleration: 0.3}
    travel_height: 10
moves_csv: cut_csv.moves.csv
