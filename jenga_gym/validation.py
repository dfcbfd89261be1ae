"""Checks of arguments shared by the package and the agents: one definition of "an int in range".

A bool is an int to Python but never a count or an index to a caller, so both checks reject it.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

__all__ = ["is_int_in", "is_number_in", "is_finite_number"]


def is_int_in(value: Any, lo: int | None = None, hi: int | None = None) -> bool:
    """An integer (Python's or numpy's, not a bool) in [lo, hi]; a missing bound is no bound."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        return False
    return (lo is None or value >= lo) and (hi is None or value <= hi)


def is_number_in(value: Any, lo: float, hi: float) -> bool:
    """A real number (not a bool) in [lo, hi]; NaN is not."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    return lo <= value <= hi


def is_finite_number(value: Any) -> bool:
    """A real, finite number (Python's or numpy's, not a bool): the first half of a setting's range check."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)
