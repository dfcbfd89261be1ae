"""Tests of the one interval method for success rates (agents/stats.py) and of its use in the
learning-curve figure."""

from __future__ import annotations

import numpy as np
import pytest

from agents.plots import plot_learning_curve
from agents.stats import wilson_interval


def test_wilson_interval_rejects_bad_counts():
    for successes, trials in ((-1, 10), (11, 10), (0, -1)):
        with pytest.raises(ValueError, match="need 0 <= successes <= trials"):
            wilson_interval(successes, trials)
    for z in (0.0, -1.96, float("nan")):
        with pytest.raises(ValueError, match="z must be a finite number > 0"):
            wilson_interval(5, 10, z=z)


def test_wilson_interval_is_not_the_normal_approximation():
    # All successes or none: the normal approximation gives a zero-width interval, Wilson's does not.
    lo, hi = wilson_interval(0, 20)
    assert lo == 0.0 and 0.1 < hi < 0.2
    lo, hi = wilson_interval(20, 20)
    assert 0.8 < lo < 0.9 and hi == 1.0
    # The interval holds the observed rate and narrows with more trials.
    for k, n in ((3, 10), (30, 100)):
        lo, hi = wilson_interval(k, n)
        assert lo < k / n < hi
    assert np.ptp(wilson_interval(30, 100)) < np.ptp(wilson_interval(3, 10))


def test_learning_curve_bands_are_wilson_intervals():
    steps = np.array([1000, 2000, 3000])
    successes = np.array([[0] * 10, [1] * 3 + [0] * 7, [1] * 10])
    fig = plot_learning_curve({"run": (steps, successes)}, expert_rate=None)
    band = fig.axes[0].collections[0].get_paths()[0].vertices
    for step, row in zip(steps, successes, strict=True):
        ys = band[np.isclose(band[:, 0], step), 1]
        assert (ys.min(), ys.max()) == pytest.approx(wilson_interval(int(row.sum()), len(row)), abs=1e-12)
