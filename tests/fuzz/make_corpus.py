"""Writes the seed corpus (tests/fuzz/corpus/) and the crash-reproduction inputs of the
issue's findings (tests/fuzz/crashes/): ``python tests/fuzz/make_corpus.py``.

Each file is one fuzz input: a first byte that picks the target (see harness.py: 0 the
scenario parser, 6 the waypoint JSON reader, 7 the CSV reader, 8-12 the flight side), then
the document. The corpus holds, a folder per target, the built-in scenarios and small
mutations of them, and small valid and edge inputs of the flight side (the LCM ones
encoded with the installed pyhhpso); the crash folder holds one
input per class of finding, and every file in it is a regression test
(tests/python/test_fuzz.py). Deterministic: running it again gives the same files.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SCENARIO, WAYPOINTS_JSON, WAYPOINTS_CSV = b"\x00", b"\x06", b"\x07"
VEHICLE, FLIGHT, LCM, EXPORT, BENCH = b"\x08", b"\x09", b"\x0a", b"\x0b", b"\x0c"

MINI = {"name": "mini", "start": [5.0, 5.0, 10.0], "goal": [95.0, 95.0, 10.0],
        "radars": [{"position": [30.0, 60.0], "range": 10.0}],
        "missiles": [{"position": [60.0, 30.0], "range": 10.0}],
        "no_fly_zones": [{"shape": "box", "center": [50.0, 50.0], "size": [6.0, 4.0],
                          "yaw_deg": 30}]}


def scen(doc) -> bytes:
    return SCENARIO + (doc if isinstance(doc, bytes) else json.dumps(doc).encode())


def with_(doc, **changes):
    d = copy.deepcopy(doc)
    d.update(changes)
    return d


def zone(shape, z):
    base = {"box": {"shape": "box", "center": [50, 50], "size": [4, 4]},
            "cylinder": {"shape": "cylinder", "center": [50, 50], "radius": 2},
            "polygon": {"shape": "polygon", "vertices": [[48, 48], [52, 48], [52, 52], [48, 52]]}}
    return dict(base[shape], z_min=-z, z_max=z)


def corpus() -> dict[str, bytes]:
    out = {}
    for k in range(1, 5):
        text = (ROOT / "pyhhpso" / "data" / f"scenario{k}.json").read_bytes()
        out[f"scenario{k}"] = SCENARIO + text
    out["mini"] = scen(MINI)
    out["mini-perlin"] = scen(with_(MINI, terrain={"type": "perlin", "spacing": 2, "seed": 3,
                                                   "layers": [{"frequency": 0.02,
                                                               "amplitude": 15}]}))
    out["mini-grid"] = scen(with_(MINI, terrain={"type": "grid", "spacing": 50,
                                                 "heights": [[0, 1, 2], [1, 2, 3], [0, 0, 1]]}))
    out["mini-cylinder-polygon"] = scen(with_(MINI, no_fly_zones=[
        {"shape": "cylinder", "center": [40, 40], "radius": 3, "z_min": 0, "z_max": 30},
        {"shape": "polygon", "vertices": [[60, 60], [70, 62], [66, 70]]}]))
    out["mini-vehicle"] = scen(with_(MINI, vehicle={"h_safe": 3, "theta_max_deg": 60,
                                                    "climb": [0, 0, 0.5], "glide": [0, 0, -0.5]},
                                     radar_model={"sigma_dbsm": -20, "zeta1": 1.5, "zeta2": 1e-5},
                                     weights=[1, 1, 1, 1, 1]))
    out["mini-straight-through"] = scen({"start": [5, 50, 10], "goal": [95, 50, 10],
                                         "no_fly_zones": [zone("box", 1e4)]})
    out["mini-map"] = scen(with_(MINI, map={"x_min": -50, "x_max": 150, "y_min": 0,
                                            "y_max": 120, "z_max": 200}))
    out["waypoints-json"] = WAYPOINTS_JSON + b'{"waypoints": [[5, 5, 10], [50, 50, 20], [95, 95, 10]]}'
    out["waypoints-csv"] = WAYPOINTS_CSV + b"x,y,z\n5,5,10\n50,50,20\n95,95,10\n"
    out["waypoints-csv-plain"] = WAYPOINTS_CSV + b"# a path\n5,5,10\n\n95, 95 ,1e1\n"
    return out


# The number decoding of harness._Bytes: a sensible value is a byte below 224 and a fraction
# of its range in two bytes; an extreme is 224 + its index in harness.EXTREMES; raw bits 248
# and eight bytes.
def fraction(f: float) -> bytes:
    return b"\x00" + int(round(f * 65535)).to_bytes(2, "little")


def extreme(value: float) -> bytes:
    from harness import EXTREMES

    return bytes([224 + [repr(v) for v in EXTREMES].index(repr(value))])


ZERO, MINUS_ONE, TINY, HUGE = extreme(0.0), extreme(-1.0), extreme(1e-300), extreme(1e308)
NAN, INF = extreme(float("nan")), extreme(float("inf"))


def vehicles() -> dict[str, bytes]:
    data = ROOT / "data" / "vehicles"
    generic = json.loads((data / "generic.json").read_text())
    out = {name: VEHICLE + (data / f"{name}.json").read_bytes() for name in ("generic", "crazyflie")}
    out["limits-only"] = VEHICLE + json.dumps({"name": "bare", "scale": 1.0, "limits": generic["limits"]}).encode()
    mellinger = copy.deepcopy(generic)
    mellinger["controller"]["type"] = "mellinger"
    out["mellinger"] = VEHICLE + json.dumps(mellinger).encode()
    heavy = copy.deepcopy(generic)
    heavy["body"]["mass"] = 3.0  # more than the rotors lift: it sinks or crashes
    out["underpowered"] = VEHICLE + json.dumps(heavy).encode()
    small = copy.deepcopy(generic)
    small["scale"] = 0.01
    out["scale-0.01"] = VEHICLE + json.dumps(small).encode()
    out["mass-0"] = VEHICLE + json.dumps(dict(generic, body=dict(generic["body"], mass=0))).encode()
    out["not-utf8"] = VEHICLE + b'{"name": "\xff", "limits": {}}'
    return out


def flights() -> dict[str, bytes]:
    """generic/crazyflie, step, history rate, wind x y z, settle time, gusts on?, gusts,
    gust time, seed (pick), controller (pick); see harness._check_flight_options."""
    def options(vehicle=0, step=fraction(0.5), rate=fraction(0.2), wind=(fraction(0.5),) * 3,
                settle=fraction(0.5), gusty=0, gusts=fraction(0.5), gust_time=fraction(0.3),
                seed=b"\x00" * 8, seed_pick=1, controller=0) -> bytes:
        return FLIGHT + bytes([vehicle]) + step + rate + b"".join(wind) + settle + bytes([gusty]) \
            + gusts + gust_time + seed + bytes([seed_pick, controller])

    return {"generic": options(), "crazyflie-mellinger": options(vehicle=1, controller=2),
            "gusts": options(gusty=1, seed=(12345).to_bytes(8, "little"), seed_pick=0),
            "step-0": options(step=ZERO), "step-nan": options(step=NAN),
            "step-tiny": options(step=TINY), "settle-1e308": options(settle=HUGE),
            "wind-inf": options(wind=(INF, ZERO, ZERO)), "rate-minus-one": options(rate=MINUS_ONE),
            "gust-time-0": options(gusty=1, gust_time=ZERO), "seed-2-64": options(seed_pick=3),
            "seed-minus-1": options(seed_pick=4), "controller-text": options(controller=3) + b"pid!"}


def lcm_messages() -> dict[str, bytes]:
    """Encoded lcmt_bspline messages of a short hop (the generated types of the installed
    pyhhpso); the mode byte 6 also feeds them to a SimServer, 1 drops the fingerprint."""
    import numpy as np

    import pyhhpso
    from pyhhpso.flight.serve import bspline_message

    hop = np.array([[50, 50, 10], [50.3, 50, 10], [50.7, 50, 10], [51, 50, 10]], float)
    good = bspline_message(pyhhpso.make_trajectory(hop, "generic"), 1).encode()
    off_map = bspline_message(pyhhpso.make_trajectory(hop + [500, 0, 0], "generic"), 2).encode()
    underground = bspline_message(pyhhpso.make_trajectory(hop - [0, 0, 20], "generic"), 3).encode()
    return {"hop": LCM + b"\x00" + good, "hop-served": LCM + b"\x06" + good,
            "hop-no-fingerprint": LCM + b"\x07" + good[8:],
            "off-map-served": LCM + b"\x06" + off_map,
            "underground-served": LCM + b"\x06" + underground,
            "truncated-served": LCM + b"\x06" + good[:40], "empty-served": LCM + b"\x06"}


def exports() -> dict[str, bytes]:
    """generic/crazyflie, points - 2, the points' x y z, the rate; see harness._check_export."""
    def export(vehicle, points, rate=fraction(0.1)) -> bytes:
        return EXPORT + bytes([vehicle, len(points) - 2]) + b"".join(b"".join(p) for p in points) + rate

    line = [(fraction(k / 4), fraction(k / 5), fraction(0.5)) for k in range(4)]
    return {"generic": export(0, line), "crazyflie": export(1, line),
            "two-points": export(0, line[:2]), "repeated-point": export(0, [line[0]] * 4),
            "rate-0": export(0, line, ZERO), "rate-nan": export(0, line, NAN),
            "rate-1e308": export(0, line, HUGE), "point-at-inf": export(0, line[:3] + [(INF, ZERO, ZERO)])}


