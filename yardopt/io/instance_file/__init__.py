"""Reading and writing yardopt instance files (YAML or JSON, plus CSV task lists).

The format is documented field by field in ``docs/instance-format.md``.
Unknown fields are errors (a mistyped ``relase`` must not pass silently);
free-form notes belong under ``metadata``.

The modules, each importing only those before it: :mod:`.fields` (the format's name
and units, one field read or written), :mod:`.document` (a file's YAML or JSON text
read), :mod:`.moves` (one move's mapping and the moves CSV, read and written),
:mod:`.sections` (the terminal and the cranes read), :mod:`.reading` (a file read into
an instance) and :mod:`.writing` (an instance written).
"""

from yardopt.io.instance_file.document import load_document
from yardopt.io.instance_file.fields import FORMAT, UNITS
from yardopt.io.instance_file.moves import (
    META,
    MOVE_COLUMNS,
    TIME_FIELDS,
    move_to_dict,
    parse_move,
    read_moves_csv,
)
from yardopt.io.instance_file.reading import parse_instance, read_instance
from yardopt.io.instance_file.writing import instance_to_dict, write_instance

__all__ = [
    "FORMAT",
    "META",
    "MOVE_COLUMNS",
    "TIME_FIELDS",
    "UNITS",
    "instance_to_dict",
    "load_document",
    "move_to_dict",
    "parse_instance",
    "parse_move",
    "read_instance",
    "read_moves_csv",
    "write_instance",
]
