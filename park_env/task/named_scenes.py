"""Named ROMEO scenes that reproduce each outcome of the planner.

Each :class:`NamedScene` fixes a preset and the scene parameters (metres) and states the
outcome the planner (default configuration) should reach there: a β-spline at the cruise speed
v_ini, a β-spline at a reduced speed above v_thr (both by the exact steering-rate bound), or the
discontinuous two-arc manoeuvre with stops. They follow the seed's experiments: Fig. 17(b)
(ROMEO-3R, speed cut), Fig. 19(a) (ROMEO-4R, speed cut; the seed's scene is continuous at v_ini
for the clothoid construction, so a shorter slot stands in) and Fig. 19(b) (ROMEO-4R,
stop-and-steer). ``park_env.analysis.planner_outcomes`` tabulates them,
``scripts/planner_outcomes.py`` plots them and ``tests/test_cli.py`` checks that each still
gives its outcome.
"""

from __future__ import annotations

from dataclasses import dataclass

from park_env.core.delta import Outcome
from park_env.core.scene import Scene, SceneParams, build_scene
from park_env.core.vehicle import vehicle_preset


@dataclass(frozen=True)
class NamedScene:
    """A preset, scene parameters (``None``: the contract's default) and the expected outcome."""

    name: str
    vehicle: str
    params: SceneParams
    outcome: Outcome
    description: str

    def scene(self) -> Scene:
        return build_scene(vehicle_preset(self.vehicle), self.params)


NAMED_SCENES: dict[str, NamedScene] = {
    s.name: s
    for s in (
        NamedScene(
            "romeo4r_continuous",
            "romeo-4r",
            SceneParams(),
            Outcome.CONTINUOUS,
            "the default ROMEO-4R scene (slot 2.0 L): β-spline at v_ini = 0.3 m/s",
        ),
        NamedScene(
            "romeo3r_reduced_speed",
            "romeo-3r",
            SceneParams(slot_length=2.15),
            Outcome.REDUCED_SPEED,
            "ROMEO-3R, slot 1.6 L: below the clothoid path's limit at v_ini, β-spline at a cut "
            "speed (cf. seed Fig. 17(b))",
        ),
        NamedScene(
            "romeo4r_reduced_speed",
            "romeo-4r",
            SceneParams(slot_length=3.73),
            Outcome.REDUCED_SPEED,
            "ROMEO-4R, slot 1.78 L: between the clothoid path's limits at v_thr and v_ini, "
            "speed cut below v_ini (cf. seed Fig. 19(a))",
        ),
        NamedScene(
            "romeo4r_discontinuous",
            "romeo-4r",
            SceneParams(slot_length=3.633, lateral_offset=1.296, street_width=2.496),
            Outcome.DISCONTINUOUS,
            "ROMEO-4R, slot 1.73 L, driving line 0.08 W beside the parked cars, street gap "
            "0.5 W: no β-spline passes the exact checks above v_thr, two-arc manoeuvre with "
            "stops (cf. seed Fig. 19(b))",
        ),
    )
}


def named_scene(name: str) -> NamedScene:
    """The named scene called ``name``."""
    try:
        return NAMED_SCENES[name]
    except KeyError:
        raise ValueError(
            f"unknown named scene {name!r}; choose one of {sorted(NAMED_SCENES)}"
        ) from None
