"""agents.curves: one run per label with Wilson bands, several seeds per label as a mean with a bootstrap band."""

from __future__ import annotations

import numpy as np
import pytest

from agents.curves import curves_figure, expand_runs, load_curve, main
from agents.stats import seed_curve_band, wilson_interval

STEPS = np.array([0, 500, 1000])
REPS = 300


def _run(folder, rates: list[float], episodes: int = 10, steps=STEPS):
    folder.mkdir(parents=True)
    successes = np.array([[1.0] * round(episodes * r) + [0.0] * (episodes - round(episodes * r)) for r in rates])
    np.savez(folder / "evaluations.npz", timesteps=np.asarray(steps), successes=successes)
    return folder


@pytest.fixture
def sweep_runs(tmp_path):
    """Three seeds of one method (a sweep's layout, with a set-aside folder) and one other run."""
    seeds = [_run(tmp_path / "sac" / f"Env_{n}", rates) for n, rates in
             ((1, [0.0, 0.3, 0.6]), (2, [0.1, 0.5, 0.9]), (3, [0.0, 0.6, 1.0]))]
    _run(tmp_path / "sac" / "Env_3.abandoned-1", [1.0, 1.0, 1.0])
    single = _run(tmp_path / "td3" / "Env_1", [0.0, 0.2, 0.4])
    return seeds, single


def _band_vertices(ax, gid: str | None = None, index: int | None = None) -> np.ndarray:
    collections = [c for c in ax.collections if gid is None or c.get_gid() == gid]
    return collections[0 if index is None else index].get_paths()[0].vertices


def test_several_seeds_are_a_mean_with_the_bootstrap_band(sweep_runs):
    seeds, single = sweep_runs
    groups = {"TD3": [load_curve(single)], "SAC": [load_curve(s) for s in seeds]}
    fig = curves_figure(groups, expert_rate=None, reps=REPS, seed=4)
    ax = fig.axes[0]
    rates = [(STEPS, load_curve(s)[1].mean(axis=1)) for s in seeds]
    expected = seed_curve_band(rates, reps=REPS, seed=4)
    (mean_line,) = [line for line in ax.lines if line.get_label().startswith("SAC: mean of 3 seeds")]
    np.testing.assert_allclose(mean_line.get_ydata(), np.mean([r for _, r in rates], axis=0))
    band = _band_vertices(ax, gid="band:SAC")
    for step, lo, hi in zip(expected["timesteps"], expected["ci95_low"], expected["ci95_high"], strict=True):
        ys = band[np.isclose(band[:, 0], step), 1]
        assert (ys.min(), ys.max()) == pytest.approx((lo, hi), abs=1e-12)
    assert expected["ci95_low"][2] < expected["mean"][2] < expected["ci95_high"][2]  # seeds differ: a real band
    # The single run keeps its Wilson band, and each seed is drawn thin under the mean.
    wilson = _band_vertices(ax, index=0)
    successes = load_curve(single)[1]
    for step, row in zip(STEPS, successes, strict=True):
        ys = wilson[np.isclose(wilson[:, 0], step), 1]
        assert (ys.min(), ys.max()) == pytest.approx(wilson_interval(int(row.sum()), len(row)), abs=1e-12)
    thin = [line for line in ax.lines if line.get_linewidth() < 1]
    assert sorted(tuple(line.get_ydata()) for line in thin) == sorted(tuple(r) for _, r in rates)


def test_runs_by_list_or_glob(sweep_runs, tmp_path):
    seeds, _ = sweep_runs
    assert expand_runs(str(tmp_path / "sac" / "Env_*")) == [str(s) for s in seeds]  # no abandoned folder
    assert expand_runs(f"{seeds[1]},{seeds[0]}") == [str(seeds[1]), str(seeds[0])]
    with pytest.raises(FileNotFoundError, match="matches no run folder"):
        expand_runs(str(tmp_path / "ppo" / "*"))


def test_command_line(sweep_runs, tmp_path, capsys):
    seeds, single = sweep_runs
    out = tmp_path / "curves.png"
    assert main([f"SAC={tmp_path / 'sac' / 'Env_*'}", f"SAC2={seeds[0]},{seeds[1]}", f"TD3={single}",
                 "--output", str(out), "--reps", str(REPS)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "3 curves from 6 runs" in capsys.readouterr().out
    for argv, message in (([f"A={tmp_path / 'none_*'}"], "matches no run folder"),
                          ([f"A={seeds[0]},,{seeds[1]}"], "empty run"),
                          ([f"A={seeds[0]}", f"A={seeds[1]}"], "label 'A' given twice"),
                          ([f"A={seeds[0]}", "--reps", "0"], "--reps must be >= 1")):
        with pytest.raises(SystemExit) as exit_info:
            main([*argv, "--output", str(tmp_path / "x.png")])
        assert exit_info.value.code == 2 and message in capsys.readouterr().err


def test_seeds_without_a_common_range_of_steps_are_a_usage_error(tmp_path, capsys):
    early = _run(tmp_path / "a", [0.0, 0.5], steps=[0, 10])
    late = _run(tmp_path / "b", [0.0, 0.5], steps=[20, 30])
    with pytest.raises(SystemExit) as exit_info:
        main([f"A={early},{late}", "--output", str(tmp_path / "x.png")])
    assert exit_info.value.code == 2 and "no common range of steps" in capsys.readouterr().err


def test_the_tower_track_reads_the_whole_builds(tmp_path, capsys):
    run = _run(tmp_path / "sac" / "Env_1", [0.9, 0.9, 0.9])  # single blocks
    builds = np.array([[1.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0], [1.0, 1.0, 1.0, 0.0]])
    np.savez(run / "evaluations_tower.npz", timesteps=STEPS, successes=builds)
    steps, successes = load_curve(run, "tower")
    np.testing.assert_array_equal(steps, STEPS)
    np.testing.assert_array_equal(successes, builds)
    out = tmp_path / "towers.png"
    assert main([f"DAgger={run}", "--track", "tower", "--output", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    bare = _run(tmp_path / "sac" / "Env_2", [0.5, 0.5, 0.5])
    with pytest.raises(SystemExit) as exit_info:
        main([f"A={bare}", "--track", "tower", "--output", str(tmp_path / "x.png")])
    assert exit_info.value.code == 2 and "no evaluations_tower.npz at" in capsys.readouterr().err
    with pytest.raises(ValueError, match="track must be one of"):
        load_curve(run, "towers")
