"""``park_env/ParallelParkingResidual-v0``: learn bounded corrections on top of the expert.

Description
-----------
The tracking env's task, scenes and observation, but the expert controller drives: every step
the path tracker of :mod:`park_env.tracking` computes its command from the true state and the
expert plan, and the policy's action is a residual added to it. A zero action is the expert.

Action space
------------
``Box(-1, 1, (2,), float32)``, the residual ``r``. The applied normalised action is
``clip(a_expert + residual_bound · r, −1, 1)`` (``residual_bound`` from the config, default
0.25 of the action half-range), mapped to target speed and steering rate as in the free env.
``info["residual_clipped"]`` says when the sum reached the bounds of the action range, and
``info["expert_action"]`` holds ``a_expert``. The observation ends with ``a_expert`` (2 entries).

Rewards, episode end, info
--------------------------
As in ``park_env/ParallelParkingTrack-v0``.

Version history
---------------
* v0: initial version.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces

from park_env.envs.batch import expert_commands, observe
from park_env.envs.parallel_parking import ParallelParkingEnv


class ParallelParkingResidualEnv(ParallelParkingEnv):
    """The expert tracker plus a bounded learned residual."""

    default_overrides: ClassVar[dict[str, Any]] = {}
    with_reference_observation: ClassVar[bool] = True
    progress_along_reference: ClassVar[bool] = True

    def __init__(self, config: dict[str, Any] | None = None, render_mode: str | None = None):
        super().__init__(config, render_mode)
        size = self.task.base_size + self.task.reference_size + 2
        self.observation_space = spaces.Box(-np.inf, np.inf, (size,), dtype=np.float32)
        self._expert_action = np.zeros(2)

    @property
    def expert_drives(self) -> bool:
        return True

    def expert_action(self) -> np.ndarray:
        """The expert's normalised action for the current state (advances its tracker)."""
        speed, rate = expert_commands(self.state, self.task)
        v = self.task.vehicle
        return np.array([speed[0] / self.task.max_speed, rate[0] / v.max_steer_rate])

    def _commands(self, action: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
        expert = self._expert_action
        total = expert + self.config.residual_bound * action
        clipped = np.clip(total, -1.0, 1.0)  # the actuator's command range; reported in info
        speed, rate = self.config.command_from_action(clipped[None, :])
        info = {
            "expert_action": expert.copy(),
            "residual_clipped": bool(np.any(clipped != total)),
        }
        return speed, rate, info

    def _observation(self) -> np.ndarray:
        # The expert acts on the state it observes: compute its action once per step, here.
        self._expert_action = self.expert_action()
        obs = observe(self.state, self.task, True)[0]
        return np.concatenate([obs, self._expert_action.astype(np.float32)])
