"""Every policy behind one ``predict`` interface: scripted, random, or a saved SB3 model."""

from __future__ import annotations

import argparse
import copy
import filecmp
import json
import sys
import zipfile
from pathlib import Path

import gymnasium as gym
import numpy as np

from agents.io import atomic_write
from agents.scripted import ScriptedExpert
from jenga_gym.extras import exits_on_missing_extra, require

__all__ = ["ALGOS", "CutObservationPolicy", "RandomPolicy", "load_policy", "algo_of_model", "load_model",
           "export_model", "main"]


def _algos() -> dict:
    # SB3 and torch load only when a model is: the scripted and random policies need neither.
    require("train", "an SB3 model (loading, training or exporting one)")
    from sb3_contrib import TQC
    from stable_baselines3 import DDPG, PPO, SAC, TD3

    return {"sac": SAC, "td3": TD3, "ddpg": DDPG, "ppo": PPO, "tqc": TQC}


ALGOS = ("sac", "td3", "ddpg", "ppo", "tqc")


def algo_class(name: str) -> type:
    """The SB3 (or sb3-contrib) class of the algorithm ``name``, one of :data:`ALGOS`."""
    if name not in ALGOS:
        raise ValueError(f"algo must be one of {list(ALGOS)}, got {name!r}")
    return _algos()[name]


class RandomPolicy:
    """Uniform random actions from the action space, seeded.

    :param action_space: the environment's action space
    :param seed: seed of the sampler
    """

    def __init__(self, action_space: gym.spaces.Box, seed: int | None = 0):
        self.action_space = copy.deepcopy(action_space)  # its own random stream, not the env's
        self.seed(seed)

    def seed(self, seed: int | None) -> None:
        """Restart the random stream (the evaluation does so per episode, so results do not
        depend on how episodes are shared among workers)."""
        self.action_space.seed(seed)

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = observation["observation"] if isinstance(observation, dict) else observation
        if np.ndim(obs) > 1:
            return np.stack([self.action_space.sample() for _ in range(len(obs))]), state
        return self.action_space.sample(), state


class CutObservationPolicy:
    """A model trained on an image-only ``obs_mode`` acting in an environment that also gives the state
    (``obs_mode="state+rgbd"``): each observation is cut to the model's own
    (:func:`jenga_gym.envs.observation.cut_observation`), so the scripted expert can label the states a
    camera policy visits (DAgger) and an evaluation can read where its block is.

    :param model: the SB3 model
    """

    def __init__(self, model):
        from agents.inference import lean  # torch: loaded with the model by now

        self.model, self._predictor = model, lean(model)
        self._keys = list(model.observation_space.spaces)
        self._size = model.observation_space["observation"].shape[-1]

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        from jenga_gym.envs.observation import cut_observation

        seen = cut_observation(observation, self._keys, self._size)
        return self._predictor.predict(seen, state, episode_start, deterministic)


def _sees_part_of(model_space, env_space) -> bool:
    """Whether ``model_space`` is an image-only observation of the images ``env_space`` has beside the state."""
    from jenga_gym.envs.observation import OBS_SIZE, PROPRIOCEPTION_SIZE

    dicts = isinstance(model_space, gym.spaces.Dict) and isinstance(env_space, gym.spaces.Dict)
    if not dicts or not set(model_space.spaces) <= set(env_space.spaces):
        return False
    same_rest = all(model_space[k] == env_space[k] for k in model_space.spaces if k != "observation")
    return (same_rest and model_space["observation"].shape == (PROPRIOCEPTION_SIZE,)
            and env_space["observation"].shape == (OBS_SIZE,))


def algo_of_model(path: str | Path) -> str:
    """The algorithm a Stable-Baselines3 ``.zip`` was saved by, read from the file itself."""
    path = Path(path)
    try:
        with zipfile.ZipFile(path) as archive:
            data = json.loads(archive.read("data"))
    except FileNotFoundError:
        raise FileNotFoundError(f"model file {str(path)!r} does not exist") from None
    except (zipfile.BadZipFile, KeyError, json.JSONDecodeError) as exc:
        raise ValueError(f"{str(path)!r} is not a readable Stable-Baselines3 model (.zip with 'data'): {exc}") from None
    # Each algorithm saves its own hyperparameters; DDPG is TD3 without delay and target noise.
    if "top_quantiles_to_drop_per_net" in data:
        return "tqc"
    if "clip_range" in data and "n_steps" in data:
        return "ppo"
    if "target_entropy" in data:
        return "sac"
    if "policy_delay" in data:
        return "ddpg" if data.get("policy_delay") == 1 and data.get("target_noise_clip") == 0.0 else "td3"
    raise ValueError(f"cannot tell the algorithm of {str(path)!r} from its saved hyperparameters; pass --algo")


def load_model(path: str | Path, algo: str | None = None, env: gym.Env | None = None):
    """Load an SB3 model, checking that it was trained on ``env``'s spaces."""
    algo = algo or algo_of_model(path)
    if algo not in ALGOS:
        raise ValueError(f"algo must be one of {list(ALGOS)}, got {algo!r}")
    cls = _algos()[algo]
    # For acting, a tiny plain buffer: HER's wants an environment and the trained size would
    # allocate hundreds of MB.
    small_buffer = {"replay_buffer_class": None, "replay_buffer_kwargs": {}, "buffer_size": 1}
    try:
        model = cls.load(str(path), device="cpu", custom_objects=small_buffer if algo != "ppo" else None)
    except FileNotFoundError:
        raise FileNotFoundError(f"model file {str(path)!r} does not exist") from None
    except (zipfile.BadZipFile, KeyError, ValueError, RuntimeError, EOFError) as exc:
        raise ValueError(f"cannot load {str(path)!r} as a {algo.upper()} model: {exc}") from None
    if env is not None:
        _check_spaces(model, env, path)
    import torch  # loaded with SB3 by now

    # Acting with these small networks gains nothing from a second thread, and two threads stall as soon
    # as another process shares the cores (a 3-block episode took 3.8x longer). One thread, as training has.
    torch.set_num_threads(1)
    return model


