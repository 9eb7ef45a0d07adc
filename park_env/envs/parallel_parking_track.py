"""``park_env/ParallelParkingTrack-v0``: parallel parking along the expert's β-spline reference.

Description
-----------
The task of ``park_env/ParallelParking-v0`` (same scenes, vehicle, actions, episode end and
info), with the expert planner's path as a reference to follow: the forward straight to the
reversing point, then the continuous-curvature β-spline (or, where the planner falls back, the
stop-and-steer two-arc manoeuvre) into the slot.

Observation space
-----------------
``Box((12 + S + 8 + 2K,), float32)``: the free env's observation, then the lateral
error to the reference (``e_y / W``), ``sin e_θ``, ``cos e_θ``, the reference speed
``v_ref / v_max`` (signed by the direction of travel), the current piece's length driven so
far ``q / L`` and remaining ``r / L`` to its stop, the next piece's initial curvature
``κ_next · Rmin`` and direction (±1; 0 on the last piece, with its final curvature), and for
K = ``preview_points`` points ahead along the reference, ``preview_spacing`` metres apart, the
reference curvature ``κ · Rmin`` and direction (±1). Progress along the reference moves to the
next piece (after a gear change or a stop-and-steer point) once the vehicle drives in that
piece's direction. Bounds: sines, cosines, curvatures × Rmin and directions in [−1, 1], the
reference speed within ± cruise speed / v_max (at least 1), errors and lengths unbounded.

Rewards
-------
``progress × (metres of reference gained)``, ``− reference_shaping × e_y × dt`` (default
weight 1 per metre and second), and the free env's time, steering-effort, goal and collision
terms.

Version history
---------------
* v0: initial version; the four piece entries (driven and remaining length, next
  curvature and direction) were added to the observation before the first release.
* v0, later: the observation space declares finite bounds where they are known
  (:meth:`park_env.envs.batch.ParkingBatch.observation_bounds`); the observations are unchanged,
  so the id keeps its version (docs/reliability.md#observation-bounds).
"""

from __future__ import annotations

from typing import ClassVar

from park_env.envs.batch import TRACK, Variant
from park_env.envs.parallel_parking import ParallelParkingEnv


class ParallelParkingTrackEnv(ParallelParkingEnv):
    """Parallel parking with the expert's reference in the observation and the reward."""

    variant: ClassVar[Variant] = TRACK
