"""CSV and JSON writers with the conventions of DESIGN.md.

Floats at full precision (``repr``: round-trips exactly), booleans as 1/0, strings verbatim.
Files are written to a temporary name and renamed, so an interrupted run never leaves a
half-written log behind.
"""

from __future__ import annotations

import csv
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from flexbiped.log.json_text import to_json


def _cell(v: Any) -> str:
    if isinstance(v, bool | np.bool_):
        return "1" if v else "0"
    if isinstance(v, float | np.floating):
        return repr(float(v))
    if isinstance(v, int | np.integer):
        return str(int(v))
    return str(v)


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".part")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def write_csv(path: str | Path, columns: Mapping[str, Sequence[Any] | np.ndarray]) -> Path:
    """Write equal-length columns as CSV with a header row.

    Args:
        path: destination file.
        columns: ordered ``{name: values}``; every column has the same length.
    """
    path = Path(path)
    names = list(columns)
    lengths = {len(columns[n]) for n in names}
    if len(lengths) > 1:
        raise ValueError(f"columns differ in length: { {n: len(columns[n]) for n in names} }")
    cols = [columns[n].tolist() if isinstance(columns[n], np.ndarray) else columns[n]
            for n in names]
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(names)
    for row in zip(*cols, strict=True):
        w.writerow([_cell(v) for v in row])
    _atomic_write(path, buf.getvalue())
    return path


def read_csv(path: str | Path) -> dict[str, np.ndarray]:
    """Read a CSV written by :func:`write_csv`; numeric columns become float arrays."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty CSV")
    names, data = rows[0], rows[1:]
    out: dict[str, np.ndarray] = {}
    for j, n in enumerate(names):
        col = [r[j] for r in data]
        try:
            out[n] = np.array([float(v) for v in col])
        except ValueError:
            out[n] = np.array(col)
    return out


def write_json(path: str | Path, obj: Mapping[str, Any]) -> Path:
    """Write a JSON summary (numpy-safe; NaN and inf become null)."""
    path = Path(path)
    _atomic_write(path, to_json(dict(obj)) + "\n")
    return path
