"""Run logs: CSV with a header row (one row per control period) and a JSON summary."""

from flexbiped.log.csv_log import read_csv, write_csv, write_json
from flexbiped.log.json_text import json_safe, to_json

__all__ = ["json_safe", "read_csv", "to_json", "write_csv", "write_json"]
