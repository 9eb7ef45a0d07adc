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

# gym.make gives the goal ids unwrapped: gymnasium 1.x wrappers do not forward
# compute_reward, which SB3's check_env and HER users call on the env they made. The env
# enforces the call order itself (step or render before reset raises); the passive checker
# stays one argument away (gym.make(id, disable_env_checker=False)).
# docs/reliability.md#the-gymnasium-interface
GOAL_IDS = ("park_env/ParallelParkingGoal-v0", "park_env/ParallelParkingTrackGoal-v0")

for _env_id, _entry_point in ENV_IDS.items():
    _goal = _env_id in GOAL_IDS
    register(
        id=_env_id,
        entry_point=_entry_point,
        vector_entry_point=VECTOR_ENTRY_POINTS[_env_id],
        order_enforce=not _goal,
        disable_env_checker=_goal,
    )
