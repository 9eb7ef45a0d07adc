"""Named ROMEO scenes that reproduce each outcome of the seed's section 3.8 algorithm.

Each :class:`NamedScene` fixes a preset and the scene parameters (metres) and states the
outcome the planner should reach there: a β-spline at the cruise speed v_ini, a β-spline at a
reduced speed vmax(δ_col) > v_thr, or the discontinuous two-arc manoeuvre with stops. They mirror
the seed's experiments: Fig. 17(b) (ROMEO-3R, speed cut), Fig. 19(a) (ROMEO-4R, speed cut) and
Fig. 19(b) (ROMEO-4R, stop-and-steer). ``scripts/planner_outcomes.py`` plots them and
``tests/test_cli.py`` checks that each still gives its outcome.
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
            "ROMEO-3R, slot 1.6 L: δ_col < δ_vel at v_ini, β-spline at vmax (cf. seed Fig. 17(b))",
        ),
        NamedScene(
            "romeo4r_reduced_speed",
            "romeo-4r",
            SceneParams(slot_length=4.2, lateral_offset=1.44, street_width=2.94),
            Outcome.REDUCED_SPEED,
            "ROMEO-4R, slot 2.0 L, driving line 0.2 W beside the parked cars, street gap 0.75 W: "
            "speed cut below v_ini (cf. seed Fig. 19(a))",
        ),
        NamedScene(
            "romeo4r_discontinuous",
            "romeo-4r",
            SceneParams(slot_length=3.633, lateral_offset=1.296, street_width=2.496),
            Outcome.DISCONTINUOUS,
            "ROMEO-4R, slot 1.73 L, driving line 0.08 W beside the parked cars, street gap "
            "0.5 W: every design's vmax(δ_col) ≤ v_thr, two-arc manoeuvre with stops "
            "(cf. seed Fig. 19(b))",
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
