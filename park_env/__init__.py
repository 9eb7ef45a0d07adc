"""park_env: a benchmark for continuous-curvature parallel parking.

Importing the package registers the environments with gymnasium:

* ``park_env/ParallelParking-v0``: free parking;
* ``park_env/ParallelParkingTrack-v0``: parking along the expert's β-spline reference;
* ``park_env/ParallelParkingResidual-v0``: bounded corrections on top of the expert;
* ``park_env/ParallelParkingGoal-v0``, ``park_env/ParallelParkingTrackGoal-v0``: goal-
  conditioned variants (``Dict`` observations, ``compute_reward``) for HER.

``gym.make_vec(id, num_envs=N)`` gives the batched gymnasium ``VectorEnv`` of
:mod:`park_env.envs.vector` (N scenes stepped by one call, same-step autoreset);
``vectorization_mode="sync"`` gives gymnasium's ``SyncVectorEnv`` of single envs.

Registration does not import gymnasium (:mod:`park_env.registration`): ``import park_env.core``
stays free of it, and the ids are registered when gymnasium is (or already was) imported.
"""

from park_env.registration import (
    ENV_IDS,
    GOAL_IDS,
    VECTOR_ENTRY_POINTS,
    register_on_gymnasium_import,
)

__version__ = "0.1.0"
__all__ = ["ENV_IDS", "GOAL_IDS", "VECTOR_ENTRY_POINTS", "__version__"]

register_on_gymnasium_import()
