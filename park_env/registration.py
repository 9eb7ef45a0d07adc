"""The env registry table and its registration with gymnasium, without importing gymnasium.

``import park_env`` must stay light: the planner (:mod:`park_env.core`) is used without
gymnasium, and Python runs ``park_env/__init__.py`` before any submodule. So the package calls
:func:`register_on_gymnasium_import`: it registers the ids at once when gymnasium is already
imported, and otherwise right after gymnasium's own import finishes (a one-shot import hook),
so ``import park_env; import gymnasium as gym; gym.make("park_env/ParallelParking-v0")`` works
in either import order, and ``import park_env.core.planner`` never loads gymnasium.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import sys
from collections.abc import Sequence
from types import ModuleType

# The ids, named once: the rest of the package and the apps use these names.
FREE_ID = "park_env/ParallelParking-v0"
TRACK_ID = "park_env/ParallelParkingTrack-v0"
RESIDUAL_ID = "park_env/ParallelParkingResidual-v0"
GOAL_ID = "park_env/ParallelParkingGoal-v0"
TRACK_GOAL_ID = "park_env/ParallelParkingTrackGoal-v0"

ENV_IDS = {
    FREE_ID: "park_env.envs.parallel_parking:ParallelParkingEnv",
    TRACK_ID: "park_env.envs.parallel_parking_track:ParallelParkingTrackEnv",
    RESIDUAL_ID: "park_env.envs.parallel_parking_residual:ParallelParkingResidualEnv",
    GOAL_ID: "park_env.envs.parallel_parking_goal:ParallelParkingGoalEnv",
    TRACK_GOAL_ID: "park_env.envs.parallel_parking_goal:ParallelParkingTrackGoalEnv",
}

# gym.make_vec(id, num_envs=N) builds the batched vector env (park_env.envs.vector) by default.
VECTOR_ENTRY_POINTS = {
    FREE_ID: "park_env.envs.vector:free_vector_env",
    TRACK_ID: "park_env.envs.vector:track_vector_env",
    RESIDUAL_ID: "park_env.envs.vector:residual_vector_env",
    GOAL_ID: "park_env.envs.vector:goal_vector_env",
    TRACK_GOAL_ID: "park_env.envs.vector:track_goal_vector_env",
}

# gym.make gives the goal ids unwrapped: gymnasium 1.x wrappers do not forward
# compute_reward, which SB3's check_env and HER users call on the env they made. The env
# enforces the call order itself (step or render before reset raises); the passive checker
# stays one argument away (gym.make(id, disable_env_checker=False)).
# docs/reliability.md#the-gymnasium-interface
GOAL_IDS = (GOAL_ID, TRACK_GOAL_ID)
# A goal-conditioned id batches the scenes of its underlying id and wraps their observations.
GOAL_BASES = {GOAL_ID: FREE_ID, TRACK_GOAL_ID: TRACK_ID}
BATCHED_IDS = (FREE_ID, TRACK_ID, RESIDUAL_ID)  # the ids with a batch variant of their own


def register_envs() -> None:
    """Register every id of :data:`ENV_IDS` with gymnasium (ids already there are kept)."""
    from gymnasium.envs.registration import register, registry

    for env_id, entry_point in ENV_IDS.items():
        if env_id in registry:
            continue
        goal = env_id in GOAL_IDS
        register(
            id=env_id,
            entry_point=entry_point,
            vector_entry_point=VECTOR_ENTRY_POINTS[env_id],
            order_enforce=not goal,
            disable_env_checker=goal,
        )


class _RegisterAfterGymnasium(importlib.abc.MetaPathFinder):
    """Finds ``gymnasium`` as the other finders do, then registers the envs once its module
    has run; it removes itself on first use."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> importlib.machinery.ModuleSpec | None:
        if fullname != "gymnasium":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(fullname)
        loader = None if spec is None else spec.loader
        if spec is None or loader is None or not hasattr(loader, "exec_module"):
            return spec  # not installed (or an unusual loader): leave the import to Python
        run_module = loader.exec_module

        def exec_then_register(module: ModuleType) -> None:
            run_module(module)
            register_envs()

        loader.exec_module = exec_then_register  # type: ignore[method-assign]
        return spec


def register_on_gymnasium_import() -> None:
    """Register the envs now if gymnasium is imported, else as soon as it is."""
    if "gymnasium" in sys.modules:
        register_envs()
    elif not any(isinstance(f, _RegisterAfterGymnasium) for f in sys.meta_path):
        sys.meta_path.insert(0, _RegisterAfterGymnasium())