def _check_spaces(model, env: gym.Env, path) -> None:
    def describe(space) -> str:
        if isinstance(space, gym.spaces.Dict):
            return "Dict(" + ", ".join(f"{k}: {v.shape}" for k, v in space.spaces.items()) + ")"
        return f"{type(space).__name__}{space.shape}"

    env_obs, env_act = env.observation_space, env.action_space
    same_obs = describe(model.observation_space) == describe(env_obs)
    same_act = describe(model.action_space) == describe(env_act)
    if not (same_obs and same_act):
        raise ValueError(
            f"model {str(path)!r} was trained on observation {describe(model.observation_space)}, action "
            f"{describe(model.action_space)}; this environment has observation {describe(env_obs)}, action "
            f"{describe(env_act)} (check action_mode and the environment version)"
        )


def load_policy(spec: str, env: gym.Env, algo: str | None = None, seed: int = 0):
    """``"scripted"``, ``"random"`` or the path of a saved SB3 model, ready to ``predict``.

    The scripted expert is made for ``env``: its action mode, arm and tower. A residual saved by
    :func:`agents.residual.save_residual` comes with its base, as the combined policy. A camera policy
    (an image-only ``obs_mode``) in an environment of ``obs_mode="state+rgbd"`` over the same cameras sees
    its part of each observation (:class:`CutObservationPolicy`).
    """
    if spec == "scripted":
        return ScriptedExpert.for_env(env)
    if spec == "random":
        return RandomPolicy(env.action_space, seed)
    if not Path(spec).exists() and Path(spec + ".zip").exists():
        spec = spec + ".zip"
    if not Path(spec).exists():
        raise FileNotFoundError(f"policy {spec!r} is neither 'scripted', 'random' nor an existing model file")
    model = load_model(spec, algo)
    settings = getattr(model, "residual_settings", None)
    if settings:  # a residual on a frozen base (agents.residual), which acts with its base
        from agents.residual import ResidualPolicy, residual_base

        base = load_model(residual_base(model, spec), env=env)
        return ResidualPolicy(base, model, settings["scale"], settings["gate"], settings.get("turn", True))
    if _sees_part_of(model.observation_space, env.observation_space) and model.action_space == env.action_space:
        return CutObservationPolicy(model)
    _check_spaces(model, env, spec)
    return model


def export_model(source: str | Path, destination: str | Path, algo: str | None = None,
                 base: str | Path | None = None) -> Path:
    """Copy a trained model without what only training needs: the optimisers' moment
    estimates (half the file) and the replay buffer settings. The copy loads and acts exactly
    like the original; training it further starts its optimisers afresh.

    A residual (:func:`agents.residual.save_residual`) names its base by path, and a run's copy of the base
    stays in the run's folder, so its export needs ``base``: a file with the same bytes as the run's base
    (the shipped model it was trained on), which the copy then names.

    :return: the written path
    """
    model = load_model(source, algo)
    settings = getattr(model, "residual_settings", None)
    if settings:
        from agents.residual import residual_base, save_residual

        trained_on = residual_base(model, source)
        if base is None:
            raise ValueError(f"{source} is a residual on a base: give the base it is to name (--base, a file with "
                             f"the same bytes as {trained_on})")
        if not filecmp.cmp(base, trained_on, shallow=False):
            raise ValueError(f"--base {base} is not the base {source} was trained on ({trained_on})")
    for optimizer in [getattr(model.policy, "optimizer", None),
                      getattr(getattr(model, "actor", None), "optimizer", None),
                      getattr(getattr(model, "critic", None), "optimizer", None),
                      getattr(model, "ent_coef_optimizer", None)]:
        if optimizer is not None:
            optimizer.state.clear()
    destination = Path(destination)
    if settings:  # the copy names its new base
        return save_residual(model, destination, base, settings["scale"], settings["gate"],
                             settings.get("turn", True))
    destination.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(destination, lambda tmp: model.save(tmp))
    return destination


@exits_on_missing_extra
def main(argv: list[str] | None = None) -> int:
    """``python -m agents.policies SOURCE.zip DESTINATION.zip``: :func:`export_model`."""
    parser = argparse.ArgumentParser(
        prog="python -m agents.policies",
        description="Export a trained SB3 model without its optimiser state (for models/).")
    parser.add_argument("source", help="a model .zip written by train.py")
    parser.add_argument("destination", help="the .zip to write")
    parser.add_argument("--algo", choices=ALGOS, help="algorithm (default: read from the file)")
    parser.add_argument("--base", help="a residual's base, as the copy is to name it (a file with the same bytes "
                                       "as the run's residual_base.zip)")
    args = parser.parse_args(argv)
    if args.base and not Path(args.base).is_file():
        parser.error(f"--base {args.base!r} does not exist")
    try:
        out = export_model(args.source, args.destination, args.algo, args.base)
    except (FileNotFoundError, ValueError) as exc:
        parser.exit(2, f"error: {exc}\n")
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB) from {args.source}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
