"""The placement task: the episode's blocks go into the next slots of the tower, judged by the success
definition (``jenga_gym.success``).

panda-gym's ``Task`` in this project's terms: it keeps the episode's bookkeeping (which slot is next,
which block fills which slot, what was placed), judges the current block and the tower from the scene's
state, gives the goals and the reward, and fills ``info``. It makes no PyBullet call and knows nothing
of the agents; the environment moves the scene. The ladder's other tasks (pick-and-place, a layer,
the whole build) are the same interface.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from jenga_gym.sim.scene import SceneState
from jenga_gym.success import SuccessCriteria, block_yaw, goal_errors, placement_errors
from jenga_gym.tower import TowerLayout

__all__ = ["GOAL_SIZE", "REWARD_TYPES", "PlacementTask", "total_reward"]

GOAL_SIZE = 6  # x, y, z (m), cos 2 yaw, sin 2 yaw, settled (1 when unheld and resting, tower undisturbed)
REWARD_TYPES = ("sparse", "dense")


class PlacementTask:
    """Place ``blocks_per_episode`` blocks, one after the other, in the tower's next slots.

    :param layout: the tower
    :param criteria: the success definition
    :param blocks_per_episode: blocks to place in an episode
    :param reward_type: ``"sparse"`` or ``"dense"`` (the environment's docstring has the terms)
    :param dense_yaw_weight: dense reward lost per rad of yaw error
    :param dense_reach_weight: dense reward lost per m of reach
    :param end_when_disturbed: control steps of a disturbed tower that end the episode (0: never)
    :param failure_penalty: reward lost per control step left when the episode fails
    :param end_when_released: end the episode once the current block, having been in the cup, is out of
        it and settled without counting (a drop)
    """

    def __init__(self, layout: TowerLayout, criteria: SuccessCriteria, blocks_per_episode: int,
                 reward_type: str = "sparse", dense_yaw_weight: float = 0.01, dense_reach_weight: float = 0.5,
                 end_when_disturbed: int = 0, failure_penalty: float = 0.0, end_when_released: bool = False):
        self.layout = layout
        self.end_when_released = end_when_released
        self.end_when_disturbed = end_when_disturbed
        self.criteria = criteria
        self.blocks_per_episode = blocks_per_episode
        self.reward_type = reward_type
        self.dense_yaw_weight = dense_yaw_weight
        self.dense_reach_weight = dense_reach_weight
        self.failure_penalty = failure_penalty
        positions, _ = layout.all_slot_poses()
        self.slot_centres = positions - np.array([0.0, 0.0, layout.block.height / 2])
        self.slot_block: dict[int, int] = {}  # slot -> the block filling it
        self.layers_at_start = 0
        self.episode_slots: list[int] = [0]
        self.placed: list[dict[str, float]] = []
        self.tower_stood: bool | None = None
        self.slot = -1
        self.block = -1
        self.disturbed_steps = 0  # consecutive steps the tower has been disturbed beyond the tolerance

    # -- the episode's bookkeeping --------------------------------------------------------
    def reset(self, layers_at_start: int, partial_blocks: int = 0) -> int:
        """A new episode on a tower built ``layers_at_start`` whole layers high and ``partial_blocks`` blocks
        of the next. :return: the blocks already built"""
        self.layers_at_start = int(layers_at_start)
        built = self.layers_at_start * self.layout.blocks_per_layer + int(partial_blocks)
        self.slot_block = {slot: slot for slot in range(built)}
        self.episode_slots = list(range(built, built + self.blocks_per_episode))
        self.placed = []
        self.tower_stood = None
        return built

    def next_slot(self) -> int:
        """Move on to the episode's next slot. :return: it"""
        self.slot = self.episode_slots[len(self.placed)]
        self.slot_center = self.slot_centres[self.slot]
        self.slot_yaw = self.layout.layer_yaw(self.slot // self.layout.blocks_per_layer)
        return self.slot

    def begin_block(self, block: int, positions: np.ndarray) -> None:
        """Block ``block`` is the one to place; ``positions`` (every block's centre, m) is the tower
        before it is handled, against which disturbance is measured."""
        self.block = block
        self.reference = positions[:block].copy()
        self.unheld_steps = 0
        self.disturbed_steps = 0
        self.was_held = False  # whether the block has been in the cup since it was presented

    def count_placement(self, errors: dict[str, float]) -> bool:
        """The current block is placed in its slot. :return: whether that was the episode's last"""
        self.slot_block[self.slot] = self.block
        self.placed.append(errors)
        return len(self.placed) == self.blocks_per_episode

    @property
    def blocks_at_start(self) -> int:
        """The blocks built at reset: the episode's first slot."""
        return self.episode_slots[0]

    @property
    def completes_tower(self) -> bool:
        """Whether the episode's last slot is the tower's last (its end is then the stand test)."""
        return self.episode_slots[-1] == self.layout.n_blocks - 1

    # -- judging ----------------------------------------------------------------------------
    def observe(self, state: SceneState) -> None:
        """Count the control steps the current block has been out of the cup."""
        held = state.held == self.block
        self.unheld_steps = 0 if held else self.unheld_steps + 1
        self.was_held = self.was_held or held

    def judge(self, state: SceneState) -> dict[str, Any]:
        """Placement of the current block and the state of the tower, per the success definition."""
        c = self.criteria
        positions = state.block_positions
        pos = positions[self.block]
        xy, z, yaw = placement_errors(pos, state.block_quaternions[self.block], self.slot_center, self.slot_yaw)
        moved = np.linalg.norm(positions[: self.block] - self.reference, axis=1)
        disturbance = float(moved.max()) if moved.size else 0.0
        slots = list(self.slot_block)
        if slots:
            tower = [self.slot_block[s] for s in slots]
            drift = float(np.linalg.norm(positions[tower] - self.slot_centres[slots], axis=1).max())
        else:
            drift = 0.0
        at_rest = float(np.linalg.norm(state.block_velocity)) < c.rest_speed
        settled = self.unheld_steps >= c.rest_after_steps and at_rest and disturbance <= c.disturbance_tolerance
        # While the tower stays disturbed the block cannot count as placed (settled needs it undisturbed).
        self.disturbed_steps = self.disturbed_steps + 1 if disturbance > c.disturbance_tolerance else 0
        within = bool(c.within(xy, z, yaw))
        if state.held == self.block:
            reach = 0.0
        else:
            top = pos + np.array([0.0, 0.0, self.layout.block.height / 2])
            reach = float(np.linalg.norm(top - state.tool_position))
        return {
            "placed": within and settled,
            "dropped": self.end_when_released and self.was_held and settled and not within,
            "block_settled": settled,
            "collapsed": drift > c.collapse_distance or disturbance > c.collapse_distance,
            "disturbed": bool(self.end_when_disturbed) and self.disturbed_steps >= self.end_when_disturbed,
            "errors": {"xy": xy, "z": z, "yaw": yaw},
            "disturbance": disturbance,
            "tower_drift": drift,
            "reach_distance": reach,
        }

    def tower_stands(self, before: np.ndarray, after: np.ndarray) -> bool:
        """The finished tower stood: from block centres ``before`` to ``after`` the stand (m), no tower
        block moved more than the disturbance tolerance, and none is a collapse away from its slot."""
        tower = [self.slot_block[s] for s in range(self.layout.n_blocks)]
        moved = np.linalg.norm(after[tower] - before[tower], axis=1).max()
        off = np.linalg.norm(after[tower] - self.slot_centres, axis=1).max()
        return bool(moved <= self.criteria.disturbance_tolerance and off <= self.criteria.collapse_distance)

    def info(self, judged: dict[str, Any], state: SceneState) -> dict[str, Any]:
        """The step's ``info`` but the reward's terms (the environment's docstring lists them)."""
        n_placed = len(self.placed)
        done = n_placed == self.blocks_per_episode
        success = done and (self.tower_stood is not False)
        return {
            "is_success": bool(success),
            "blocks_placed": n_placed,
            "blocks_to_place": self.blocks_per_episode,
            "slot": self.slot,
            "placement_errors": list(self.placed),
            "block_xy_error": judged["errors"]["xy"],
            "block_z_error": judged["errors"]["z"],
            "block_yaw_error": judged["errors"]["yaw"],
            "block_settled": bool(judged["block_settled"]),
            "block_held": state.held == self.block,
            "reach_distance": judged["reach_distance"],
            "disturbance": judged["disturbance"],
            "tower_drift": judged["tower_drift"],
            "collapsed": bool(judged["collapsed"]),
            "disturbed": bool(judged["disturbed"]),
            "dropped": bool(judged["dropped"]),
            "tower_stood": self.tower_stood,
            "start_layers": self.layers_at_start,
            "start_blocks": self.blocks_at_start,
            "completes_tower": self.completes_tower,
        }

    # -- goals and reward ---------------------------------------------------------------------
    def achieved_goal(self, state: SceneState, settled: bool) -> np.ndarray:
        """The current block's ``(x, y, z, cos 2 yaw, sin 2 yaw, settled)``."""
        yaw = float(block_yaw(state.block_quaternions[self.block]))
        position = state.block_positions[self.block]
        return np.array([*position.tolist(), np.cos(2 * yaw), np.sin(2 * yaw), float(settled)], dtype=np.float32)

    def desired_goal(self) -> np.ndarray:
        """The slot's ``(x, y, z, cos 2 yaw, sin 2 yaw, 1)``."""
        yaw = self.slot_yaw
        return np.array([*self.slot_center.tolist(), np.cos(2 * yaw), np.sin(2 * yaw), 1.0], dtype=np.float32)

    def reward_terms(self, achieved_goal, desired_goal, info) -> dict[str, np.ndarray]:
        """The reward's terms (the ``reward_*`` keys of ``info``), vectorised over a leading batch
        (``info`` a dict, or a sequence of dicts as HerReplayBuffer passes)."""
        achieved_goal, desired_goal = np.asarray(achieved_goal), np.asarray(desired_goal)
        xy, z, yaw = goal_errors(achieved_goal, desired_goal)
        # A goal asking for a settled block needs one; a relabelled goal of a held block does not.
        settled = (achieved_goal[..., 5] >= 0.5) | (desired_goal[..., 5] < 0.5)
        counts = (self.criteria.within(xy, z, yaw) & settled).astype(np.float64)
        if self.failure_penalty:
            # A drop fails only the goal it misses: HER's goal relabelled to where the block came to rest
            # makes the same step a placement.
            steps_left = _info_field(info, "failure_steps_left", np.shape(xy))
            if self.end_when_released:
                steps_left = steps_left + _info_field(info, "drop_steps_left", np.shape(xy)) * (1.0 - counts)
            failure = -self.failure_penalty * steps_left
        else:
            failure = np.zeros_like(counts)
        if self.reward_type == "sparse":
            zero = np.zeros_like(counts)
            return {"reward_distance": zero, "reward_yaw": zero, "reward_reach": zero, "reward_placed": counts - 1.0,
                    "reward_failure": failure}
        reach = _info_field(info, "reach_distance", np.shape(xy))
        return {
            "reward_distance": -np.sqrt(xy * xy + z * z),
            "reward_yaw": -(self.dense_yaw_weight * yaw),
            "reward_reach": -(self.dense_reach_weight * reach),
            "reward_placed": counts,
            "reward_failure": failure,
        }


def total_reward(terms: dict[str, np.ndarray]) -> np.ndarray:
    """The sum of the reward's terms, always in the same order (so a step's reward and
    ``compute_reward`` agree to the last bit)."""
    return (terms["reward_distance"] + terms["reward_yaw"] + terms["reward_reach"] + terms["reward_placed"]
            + terms["reward_failure"])


def _info_field(info, key: str, shape: tuple[int, ...]) -> np.ndarray:
    """``info[key]`` as an array of ``shape``, for one info dict or a batch of them."""
    try:
        if isinstance(info, dict):
            return np.broadcast_to(np.asarray(info[key]), shape)
        return np.asarray([i[key] for i in np.ravel(info)]).reshape(shape)
    except KeyError:
        raise KeyError(
            f"this reward needs info[{key!r}] (the dense reward, or a failure_penalty); with HerReplayBuffer "
            "pass replay_buffer_kwargs copy_info_dict=True, or use reward_type='sparse' and failure_penalty=0"
        ) from None
