"""``park_env/ParallelParkingResidual-v0``: learn bounded corrections on top of the expert.

Description
-----------
The tracking env's task, scenes and observation, but the expert controller drives: every step
the path tracker of :mod:`park_env.task.tracking` computes its command from the true state and the
expert plan, and the policy's action is a residual added to it. A zero action is the expert.

Action space
------------
``Box(-1, 1, (2,), float32)``, the residual ``r``. The applied normalised action is
``clip(a_expert + residual_bound · r, −1, 1)`` (``residual_bound`` from the config, default
0.25 of the action half-range), mapped to target speed and steering rate as in the free env.
``info["residual_clipped"]`` says when the sum reached the bounds of the action range, and
``info["expert_action"]`` holds ``a_expert``. The observation ends with ``a_expert`` (2
entries; bounds: speed within ± cruise speed / v_max, at least 1, steering rate in [−1, 1]).

Observation space
-----------------
``Box((12 + S + 8 + 2K + 2,), float32)`` (48 entries by default): the tracking env's entries
(its table), then the expert's normalised action ``a_expert`` (speed, steering rate).

Starting state
--------------
As ``park_env/ParallelParkingTrack-v0``.

Rewards, episode end, info
--------------------------
As in ``park_env/ParallelParkingTrack-v0``.

Version history
---------------
* v0: initial version.
* v0, later: the observation space declares finite bounds where they are known
  (:meth:`park_env.envs.batch.ParkingBatch.observation_bounds`); the observations are unchanged,
  so the id keeps its version (docs/reliability.md#observation-bounds).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from park_env.envs.batch import RESIDUAL, Variant
from park_env.envs.parallel_parking import ParallelParkingEnv


class ParallelParkingResidualEnv(ParallelParkingEnv):
    """The expert tracker plus a bounded learned residual."""

    variant: ClassVar[Variant] = RESIDUAL

    def expert_action(self) -> np.ndarray:
        """The expert's normalised action for the current state."""
        return self.batch.expert_action[0].copy()
