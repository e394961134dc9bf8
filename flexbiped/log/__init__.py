"""Run logs: CSV with a header row (one row per control period) and a JSON summary."""

from flexbiped.log.csv_log import read_csv, write_csv, write_json

__all__ = ["read_csv", "write_csv", "write_json"]
