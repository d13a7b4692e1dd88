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
# its date-times are day.month.year (Python strptime codes; without: ISO 8601 or seconds)
time_format: "%d.%m.%Y %H:%M:%S"
# place codes, tried in order: a regular expression with named groups, and the
# yardopt place it becomes (docs/instance-format.md, "Places"); numbers lose leading zeros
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
