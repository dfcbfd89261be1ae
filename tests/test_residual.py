"""agents.residual: a residual at zero is its base, the suction stays the base's, bad input is refused."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import jenga_gym  # noqa: F401
from agents.residual import ResidualEnv, ResidualPolicy, combine, save_residual
from agents.scripted import ExpertSettings, ScriptedExpert
from jenga_gym.tower import BlockSpec


def test_combine_adds_the_scaled_residual_to_the_motion_and_keeps_the_suction():
    base = np.array([0.2, -0.9, 0.0, 0.5, 1.0], dtype=np.float32)
    got = combine(base, np.array([1.0, -1.0, 0.4, -1.0]), 0.5)
    np.testing.assert_allclose(got, [0.7, -1.0, 0.2, 0.0, 1.0])  # clipped at -1, suction as the base's
    assert got.dtype == np.float32
    assert combine(base, np.ones(4), 2.0)[-1] == 1.0 and combine(-base, np.ones(4), 2.0)[-1] == -1.0


def test_without_turn_the_residual_leaves_the_tools_turn_to_the_base():
    base = np.array([0.2, -0.2, 0.0, 0.5, 1.0], dtype=np.float32)
    residual = np.array([0.4, 0.4, 0.4, -1.0])
    np.testing.assert_allclose(combine(base, residual, 0.5, turn=False), [0.4, 0.0, 0.2, 0.5, 1.0])
    np.testing.assert_allclose(combine(base, residual, 0.5), [0.4, 0.0, 0.2, 0.0, 1.0])
    np.testing.assert_array_equal(residual, [0.4, 0.4, 0.4, -1.0])  # the caller's array is not changed
    with pytest.raises(ValueError, match="the residual's turn must be true, false or 'holding', got 'no'"):
        ResidualPolicy(_Still(), _Still(), 0.5, turn="no")


def test_turn_holding_lets_the_residual_turn_only_a_block_in_the_cup():
    obs, _ = gym.make("JengaTower-v0", blocks_per_episode=1, start_layers=4).reset(seed=3)
    o = obs["observation"].copy()
    held = slice(*_field("suction_on_held"))
    base = np.array([0.2, -0.2, 0.0, 0.5, 1.0], dtype=np.float32)
    residual = np.array([0.4, 0.4, 0.4, -1.0])
    o[held] = [1.0, 0.0]  # suction on, nothing held yet: the cup is still empty
    np.testing.assert_allclose(combine(base, residual, 0.5, observation=o, turn="holding"), [0.4, 0.0, 0.2, 0.5, 1.0])
    o[held] = [1.0, 1.0]  # carrying a block: the residual's turn counts
    np.testing.assert_allclose(combine(base, residual, 0.5, observation=o, turn="holding"), [0.4, 0.0, 0.2, 0.0, 1.0])
    with pytest.raises(ValueError, match="turn 'holding' reads the observation"):
        combine(base, residual, 0.5, turn="holding")


def test_the_gates_open_where_they_say():
    transit = np.array([1.0, 0.3, 0.0, 0.0, 1.0], dtype=np.float32)  # the base at its limit on x
    fine = np.array([0.2, 0.0, -0.1, 0.0, 1.0], dtype=np.float32)  # the base creeping to a slot
    residual = np.array([0.0, 0.5, 0.5, 0.0])
    np.testing.assert_allclose(combine(transit, residual, 1.0, "transit"), [1.0, 0.8, 0.5, 0.0, 1.0])
    np.testing.assert_array_equal(combine(fine, residual, 1.0, "transit"), fine)  # closed: the base alone
    np.testing.assert_allclose(combine(fine, residual, 1.0, "speed"), [0.2, 0.1, 0.0, 0.0, 1.0], atol=1e-7)
    np.testing.assert_allclose(combine(fine, residual, 1.0, "none"), [0.2, 0.5, 0.4, 0.0, 1.0], atol=1e-7)
    with pytest.raises(ValueError, match=r"gate must be one of \['none', 'speed', 'transit', 'speed_off_tower', "
                                         r"'speed_off_tower_moving', 'speed_away_from_tower', 'speed_clear_of_tower', "
                                         r"'speed_above_tower'\], got 'fast'"):
        ResidualEnv(gym.make("JengaTower-v0"), _Still(), gate="fast")


def test_the_off_tower_gate_closes_only_for_an_empty_cup_over_the_tower():
    obs, _ = gym.make("JengaTower-v0", blocks_per_episode=1, start_layers=4).reset(seed=3)
    o = obs["observation"].copy()
    slot, tool, held = (slice(*_field(n)) for n in ("slot_position", "tool_position", "suction_on_held"))
    base = np.array([1.0, 0.0, 0.2, 0.0, -1.0], dtype=np.float32)
    residual = np.array([0.0, 0.5, 0.0, 0.0])
    o[tool] = o[slot] + np.array([0.05, 0.0, 0.06])  # just after a release: empty cup, over the slot
    o[held] = [0.0, 0.0]
    np.testing.assert_array_equal(combine(base, residual, 1.0, "speed_off_tower", o), base)
    np.testing.assert_array_equal(combine(base, residual, 1.0, "speed_off_tower", {"observation": o}), base)
    o[held] = [1.0, 1.0]  # the same place holding a block (carrying it in): the speed gate's bound
    np.testing.assert_allclose(combine(base, residual, 1.0, "speed_off_tower", o), [1.0, 0.5, 0.2, 0.0, -1.0])
    o[held] = [0.0, 0.0]
    o[tool] = o[slot] + np.array([0.10, 0.0, 0.06])  # an empty cup beyond the tower's radius: open
    np.testing.assert_allclose(combine(base, residual, 1.0, "speed_off_tower", o),
                               combine(base, residual, 1.0, "speed"))
    with pytest.raises(ValueError, match="reads the observation"):
        combine(base, residual, 1.0, "speed_off_tower")


def test_the_away_from_tower_gate_closes_over_the_tower_with_or_without_a_block():
    obs, _ = gym.make("JengaTower-v0", blocks_per_episode=1, start_layers=4).reset(seed=3)
    o = obs["observation"].copy()
    slot, tool, held = (slice(*_field(n)) for n in ("slot_position", "tool_position", "suction_on_held"))
    base = np.array([1.0, 0.0, 0.2, 0.0, 1.0], dtype=np.float32)
    residual = np.array([0.0, 0.5, 0.0, 0.0])
    for holding in ([1.0, 1.0], [0.0, 0.0]):  # setting a block down, and just after its release
        o[held] = holding
        o[tool] = o[slot] + np.array([0.05, 0.0, 0.06])
        np.testing.assert_array_equal(combine(base, residual, 1.0, "speed_away_from_tower", o), base)
        o[tool] = o[slot] + np.array([0.10, 0.0, 0.06])  # beyond the tower's radius: the speed gate's bound
        np.testing.assert_allclose(combine(base, residual, 1.0, "speed_away_from_tower", o),
                                   combine(base, residual, 1.0, "speed"))
    with pytest.raises(ValueError, match="reads the observation"):
        combine(base, residual, 1.0, "speed_away_from_tower")


@pytest.mark.parametrize("gate, open_where", [
    ("speed_clear_of_tower", {"empty, risen clear"}),
    ("speed_above_tower", {"empty, risen clear", "carrying, at the carry height"}),
])
def test_the_tower_top_gates_open_over_the_tower_only_clear_of_its_top(gate, open_where):
    """Over the tower, the descent, the release and the rise off the top layer are always the base's; the
    way off the tower, and the carry in, open with the gate's name."""
    obs, _ = gym.make("JengaTower-v0", blocks_per_episode=1, start_layers=4).reset(seed=3)
    o = obs["observation"].copy()
    slot, tool, held = (slice(*_field(n)) for n in ("slot_position", "tool_position", "suction_on_held"))
    base = np.array([1.0, 0.0, 0.2, 0.0, 1.0], dtype=np.float32)
    residual = np.array([0.0, 0.5, 0.0, 0.0])
    h = BlockSpec().height
    carry = 1.5 * h + ExpertSettings.carry_clearance  # the expert's tool height over the slot while carrying
    cases = {"empty, on the top layer": ([0.0, 0.0], 0.5 * h), "carrying, setting down": ([1.0, 1.0], h),
             "empty, risen clear": ([0.0, 0.0], carry), "carrying, at the carry height": ([1.0, 1.0], carry)}
    for name, (holding, height) in cases.items():
        o[held] = holding
        o[tool] = o[slot] + np.array([0.05, 0.0, height])
        opened = name in open_where
        expected = combine(base, residual, 1.0, "speed") if opened else base
        np.testing.assert_allclose(combine(base, residual, 1.0, gate, o), expected, err_msg=name)
        assert opened == (not np.array_equal(expected, base))
        o[tool] = o[slot] + np.array([0.10, 0.0, height])  # beyond the tower's radius: the speed gate's bound
        np.testing.assert_allclose(combine(base, residual, 1.0, gate, o), combine(base, residual, 1.0, "speed"))
    with pytest.raises(ValueError, match="reads the observation"):
        combine(base, residual, 1.0, gate)


