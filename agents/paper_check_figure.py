"""The paper check's figure: per case the expert's executed path, and every driven agent's
steering curvature against arc length (the seed's Fig. 17) and against time (its Fig. 19)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from agents.figures import arc_length, draw_executed_path
from agents.paper_check import CaseCheck


def save_figure(results: Sequence[CaseCheck], path: str | Path) -> None:
    fig = Figure(figsize=(15, 3.0 * len(results)), layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.subplots(len(results), 3, squeeze=False)

    def colour(label: str) -> str:
        if label.startswith("discontinuous"):
            return "#d62728"
        return "#ff7f0e" if "uncut" in label else "#1f77b4"

    for r, (case, found, runs) in enumerate(results):
        draw_executed_path(grid[r][0], runs[0].log, 0)
        grid[r][0].set_title(f"{case.figure}, {case.vehicle}: {runs[0].label}", fontsize=9)
        ref = found.plan.path
        assert ref is not None
        grid[r][1].plot(ref.s, ref.curvature, "k--", lw=0.8, label="plan")
        for run in runs:
            wheelbase = found.scene.vehicle.wheelbase
            kappa = np.tan(run.log.columns["steer"]) / wheelbase
            grid[r][1].plot(
                arc_length(run.log), kappa, color=colour(run.label), lw=1.1, label=run.label
            )
            grid[r][2].plot(run.log.columns["t"], kappa, color=colour(run.label), lw=1.1)
        grid[r][1].set_xlabel("arc length (m)")
        grid[r][2].set_xlabel("time (s)")
        for ax in grid[r][1:]:
            ax.set_ylabel("κ (1/m)")
            ax.grid(True, lw=0.3)
        grid[r][1].legend(fontsize=7)
        grid[r][1].set_title("curvature against arc length (cf. Fig. 17)", fontsize=9)
        grid[r][2].set_title("curvature against time (cf. Fig. 19)", fontsize=9)
    fig.savefig(path, dpi=100)
