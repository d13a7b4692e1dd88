# How this terminal operating system's export (export.csv) maps onto yardopt moves.
# yardopt import instances/tos/export.csv --mapping instances/tos/mapping.yaml \
#     --terminal instances/tos/terminal.yaml --out day.yaml
delimiter: ";"
# yardopt field: the export's column (id, container, from and to are required)
columns:
  id: WORK_ORDER
  container: CNTR_NO
  from: FROM_POS
  to: TO_POS
  size_ft: LENGTH_FT
  weight: GROSS_KG
  truck: TRUCK_PLATE
  release: TRUCK_ETA
  due: CUTOFF
# the export gives weights in kg (yardopt works in t)
weight_unit: kg
# its numbers' marks: 13.200 is thirteen thousand two hundred, 13,5 thirteen and a half
# (without these a number that reads both ways, such as 13,200, is refused)
decimal: ","
thousands: "."
# its date-times are day.month.year (Python strptime codes; without: ISO 8601 or seconds)
time_format: "%d.%m.%Y %H:%M:%S"
# place codes, tried in order: a regular expression (RE2 syntax, matched in linear
# time) with named groups, and the yardopt place it becomes (docs/instance-format.md,
# "Places"): literal text and {name} fields only; numbers lose leading zeros
places:
  - match: '^(?P<block>B\d+)-(?P<bay>\d+)-(?P<row>\d+)-(?P<tier>\d+)$'
    place: "block {block} bay {bay} row {row} tier {tier}"
  - match: '^(?P<wagon>TR\d+W\d+)-(?P<slot>[A-Z])$'
    place: "flatcar {wagon} slot {slot}"
  - match: '^LANE-(?P<lane>L\d+)-(?P<x>\d+(\.\d+)?)$'
    place: "lane {lane} x {x}"
# the export's other columns come along as each move's own fields (and come back as
# columns of the schedule): all of them (the default), or a list, or none ([])
keep: [ISO_TYPE, TRAIN_NO, CUSTOMER, HAZMAT_CLASS, CUSTOMS_HOLD]
