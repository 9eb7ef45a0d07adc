"""park_env: a benchmark for continuous-curvature parallel parking.

Importing the package registers the environments with gymnasium:

* ``park_env/ParallelParking-v0``: free parking;
* ``park_env/ParallelParkingTrack-v0``: parking along the expert's β-spline reference;
* ``park_env/ParallelParkingResidual-v0``: bounded corrections on top of the expert;
* ``park_env/ParallelParkingGoal-v0``, ``park_env/ParallelParkingTrackGoal-v0``: goal-
  conditioned variants (``Dict`` observations, ``compute_reward``) for HER.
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

for _env_id, _entry_point in ENV_IDS.items():
    register(id=_env_id, entry_point=_entry_point)
