"""JSON text of a result: numpy-safe, non-finite floats as ``null`` (DESIGN.md, Logs).

Every JSON summary (``write_json``) and every ``--json`` line of the CLI goes through
:func:`to_json`, so the two never disagree on how a NaN or a numpy scalar is written.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np


def json_safe(obj: Any) -> Any:
    """A copy of ``obj`` that ``json.dumps`` accepts: numpy scalars/arrays become Python
    numbers/lists, non-finite floats ``None``, dict keys strings, tuples lists."""
    if isinstance(obj, np.ndarray):
        return [json_safe(x) for x in obj.tolist()]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(x) for x in obj]
    return obj


def to_json(obj: Any) -> str:
    """Serialize a result (dict, list, scalar) as indented JSON (numpy-safe, NaN -> null)."""
    return json.dumps(json_safe(obj), indent=2, sort_keys=False)
