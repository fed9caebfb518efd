"""Reading a benchmark's target ("≤ 100 µs, ≥ 400× ikpy") and judging a figure against it.

Targets stay the short text the issues write; each comma-separated clause is a comparison
(≤ ≥ < > =, or none: the figure must equal the number, as "100 %" or "0"), a number, and
either the figure's unit or its first word ("µs" for "µs per goal"; time units convert: "≤ 1 s"
for a figure in ms), a "×" (the clause
is about the ratio to the peer, as is "ratio ≥ 20"), or nothing. A clause that cannot be read,
or a ratio with no peer measured, is not judged (None): a missing check is never a pass.
"""

from __future__ import annotations

import math
import operator
import re

_CLAUSE = re.compile(
    r"^(?P<ratio>ratio\s*)?(?P<op>≤|≥|<=|>=|<|>|=)?\s*"
    r"(?P<number>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(?P<rest>.*)$"
)
_OPS = {
    "≤": operator.le,
    "<=": operator.le,
    "≥": operator.ge,
    ">=": operator.ge,
    "<": operator.lt,
    ">": operator.gt,
    "=": None,
    None: None,
}
_SECONDS = {"s": 1.0, "ms": 1e-3, "µs": 1e-6, "us": 1e-6, "ns": 1e-9}


def _equal(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)


def clause_met(clause: str, value: float | None, unit: str, ratio: float | None) -> bool | None:
    m = _CLAUSE.match(clause.strip())
    if not m:
        return None
    wanted = float(m["number"])
    rest = m["rest"].strip()
    base = unit.split()[0] if unit.split() else unit  # "µs per goal" is judged in µs
    if m["ratio"] or rest.startswith("×"):
        figure = ratio
    elif rest in ("", unit, base):
        figure = value
    elif rest in _SECONDS and base in _SECONDS:
        figure, wanted = value, wanted * _SECONDS[rest] / _SECONDS[base]
    else:
        return None
    if figure is None or not math.isfinite(figure):
        return None
    op = _OPS[m["op"]]
    if op is None:
        return _equal(figure, wanted)
    # "≤ 10" is met by 10 printed from 10.000000000002: rounding is not a miss
    return bool(op(figure, wanted) or (op in (operator.le, operator.ge) and _equal(figure, wanted)))


def target_met(target: str | None, value: float | None, unit: str, ratio: float | None = None) -> bool | None:
    """True when every clause holds, False when one fails, None when there is no target or a
    clause could not be judged (and none failed)."""
    if not target:
        return None
    verdicts = [clause_met(c, value, unit, ratio) for c in target.split(",")]
    if any(v is False for v in verdicts):
        return False
    return None if any(v is None for v in verdicts) else True
