"""File formats: yardopt instances (YAML/JSON + CSV task lists)."""

from yardopt.io.atomic import atomic_write
from yardopt.io.instance_file import instance_to_dict, parse_instance, read_instance, write_instance

__all__ = ["atomic_write", "instance_to_dict", "parse_instance", "read_instance", "write_instance"]