def test_the_moving_gate_closes_while_the_arm_stands_at_its_goal():
    """Where a combined motion is one the arm cannot make, the controller keeps its goal and the arm stands:
    the moving gate then lets the base act alone, and the arm moves on."""
    obs, _ = gym.make("JengaTower-v0", blocks_per_episode=1, start_layers=4).reset(seed=3)
    o = obs["observation"].copy()
    velocity, goal, angles = (slice(*_field(n)) for n in ("joint_velocities", "joint_goal", "joint_angles"))
    base = np.array([1.0, 0.0, 0.2, 0.0, 1.0], dtype=np.float32)
    residual = np.array([0.0, 0.5, 0.5, 0.0])
    o[velocity], o[goal] = 0.0, o[angles] + 5e-4  # at rest at its goal (the servo's dead band)
    np.testing.assert_array_equal(combine(base, residual, 1.0, "speed_off_tower_moving", o), base)
    np.testing.assert_allclose(combine(base, residual, 1.0, "speed_off_tower", o), [1.0, 0.5, 0.7, 0.0, 1.0])
    o[velocity] = 0.01  # moving: the off-tower gate's action
    np.testing.assert_allclose(combine(base, residual, 1.0, "speed_off_tower_moving", o),
                               combine(base, residual, 1.0, "speed_off_tower", o))
    o[velocity], o[goal] = 0.0, o[angles] + 0.01  # still, but its goal elsewhere: about to move
    np.testing.assert_allclose(combine(base, residual, 1.0, "speed_off_tower_moving", o),
                               combine(base, residual, 1.0, "speed_off_tower", o))
    with pytest.raises(ValueError, match="'speed_off_tower_moving' gate reads the observation"):
        combine(base, residual, 1.0, "speed_off_tower_moving")


