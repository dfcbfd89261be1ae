"""Interval estimates of success rates: one method (Wilson's score interval) for every table and figure.

The Wilson interval keeps its coverage near the nominal 95% at the rates this benchmark reports most
(0% and 100% over a few hundred episodes), where the normal approximation collapses to a zero-width
interval.
"""

from __future__ import annotations

import math

__all__ = ["wilson_interval"]


def wilson_interval(successes: int, trials: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval of a success rate (95% at the default ``z``).

    :param successes: number of successful trials, in [0, trials]
    :param trials: number of trials, >= 0; with none the interval is the whole of [0, 1]
    :param z: standard-normal quantile of the two-sided level (1.96: 95%, 2.576: 99%), > 0
    :return: (lower, upper) bounds of the rate, within [0, 1]
    :raises ValueError: counts out of range or a non-positive ``z``
    """
    if trials < 0 or not 0 <= successes <= trials:
        raise ValueError(f"need 0 <= successes <= trials, got successes={successes!r}, trials={trials!r}")
    if not (math.isfinite(z) and z > 0.0):
        raise ValueError(f"z must be a finite number > 0, got {z!r}")
    if trials == 0:
        return (0.0, 1.0)
    p = successes / trials
    denom = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))
