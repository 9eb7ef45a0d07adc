"""``park_env/ParallelParkingTrack-v0``: parallel parking along the expert's β-spline reference.

Description
-----------
The task of ``park_env/ParallelParking-v0`` (same scenes, vehicle, actions, episode end and
info), with the expert planner's path as a reference to follow: the forward straight to the
reversing point, then the continuous-curvature β-spline (or, where the planner falls back, the
stop-and-steer two-arc manoeuvre) into the slot.

Observation space
-----------------
``Box((12 + S + 8 + 2K,), float32)`` (S = 10 sensors, K = ``preview_points`` = 8 by default:
46 entries): the free env's 12 + S entries (its table), then the reference. Progress along
the reference moves to the next piece (after a gear change or a stop-and-steer point) once the
vehicle drives in that piece's direction; Rmin is the vehicle's minimum turning radius.

==============  ===========================================================  ============
index           observation                                                  bounds
==============  ===========================================================  ============
0 … 11+S        as ``park_env/ParallelParking-v0``                           (its table)
12+S            lateral error to the reference ``e_y / W`` (left positive)   (−∞, ∞)
13+S, 14+S      ``sin e_θ``, ``cos e_θ`` (heading error)                     [−1, 1]
15+S            reference speed ``v_ref / v_max``, signed by the direction   [−1, 1] (*)
16+S            current piece driven so far ``q / L``                        (−∞, ∞)
17+S            current piece remaining to its stop ``r / L`` (negative      (−∞, ∞)
                past it)
18+S            next piece's initial curvature ``κ_next · Rmin`` (last       [−1, 1]
                piece: its final curvature)
19+S            next piece's direction (±1; 0 on the last piece)             [−1, 1]
20+S+2k,        preview point k (``preview_spacing`` m apart, ahead of the   [−1, 1]
21+S+2k         progress): reference curvature ``κ · Rmin`` and direction
next 2          with ``config["observe_parked_size"]``: ``parked_width / W``,  [0, ∞)
                ``parked_length / L``
next            with ``config["observe_slow_time"]``: the slow time, as in   [0, 1]
                ``park_env/ParallelParking-v0``
last            with ``config["observe_curvature_gain"]``: ``10 (ĝ − 1)``    (−∞, ∞)
==============  ===========================================================  ============

(*) within ± cruise speed / v_max, at least 1.

Starting state
--------------
As ``park_env/ParallelParking-v0``: stopped at the scene's start pose, which is the start of
the expert's reference (the progress point starts there).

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
