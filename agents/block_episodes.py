"""Per-block episodes: a multi-block build seen by the learner as one episode per block.

A return summed over several blocks is as noisy as all of them together, and with ``blocks_per_episode=1``
a learner only ever starts from whole layers, so it never places a block beside one already in its layer
(two of every three placements of a build), nor leaves the tower after a release. :class:`BlockEpisodes`
keeps the chain and cuts the return: the step that places a block (and does not end the env's episode)
is reported as terminated, and the next ``reset()`` without a seed or options does not reset the env but
returns the observation the chain goes on from. So each block's return is its own steps to go (with the
env's sparse reward: minus the steps it took), from every state a build meets.

A reset with a seed or options always starts a new env episode, so ``reset(seed=...)`` stays reproducible.
"""

from __future__ import annotations

import gymnasium as gym

__all__ = ["BlockEpisodes"]


class BlockEpisodes(gym.Wrapper):
    """Each placed block ends an episode for the learner; the env's build goes on at the next ``reset()``.

    ``info["block_episode_end"]`` is True on a step that ended a block's episode only (not the env's). A
    wrapper inside this one (a failure penalty, say) still sees the env's own episode ends.

    :param env: a ``JengaTower-v0`` environment (any ``blocks_per_episode``)
    """

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self._carry: tuple | None = None  # (observation, info) the chain goes on from
        self._placed = 0  # blocks the env's episode has placed so far

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if self._carry is not None and seed is None and options is None:
            obs, info = self._carry
            self._carry = None
            return obs, info
        self._carry = None
        obs, info = self.env.reset(seed=seed, options=options)
        self._placed = int(info["blocks_placed"])
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        placed, self._placed = int(info["blocks_placed"]) > self._placed, int(info["blocks_placed"])
        block_end = placed and not (terminated or truncated)
        info = {**info, "block_episode_end": block_end}
        if block_end:
            self._carry = (obs, info)
            return obs, reward, True, False, info
        return obs, reward, terminated, truncated, info
