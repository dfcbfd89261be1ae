"""DemoAnchor: the cloned actor is held while the critic learns, then anchored to the demonstrations."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch

import jenga_gym  # noqa: F401
from agents.cloning import BehaviourCloning, demo_labels
from agents.dataset import load_demos, to_transitions
from agents.finetune import DemoAnchor
from agents.recording import record_demos

torch.set_num_threads(1)


@pytest.fixture(scope="module")
def demo_data(tmp_path_factory):
    path = tmp_path_factory.mktemp("anchor") / "dart"
    record_demos(1, {"start_layers": 17, "steps_per_block": 60}, seed=1, only_success=False, path_or_id=path,
                 progress=False, noise=0.3)
    data = to_transitions(load_demos(path))
    return data["observation"], demo_labels(data)


def _model(algo: str = "sac"):
    import stable_baselines3

    env = gym.make("JengaTower-v0", start_layers=17, steps_per_block=60)
    cls = getattr(stable_baselines3, algo.upper())
    return cls("MultiInputPolicy", env, buffer_size=2000, learning_starts=20, batch_size=32, device="cpu", seed=0,
               policy_kwargs={"net_arch": [32, 32]})


def _actor_state(model) -> dict:
    return {k: v.clone() for k, v in model.actor.state_dict().items()}


def _demo_mse(model, obs, labels) -> float:
    actions, _ = model.predict(obs, deterministic=True)
    return float(np.mean((actions - labels) ** 2))


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_actor_held_while_the_critic_learns(demo_data, algo):
    model = _model(algo)
    anchor = DemoAnchor(BehaviourCloning(model, *demo_data), hold_steps=1000, bc_steps=1)
    actor, critic = _actor_state(model), {k: v.clone() for k, v in model.critic.state_dict().items()}
    model.learn(120, callback=anchor)
    assert model._n_updates > 50
    for k, v in model.actor.state_dict().items():
        torch.testing.assert_close(v, actor[k], rtol=0, atol=0)  # undone before every rollout
    assert any(not torch.equal(v, critic[k]) for k, v in model.critic.state_dict().items())
    assert anchor.bc_updates == 0


def test_after_the_hold_every_update_gets_cloning_steps(demo_data):
    obs, labels = demo_data
    model = _model()
    anchor = DemoAnchor(BehaviourCloning(model, obs, labels), hold_steps=60, bc_steps=2)
    actor = _actor_state(model)
    model.learn(200, callback=anchor)
    assert any(not torch.equal(v, actor[k]) for k, v in model.actor.state_dict().items())
    # Two cloning steps per gradient step taken after the hold (the last update's come with the next rollout).
    updates_after_hold = model._n_updates - (60 - 20)
    assert 2 * (updates_after_hold - 1) <= anchor.bc_updates <= 2 * updates_after_hold
    assert np.isfinite(anchor.last_bc_loss)


def test_anchored_actor_stays_nearer_the_demonstrations(demo_data):
    obs, labels = demo_data
    results = {}
    for bc_steps in (0, 4):
        model = _model()
        model.learn(300, callback=DemoAnchor(BehaviourCloning(model, obs, labels), hold_steps=0, bc_steps=bc_steps))
        results[bc_steps] = _demo_mse(model, obs, labels)
    assert results[4] < 0.5 * results[0], results


def test_bad_parameters(demo_data):
    model = _model()
    cloning = BehaviourCloning(model, *demo_data)
    for kwargs, message in (({"hold_steps": -1}, "hold_steps must be an int >= 0, got -1"),
                            ({"bc_steps": 1.5}, "bc_steps must be an int >= 0, got 1.5"),
                            ({"batch_size": 0}, "batch_size must be an int >= 1, got 0")):
        with pytest.raises(ValueError, match=message):
            DemoAnchor(cloning, **kwargs)


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_reinitialised_actor_forgets_its_cloning_and_is_seeded(demo_data, algo):
    from agents.cloning import clone_actions, reinitialise_actor

    obs, labels = demo_data
    model = _model(algo)
    clone_actions(model, obs, labels, epochs=300, seed=0)
    cloned = _demo_mse(model, obs, labels)
    rng_state = torch.get_rng_state()
    reinitialise_actor(model, seed=5)
    assert torch.equal(torch.get_rng_state(), rng_state)  # the global stream is untouched
    first = _actor_state(model)
    assert _demo_mse(model, obs, labels) > 3 * cloned  # the cloning is gone
    reinitialise_actor(model, seed=5)
    for k, v in model.actor.state_dict().items():
        torch.testing.assert_close(v, first[k], rtol=0, atol=0)  # the same seed, the same weights
    if algo == "td3":
        for k, v in model.actor_target.state_dict().items():
            torch.testing.assert_close(v, first[k], rtol=0, atol=0)
    reinitialise_actor(model, seed=6)
    assert any(not torch.equal(v, first[k]) for k, v in model.actor.state_dict().items())
