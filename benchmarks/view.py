"""The 3D view's file size and the time to build and write it, on scenario 4 and on a 2 km
world (the hard worlds' ``large`` family at difficulty 1: 2 km square, 5 m terrain grid),
each with a plan and its flight on the generic quadrotor.

    python benchmarks/view.py [--repeats 5] [--png]

Prints, per world: the terrain grid and what is drawn of it, the number of traces, the
median (min, max) wall time of building the figure and of writing the HTML, the file's
size, and with --png the time and size of the static PNG (kaleido, through Chromium).
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time

import pyhhpso
from pyhhpso.bench.hard_worlds import generate_world
from pyhhpso.flight import sim
from pyhhpso.viz import view3d


def _timed(f, repeats: int):
    times, value = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = f()
        times.append(time.perf_counter() - t0)
    return value, times


def _ms(times) -> str:
    return f"{statistics.median(times) * 1e3:7.0f} ms ({min(times) * 1e3:.0f}..{max(times) * 1e3:.0f})"


def measure(name: str, s: pyhhpso.Scenario, repeats: int, png: bool) -> None:
    plan = pyhhpso.plan(s, seed=0, time_budget_ms=200)
    flight = sim.simulate(plan, s, "generic")
    fig, build = _timed(lambda: view3d.view(s, plan=plan, flight=flight), repeats)
    terrain = next(t for t in fig.data if t.meta["layer"] == "terrain")
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "view.html")
        _, write = _timed(lambda: view3d.save_view(fig, path), repeats)
        size = os.path.getsize(path)
        print(f"{name}: terrain {s.terrain.rows} x {s.terrain.cols} nodes, drawn "
              f"{terrain.meta['drawn']} ({terrain.meta['triangles']} triangles); "
              f"{len(s.no_fly_zones)} zones, {len(s.radars)} radars, {len(s.missiles)} missiles; "
              f"{len(fig.data)} traces")
        print(f"  build the figure {_ms(build)}; write the HTML {_ms(write)}; "
              f"file {size / 1e6:.2f} MB ({size} bytes)")
        if png:
            out = os.path.join(folder, "view.png")
            _, shot = _timed(lambda: view3d.save_view_png(fig, out), 1)
            print(f"  static PNG {_ms(shot)}; {os.path.getsize(out) / 1e3:.0f} kB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--png", action="store_true", help="also time the static PNG")
    args = parser.parse_args()
    measure("scenario4", pyhhpso.load_scenario(4), args.repeats, args.png)
    measure("2 km world", generate_world("large", 1.0, seed=0).scenario, args.repeats, args.png)


if __name__ == "__main__":
    main()
