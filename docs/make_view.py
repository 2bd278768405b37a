"""Build the view that docs/view.md embeds: scenario 4 with a plan (seed 0) and its flight
on the generic quadrotor, written as docs/view/scenario4.html (the docs site runs this
before it builds; the HTML, 5 MB with plotly.js inside, is not kept in the repository).
With --png it also writes the README's picture, docs/view_scenario4.png.

    python docs/make_view.py [--png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pyhhpso
from pyhhpso.flight import sim
from pyhhpso.viz.view3d import save_view, save_view_png, view

DOCS = Path(__file__).resolve().parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--png", action="store_true", help="also the README's picture")
    args = parser.parse_args()
    s = pyhhpso.load_scenario(4)
    plan = pyhhpso.plan(s, seed=0)
    flight = sim.simulate(plan, s, "generic")
    fig = view(s, plan=plan, flight=flight,
               title="scenario4: plan (seed 0) and its flight on the generic quadrotor")
    (DOCS / "view").mkdir(exist_ok=True)
    save_view(fig, DOCS / "view" / "scenario4.html")
    print(f"wrote {DOCS / 'view' / 'scenario4.html'}")
    if args.png:
        fig.update_layout(showlegend=False, title=None, margin={"t": 0})
        fig.update_traces(line_showscale=False, selector={"type": "scatter3d"})
        fig.update_layout(scene_camera={"eye": {"x": -1.35, "y": -1.45, "z": 0.9}})
        save_view_png(fig, DOCS / "view_scenario4.png", width=640, height=420)
        print(f"wrote {DOCS / 'view_scenario4.png'}")


if __name__ == "__main__":
    main()
