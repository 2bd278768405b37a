"""Regenerate (or check) the built-in scenarios pyhhpso/data/scenario1.json .. scenario4.json.

They are the paper's four scenarios, drawn once by the C++ generator from fixed seeds:
``hhpso::generate_scenario(hhpso::paper_scenario_options(k))`` for k = 1..4, written with
``Scenario::to_json()`` (the terrain of scenario 4 as its Perlin spec: seed and layers).
The same command line is ``hhpso scenario generate --paper K -o FILE``.

    python pyhhpso/data/make_builtin.py           # rewrite the four files
    python pyhhpso/data/make_builtin.py --check   # exit 1 if a file differs from the generator

Run it with the package installed (``pip install .``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pyhhpso
from pyhhpso.io.files import write_text_atomic

HERE = Path(__file__).resolve().parent


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="compare instead of writing; exit 1 on a difference")
    parser.add_argument("--out", type=Path, default=HERE, help="folder (default: beside me)")
    args = parser.parse_args(argv)
    status = 0
    for k in range(1, 5):
        text = pyhhpso.paper_scenario(k).to_json() + "\n"
        path = args.out / f"scenario{k}.json"
        if args.check:
            same = path.is_file() and json.loads(path.read_text()) == json.loads(text)
            print(f"{path}: {'ok' if same else 'DIFFERS from the generator'}")
            status |= 0 if same else 1
        else:
            write_text_atomic(path, text)
            print(f"wrote {path}")
    return status


if __name__ == "__main__":
    sys.exit(main())
