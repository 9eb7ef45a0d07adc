"""The envs the vector bench compares and the throughput targets its report checks."""

from __future__ import annotations

FREE = "park_env/ParallelParking-v0"
BASELINE = "highway-env parking-v0"
SINGLE = f"{FREE} (single env)"
BATCHED_IDS = (FREE, "park_env/ParallelParkingTrack-v0", "park_env/ParallelParkingResidual-v0")
TARGET_ENV_RATIO = 1000.0  # ParkingVecEnv at N = TARGET_N against parking-v0
TARGET_N = 1024
TARGET_PPO_RATIO = 3.0  # PPO on ParkingVecEnv against PPO on SubprocVecEnv
TARGET_TURNOVER_SHARE = 0.8  # banked, fixed actions, limit 200, against random actions
TARGET_TURNOVER_LIMIT = 200
TARGET_FREE_RATE = 200_000.0