def bench() -> dict[str, bytes]:
    """The first line for the parsers; each further line an option of the bench command
    (its first character picks it: harness.BENCH_OPTIONS) and its value."""
    from harness import BENCH_OPTIONS

    def option(name: str, value: str = "") -> str:
        return chr(BENCH_OPTIONS.index(name)) + value

    def doc(first: str, *options: str) -> bytes:
        return BENCH + "\n".join((first,) + options).encode()

    return {"all": doc("all", option("--runs", "3"), option("--jobs", "2")),
            "list": doc("1,2", option("--algorithms", "hhpso,ga"), option("--mode", "strict"),
                        option("--seed-base", "7"), option("-o", "out"), option("--json")),
            "file": doc("s.json,/s.json", option("--scenarios", "3,s.json")),
            "runs-0": doc("both", option("--runs", "0")),
            "runs-huge": doc("paper", option("--runs", "1" + "0" * 30)),
            "jobs-minus": doc("hhpso,hhpso", option("--jobs", "-1")),
            "seed-base-minus": doc(",", option("--seed-base", "-1")),
            "output-empty": doc("", option("-o", "")),
            "ray": doc("bogus", option("--ray", "auto"))}


def crashes() -> dict[str, bytes]:
    """One input per class of finding in the issue; each must now be handled cleanly."""
    out = {}
    for shape in ("box", "cylinder", "polygon"):
        for z in (1e300, 1e308):
            out[f"huge-z-{shape}-{z:g}"] = scen({"start": [5, 50, 10], "goal": [95, 50, 10],
                                                 "no_fly_zones": [zone(shape, z)]})
    out["zone-centre-1e308"] = scen(with_(MINI, no_fly_zones=[
        {"shape": "box", "center": [1e308, 50], "size": [4, 4]}]))
    depth = 100000
    out["nested-100000"] = scen(b'{"start": [5, 5, 10], "goal": [95, 95, 10], "terrain": '
                                b'{"type": "perlin", "seed": ' + b"[" * depth + b"]" * depth + b"}}")
    out["perlin-fine-10-layers"] = scen(with_(MINI, terrain={
        "type": "perlin", "spacing": 0.01, "layers": [{"frequency": 0.05, "amplitude": 2}] * 10}))
    out["perlin-many-layers"] = scen(
        b'{"start": [5, 5, 10], "goal": [95, 95, 10], "terrain": {"type": "perlin", "layers": ['
        + b",".join([b'{"frequency": 0.05, "amplitude": 1}'] * 10001) + b"]}}")
    out["grid-2x2-wide-map"] = scen(with_(MINI, map={"x_max": 1e12, "y_max": 1e12, "z_max": 100},
                                          terrain={"type": "grid", "spacing": 1e12,
                                                   "heights": [[0, 0], [0, 0]]}))
    out["flat-spacing-1e-9"] = scen(with_(MINI, terrain={"type": "flat", "spacing": 1e-9}))
    out["missile-range-1e77"] = scen(with_(MINI, missiles=[{"position": [60, 30], "range": 1e77}]))
    out["radar-range-1e308"] = scen(with_(MINI, radars=[{"position": [30, 60], "range": 1e308}]))
    out["weights-1e308"] = scen(with_(MINI, weights=[1e308, 1e308, 1e308, 1e308, 1e308]))
    out["glide-1e308"] = scen(with_(MINI, vehicle={"glide": [1e308, 0, 0]}))
    out["missile-one-number"] = scen(with_(MINI, missiles=[{"position": [60], "range": 10}]))
    out["nul-after-document"] = scen(json.dumps(MINI).encode() + b"\x00")
    out["utf16-scenario"] = scen(json.dumps(MINI).encode("utf-16"))
    out["utf32-scenario"] = scen(json.dumps(MINI).encode("utf-32"))
    out["invalid-utf8-scenario"] = scen(b'{"name": "\xff\xfe\xc3\x28", ' + json.dumps(MINI).encode()[1:])
    out["pentagram-zone"] = scen(with_(MINI, no_fly_zones=[{"shape": "polygon", "vertices": [
        [60, 50], [43.8, 55.9], [53.1, 40.5], [53.1, 59.5], [43.8, 44.1]]}]))
    out["integer-10e400"] = scen(b'{"start": [5, 5, 1' + b"0" * 400 + b'], "goal": [95, 95, 10]}')
    out["waypoint-at-1e300"] = scen(with_(MINI, start=[5, 5, 1e300]))
    out["waypoints-json-nested"] = WAYPOINTS_JSON + b'{"waypoints": ' + b"[" * depth + b"]" * depth + b"}"
    out["waypoints-json-10e400"] = WAYPOINTS_JSON + b'{"waypoints": [[1' + b"0" * 400 + b", 0, 0], [1, 1, 1]]}"
    out["waypoints-csv-typo-header"] = WAYPOINTS_CSV + b"x,y,zz\n5,5,10\n95,95,10\n"
    out["waypoints-csv-underscore"] = WAYPOINTS_CSV + b"1_000,5,10\n95,95,10\n"
    out["waypoints-csv-bom"] = WAYPOINTS_CSV + b"\xef\xbb\xbf5,5,10\n50,50,20\n95,95,10\n"
    out["waypoints-csv-utf16"] = WAYPOINTS_CSV + "5,5,10\n95,95,10\n".encode("utf-16")
    out["waypoints-csv-binary"] = WAYPOINTS_CSV + bytes(range(256))
    return out


def main() -> None:
    for folder, files in (("corpus/scenario", corpus()), ("corpus/vehicle", vehicles()),
                          ("corpus/flight", flights()), ("corpus/lcm", lcm_messages()),
                          ("corpus/export", exports()), ("corpus/bench", bench()),
                          ("crashes", crashes())):
        target = HERE / folder
        target.mkdir(parents=True, exist_ok=True)
        for name, data in files.items():
            (target / name).write_bytes(data)
        print(f"{target}: {len(files)} files")


if __name__ == "__main__":
    main()
