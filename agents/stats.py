"""Interval estimates of success rates, one method for each kind of question, used by every table and figure.

* One policy's rate over a number of episodes (an evaluation, a point of a learning curve):
  :func:`wilson_interval`. Wilson's score interval keeps its coverage near the nominal 95% at the rates this
  benchmark reports most (0% and 100% over a few hundred episodes), where the normal approximation collapses
  to a zero-width interval.
* A training method's score over several training seeds (a sweep): :func:`seed_interval_estimates` (the
  interquartile mean and the mean) and :func:`seed_curve_band` (the mean learning curve), each with a 95%
  percentile stratified-bootstrap interval over the seeds (``rliable``, Agarwal et al. 2021, "Deep RL at the
  Edge of the Statistical Precipice"). The seed, not the episode, is the unit there: a few seeds vary far
  more than the episodes of one run.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import numpy as np

from jenga_gym.extras import require
from jenga_gym.validation import is_int_in

__all__ = ["wilson_interval", "DEFAULT_REPS", "seed_interval_estimates", "seed_curve_band", "cover_common_steps"]

DEFAULT_REPS = 2000  # bootstrap resamples of each interval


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


# -- across training seeds (rliable) ---------------------------------------------------------------
@contextmanager
def _seeded_global_rng(seed: int) -> Iterator[None]:
    """numpy's global generator seeded for the block, its state put back after: rliable's bootstrap draws its
    resamples from ``np.random`` and ignores its ``random_state`` argument (rliable 1.2)."""
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        yield
    finally:
        np.random.set_state(state)


def _rliable():
    """rliable's ``library`` and ``metrics`` modules (imported here: they take a second and pull in pandas),
    or an ImportError that says what to install."""
    require("ray", "interval estimates across seeds (rliable)")
    try:
        from rliable import library, metrics
    except Exception as exc:  # arch 7 (rliable's bootstrap) fails at import under pandas 3 with a TypeError
        raise ImportError(f"interval estimates across seeds need rliable, which failed to import "
                          f"({type(exc).__name__}: {exc}); rliable 1.2 needs arch < 8, which needs pandas < 3: "
                          f"pip install 'pandas<3'") from exc
    return library, metrics


def _check_reps(reps: int) -> None:
    if not is_int_in(reps, 1):
        raise ValueError(f"reps must be an int >= 1, got {reps!r}")


def seed_interval_estimates(values: Sequence[float], reps: int = DEFAULT_REPS, seed: int = 0) -> dict[str, Any]:
    """The interquartile mean and the mean of one score per training seed, each with a 95% stratified-bootstrap
    interval over the seeds (rliable, one task). With fewer than four seeds the IQM trims nothing and equals
    the mean.

    :param values: the score of each seed (e.g. its closing success rate), at least one
    :param reps: bootstrap resamples
    :param seed: of the bootstrap (the same seed gives the same intervals)
    :return: ``n``, ``iqm``, ``iqm_ci95`` [low, high], ``mean``, ``mean_ci95``
    """
    _check_reps(reps)
    if len(values) == 0:
        raise ValueError("seed_interval_estimates needs at least one value")
    library, metrics = _rliable()
    scores = np.asarray(values, dtype=float).reshape(-1, 1)  # (seeds, tasks)
    with _seeded_global_rng(seed):
        point, ci = library.get_interval_estimates(
            {"x": scores}, lambda x: np.array([metrics.aggregate_iqm(x), metrics.aggregate_mean(x)]), reps=reps)
    return {"n": len(values), "iqm": float(point["x"][0]), "iqm_ci95": [float(v) for v in ci["x"][:, 0]],
            "mean": float(point["x"][1]), "mean_ci95": [float(v) for v in ci["x"][:, 1]]}


def cover_common_steps(curves: Sequence[tuple[Sequence[int], Sequence[float]]]) -> bool:
    """Whether learning curves overlap in steps, so that :func:`seed_curve_band` can compare them: runs
    evaluated once each, after different numbers of steps (DAgger rounds with ``--eval-freq 0``), do not.

    :param curves: per seed, (timesteps, success rate at each), none empty
    """
    return max(min(steps) for steps, _ in curves) <= min(max(steps) for steps, _ in curves)


def seed_curve_band(curves: Sequence[tuple[Sequence[int], Sequence[float]]], reps: int = DEFAULT_REPS,
                    seed: int = 0) -> dict[str, Any]:
    """The mean over seeds of learning curves and a 95% bootstrap interval of that mean at each step (rliable's
    stratified bootstrap over seeds).

    The curves are compared at the evaluation steps they all have; if they share none (different
    ``--eval-freq``), each is interpolated linearly onto the union of their steps within the range they all
    cover. A step evaluated twice in one curve (a resumed run) keeps its later value.

    :param curves: per seed, (timesteps, success rate at each)
    :param reps: bootstrap resamples
    :param seed: of the bootstrap
    :return: ``timesteps``, ``mean``, ``ci95_low``, ``ci95_high`` (lists over the steps) and ``seeds``
    :raise ValueError: no curve, an empty one, or curves with no common range of steps
    """
    _check_reps(reps)
    if not curves or any(len(steps) == 0 for steps, _ in curves):
        raise ValueError("seed_curve_band needs at least one curve, each with at least one point")
    by_step = [dict(sorted({int(s): float(r) for s, r in zip(steps, rates, strict=True)}.items()))
               for steps, rates in curves]
    common = sorted(set.intersection(*(set(d) for d in by_step)))
    if common:
        grid = np.array(common)
        rows = [np.array([d[s] for s in common]) for d in by_step]
    else:
        if not cover_common_steps(curves):
            raise ValueError("the curves cover no common range of steps")
        lo, hi = max(min(d) for d in by_step), min(max(d) for d in by_step)
        grid = np.unique([s for d in by_step for s in d if lo <= s <= hi])
        rows = [np.interp(grid, list(d), list(d.values())) for d in by_step]
    library, metrics = _rliable()
    scores = np.stack(rows)[:, None, :]  # (seeds, 1 task, steps)
    with _seeded_global_rng(seed):
        point, ci = library.get_interval_estimates({"x": scores}, metrics.aggregate_mean, reps=reps)
    return {"timesteps": grid.tolist(), "mean": point["x"].tolist(), "ci95_low": ci["x"][0].tolist(),
            "ci95_high": ci["x"][1].tolist(), "seeds": len(curves)}
