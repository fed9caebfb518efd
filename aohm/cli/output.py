"""Shared output helpers for subcommands: JSON printing and film loading by suffix."""

from __future__ import annotations

import json
import sys

import numpy as np


def _default(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(type(o))


def print_json(obj) -> None:
    json.dump(obj, sys.stdout, default=_default, indent=2, ensure_ascii=False)
    sys.stdout.write("\n")


def rounded(v, digits: int = 6):
    return [round(float(x), digits) for x in np.asarray(v).ravel()]
