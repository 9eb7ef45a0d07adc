"""The planner's three outcomes (continuous, reduced speed, stop-and-steer), each on a named
ROMEO scene.

Plans every scene of :data:`park_env.task.named_scenes.NAMED_SCENES` one shot with the clothoid
β-spline (the default) and with the seed's construction
(:mod:`park_env.analysis.planner_outcomes`), draws the default's plans in the style of the seed's
Fig. 13 to ``outcome_<name>.png`` and writes the table ``outcomes.md``. Exits 1 if a scene no
longer gives its outcome.

Run from the repository root: ``python scripts/planner_outcomes.py [--out results/planner]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from park_env.analysis.planner_outcomes import (
    drawn,
    figure_name,
    markdown,
    mismatches,
    plan_outcomes,
)
from park_env.viz.plotting import plan_title, save_plan_figure


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/planner"))
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    outcomes = plan_outcomes()
    figures = drawn(outcomes)
    for named, _, plan in figures:
        save_plan_figure(plan, args.out / figure_name(named), f"{named.name}: {plan_title(plan)}")
    (args.out / "outcomes.md").write_text(markdown(outcomes))
    print(f"wrote outcomes.md and {len(figures)} figures to {args.out}")
    wrong = mismatches(outcomes)
    for m in wrong:
        print(f"outcome mismatch: {m}")
    return 1 if wrong else 0


if __name__ == "__main__":
    raise SystemExit(main())