@pytest.mark.parametrize("mode", ["cartesian", "joint"])
def test_a_zero_residual_replays_the_base_episode(mode):
    kw = dict(action_mode=mode, blocks_per_episode=1, start_layers=3)
    plain = gym.make("JengaTower-v0", **kw)
    expert = ScriptedExpert.for_env(plain.unwrapped)
    obs, _ = plain.reset(seed=11)
    wrapped = ResidualEnv(gym.make("JengaTower-v0", **kw), ScriptedExpert.for_env(plain.unwrapped), scale=0.5)
    assert wrapped.action_space.shape == (plain.action_space.shape[0] - 1,)
    wobs, _ = wrapped.reset(seed=11)
    for _ in range(40):
        action = expert.predict(obs)[0]
        obs, reward, terminated, truncated, _ = plain.step(action)
        wobs, wreward, wterminated, wtruncated, info = wrapped.step(np.zeros(wrapped.action_space.shape))
        np.testing.assert_array_equal(info["action"], action)
        np.testing.assert_array_equal(wobs["observation"], obs["observation"])
        assert (wreward, wterminated, wtruncated) == (reward, terminated, truncated)


def test_a_residual_moves_the_tool_the_base_alone_would_not():
    env = ResidualEnv(gym.make("JengaTower-v0", blocks_per_episode=1, start_layers=0), _Still(), scale=0.5)
    obs, _ = env.reset(seed=0)
    start = obs["observation"].copy()
    _, _, _, _, info = env.step(np.array([0.0, 0.0, 1.0, 0.0]))
    np.testing.assert_allclose(info["action"], [0.0, 0.0, 0.5, 0.0, -1.0])
    obs, _, _, _, _ = env.step(np.zeros(4))
    target_z = slice(*_field("target_tool_position"))
    assert obs["observation"][target_z][2] == pytest.approx(start[target_z][2] + 0.5 * 0.015, abs=1e-6)


