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
"""

from gymnasium.envs.registration import register

__version__ = "0.1.0"

ENV_IDS = {
    "park_env/ParallelParking-v0": "park_env.envs.parallel_parking:ParallelParkingEnv",
    "park_env/ParallelParkingTrack-v0": (
        "park_env.envs.parallel_parking_track:ParallelParkingTrackEnv"
    ),
    "park_env/ParallelParkingResidual-v0": (
        "park_env.envs.parallel_parking_residual:ParallelParkingResidualEnv"
    ),
    "park_env/ParallelParkingGoal-v0": "park_env.envs.parallel_parking_goal:ParallelParkingGoalEnv",
    "park_env/ParallelParkingTrackGoal-v0": (
        "park_env.envs.parallel_parking_goal:ParallelParkingTrackGoalEnv"
    ),
}

# gym.make_vec(id, num_envs=N) builds the batched vector env (park_env.envs.vector) by default.
VECTOR_ENTRY_POINTS = {
    "park_env/ParallelParking-v0": "park_env.envs.vector:free_vector_env",
    "park_env/ParallelParkingTrack-v0": "park_env.envs.vector:track_vector_env",
    "park_env/ParallelParkingResidual-v0": "park_env.envs.vector:residual_vector_env",
    "park_env/ParallelParkingGoal-v0": "park_env.envs.vector:goal_vector_env",
    "park_env/ParallelParkingTrackGoal-v0": "park_env.envs.vector:track_goal_vector_env",
}

for _env_id, _entry_point in ENV_IDS.items():
    register(
        id=_env_id, entry_point=_entry_point, vector_entry_point=VECTOR_ENTRY_POINTS[_env_id]
    )