def test_the_policy_is_the_base_plus_the_scaled_residual():
    class Fixed:
        def __init__(self, action):
            self.action = np.asarray(action, dtype=np.float32)

        def predict(self, observation, state=None, episode_start=None, deterministic=True):
            return self.action, state

    policy = ResidualPolicy(Fixed([0.1, 0.2, 0.3, 0.4, -1.0]), Fixed([1.0, 0.0, -1.0, 0.0]), scale=0.25)
    action, _ = policy.predict({"observation": np.zeros(3)})
    np.testing.assert_allclose(action, [0.35, 0.2, 0.05, 0.4, -1.0], rtol=1e-6)


@pytest.mark.parametrize("scale", [0.0, -0.5, 2.5, float("nan")])
def test_a_bad_scale_is_refused_with_its_range(scale):
    with pytest.raises(ValueError, match=r"scale must be in \(0, 2\]"):
        ResidualEnv(gym.make("JengaTower-v0"), _Still(), scale=scale)


@pytest.mark.parametrize("residual", [np.full(4, np.nan), np.zeros(5)])
def test_a_bad_residual_is_refused(residual):
    env = ResidualEnv(gym.make("JengaTower-v0"), _Still())
    env.reset(seed=0)
    with pytest.raises(ValueError, match="the residual must be 4 finite numbers"):
        env.step(residual)


def test_a_zeroed_sac_actor_acts_as_its_base():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import SAC

    from agents.residual import zero_residual_actor

    env = ResidualEnv(gym.make("JengaTower-v0", blocks_per_episode=1, start_layers=2), _Still(), scale=0.5)
    model = SAC("MultiInputPolicy", env, buffer_size=10, learning_starts=0, seed=0, device="cpu")
    zero_residual_actor(model, log_std=-2.0)
    obs, _ = env.reset(seed=3)
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], np.zeros(4))
    noisy = np.array([model.predict(obs, deterministic=False)[0] for _ in range(200)])
    assert 0.05 < noisy.std() < 0.25  # about tanh of N(0, e^-2): exploration of the chosen width
    np.testing.assert_array_equal(ResidualPolicy(_Still(), model, 0.5).predict(obs)[0], _Still.ACTION)


class _Still:
    """A base that holds the tool where it is with the vacuum off."""

    ACTION = np.array([0.0, 0.0, 0.0, 0.0, -1.0], dtype=np.float32)

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return self.ACTION.copy(), state


def _field(name):
    from jenga_gym.envs.jenga_tower import OBSERVATION_SLICES

    s = OBSERVATION_SLICES[name]
    return s.start, s.stop


def test_a_saved_residual_loads_as_the_combined_policy(tmp_path):
    from stable_baselines3 import SAC

    from agents.policies import load_model, load_policy

    base_path = Path(__file__).resolve().parents[1] / "models" / "bc_sac_JengaTower-v0.zip"
    env = gym.make("JengaTower-v0")
    residual_env = ResidualEnv(gym.make("JengaTower-v0"), load_model(base_path), scale=0.5, gate="transit")
    model = SAC("MultiInputPolicy", residual_env, seed=0, device="cpu", buffer_size=1,
                policy_kwargs=dict(net_arch=[8]))
    path = save_residual(model, tmp_path / "residual", base_path, 0.5, "transit", turn=False)
    policy = load_policy(str(path), env)
    assert isinstance(policy, ResidualPolicy) and (policy.scale, policy.gate, policy.turn) == (0.5, "transit", False)
    obs, _ = env.reset(seed=3)
    base_action = load_model(base_path).predict(obs, deterministic=True)[0]
    correction = model.predict(obs, deterministic=True)[0]
    np.testing.assert_array_equal(policy.predict(obs)[0], combine(base_action, correction, 0.5, "transit",
                                                                  turn=False))


def test_an_exported_residual_names_the_base_it_is_shipped_beside(tmp_path, capsys):
    import shutil

    from stable_baselines3 import PPO

    from agents.policies import load_model, load_policy
    from agents.policies import main as export

    shipped = Path(__file__).resolve().parents[1] / "models" / "bc_sac_JengaTower-v0.zip"
    run, models = tmp_path / "run", tmp_path / "models"
    run.mkdir()
    models.mkdir()
    shutil.copy(shipped, run / "residual_base.zip")  # as train.py keeps the base in the run's folder
    shutil.copy(shipped, models / "base.zip")
    env = gym.make("JengaTower-v0")
    model = PPO("MultiInputPolicy", ResidualEnv(gym.make("JengaTower-v0"), load_model(shipped), gate="speed"),
                seed=0, device="cpu", n_steps=64, policy_kwargs=dict(net_arch=[8]))
    source = save_residual(model, run / "best_model", run / "residual_base.zip", 1.0, "speed", turn="holding")
    with pytest.raises(SystemExit) as exc:
        export([str(source), str(models / "residual.zip")])
    assert exc.value.code == 2 and not (models / "residual.zip").exists()
    assert "is a residual on a base: give the base it is to name (--base" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # a file that is not the base it was trained on
        export([str(source), str(models / "residual.zip"), "--base", str(source)])
    assert "is not the base" in capsys.readouterr().err and not (models / "residual.zip").exists()
    export([str(source), str(models / "residual.zip"), "--base", str(models / "base.zip")])
    shutil.rmtree(run)  # the copy needs nothing of the run
    copy = load_policy(str(models / "residual.zip"), env)
    assert load_model(models / "residual.zip").residual_settings == {"base": "base.zip", "scale": 1.0,
                                                                    "gate": "speed", "turn": "holding"}
    obs, _ = env.reset(seed=3)
    base_action = load_model(shipped).predict(obs, deterministic=True)[0]
    np.testing.assert_array_equal(copy.predict(obs)[0], combine(base_action, model.predict(obs, deterministic=True)[0],
                                                                1.0, "speed", obs, "holding"))


def test_the_cost_charges_the_change_the_residual_made():
    kw = dict(blocks_per_episode=1, start_layers=0)
    free = ResidualEnv(gym.make("JengaTower-v0", **kw), _Still(), scale=0.5)
    charged = ResidualEnv(gym.make("JengaTower-v0", **kw), _Still(), scale=0.5, cost=2.0)
    free.reset(seed=1)
    charged.reset(seed=1)
    residual = np.array([1.0, -0.4, 0.0, 0.0])
    _, reward, _, _, _ = free.step(residual)
    _, charged_reward, _, _, info = charged.step(residual)
    assert charged_reward == pytest.approx(reward - 2.0 * (0.5**2 + 0.2**2))
    with pytest.raises(ValueError, match="cost must be a number >= 0, got -1"):
        ResidualEnv(gym.make("JengaTower-v0"), _Still(), cost=-1)
