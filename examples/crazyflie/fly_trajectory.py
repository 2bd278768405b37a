#!/usr/bin/env python3
"""Fly a trajectory exported by ``hhpso export --format crazyflie`` on a real Crazyflie.

    hhpso plan --scenario 4 -o plan.json
    hhpso export plan.json --format crazyflie -o plan-cf.csv
    python examples/crazyflie/fly_trajectory.py --dry-run plan-cf.csv     # no hardware
    python examples/crazyflie/fly_trajectory.py --uri radio://0/80/2M/E7E7E7E7E7 plan-cf.csv

Needs cflib (``pip install hhpso[crazyflie]``) and, to fly, a Crazyflie with a positioning
system (Lighthouse, Loco, mocap) whose frame is the one the plan's coordinates are in: the
CSV's positions are ABSOLUTE. The sequence (docs/crazyflie-hardware.md):

1. upload the pieces to the trajectory memory (cflib ``TrajectoryMemory``, uncompressed
   ``Poly4D`` elements, 132 bytes each: 4096 bytes hold 31) and define trajectory 1 on them;
2. arm, take off to the trajectory's start height;
3. go to its absolute start position at its start yaw;
4. start the trajectory as absolute (``relative_position=False``, ``relative_yaw=False``;
   crazyswarm's ``startTrajectory`` defaults to relative, and a relative start would shift the
   whole path by wherever the Crazyflie hovers);
5. land where it ends.

``--dry-run`` packs the pieces exactly as cflib does, prints the memory they need and the
commands it would send, and touches no radio; ``--dump FILE`` writes the packed bytes.
A CSV that does not fit the memory is one line on stderr and exit 2.
"""

from __future__ import annotations

import argparse
import sys
import time

from cflib.crazyflie.mem import MemoryElement
from cflib.crazyflie.mem.trajectory_memory import Poly4D

from pyhhpso.io.crazyflie import read_csv

# The firmware's trajectory memory (crazyflie-firmware, crtp_commander_high_level.c:
# TRAJECTORY_MEMORY_SIZE, "4k allows us to store 31 poly4d pieces").
TRAJECTORY_MEMORY_BYTES = 4096
TRAJECTORY_ID = 1


def poly4d_pieces(polynomials) -> list[Poly4D]:
    """cflib's elements for the pieces: per axis x, y, z, yaw the 8 ascending coefficients,
    then the duration (the firmware's ``struct poly4d``)."""
    return [Poly4D(float(d), *(Poly4D.Poly([float(c) for c in axis]) for axis in coefficients))
            for d, coefficients in zip(polynomials.durations, polynomials.coefficients)]


def pack(pieces: list[Poly4D]) -> bytes:
    """The bytes cflib's ``TrajectoryMemory.write_data`` uploads for these elements."""
    return b"".join(bytes(p.pack()) for p in pieces)


def load(path: str, memory_bytes: int = TRAJECTORY_MEMORY_BYTES):
    """The CSV's polynomials, their cflib elements and packed bytes; ValueError (one line)
    when they do not fit the trajectory memory."""
    polynomials = read_csv(path, max_pieces=None)  # the memory checked below, on cflib's bytes
    pieces = poly4d_pieces(polynomials)
    data = pack(pieces)
    if len(data) > memory_bytes:
        per_piece = len(data) // max(len(pieces), 1)
        raise ValueError(f"{path}: {len(pieces)} pieces need {len(data)} bytes, more than the "
                         f"trajectory memory's {memory_bytes} ({memory_bytes // per_piece} pieces)")
    return polynomials, pieces, data


def start_pose(polynomials) -> tuple[float, float, float, float]:
    """x, y, z (m) and yaw (rad) at the trajectory's start: the constant coefficients."""
    c = polynomials.coefficients[0]
    return float(c[0, 0]), float(c[1, 0]), float(c[2, 0]), float(c[3, 0])


def end_position(polynomials) -> tuple[float, float, float]:
    c, d = polynomials.coefficients[-1], polynomials.durations[-1]
    x, y, z = (float(sum(axis[j] * d ** j for j in range(len(axis)))) for axis in c[:3])
    return x, y, z


def fly(uri: str, polynomials, pieces, takeoff_s: float, goto_s: float, land_s: float) -> None:
    import cflib.crtp
    from cflib.crazyflie import Crazyflie
    from cflib.crazyflie.syncCrazyflie import SyncCrazyflie

    cflib.crtp.init_drivers()
    x, y, z, yaw = start_pose(polynomials)
    with SyncCrazyflie(uri, cf=Crazyflie(rw_cache="./cache")) as scf:
        cf = scf.cf
        memories = cf.mem.get_mems(MemoryElement.TYPE_TRAJ)
        if not memories:
            raise RuntimeError(f"{uri}: this Crazyflie's firmware has no trajectory memory")
        memory = memories[0]
        memory.trajectory = pieces
        if not memory.write_data_sync():
            raise RuntimeError(f"{uri}: uploading the trajectory failed")
        commander = cf.high_level_commander
        commander.define_trajectory(TRAJECTORY_ID, 0, len(pieces))
        cf.platform.send_arming_request(True)
        time.sleep(1.0)
        commander.takeoff(z, takeoff_s)
        time.sleep(takeoff_s + 0.5)
        commander.go_to(x, y, z, yaw, goto_s, relative=False)
        time.sleep(goto_s + 0.5)
        commander.start_trajectory(TRAJECTORY_ID, 1.0, relative_position=False, relative_yaw=False)
        time.sleep(polynomials.duration + 0.5)
        commander.land(0.0, land_s)
        time.sleep(land_s + 0.5)
        commander.stop()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("csv", metavar="FILE.csv", help="from hhpso export --format crazyflie")
    parser.add_argument("--dry-run", action="store_true",
                        help="pack and check the pieces, print what would be sent; no radio")
    parser.add_argument("--dump", metavar="FILE.bin", help="--dry-run: write the packed bytes")
    parser.add_argument("--uri", default=None,
                        help="the Crazyflie's URI [default: $CFLIB_URI or radio://0/80/2M/E7E7E7E7E7]")
    parser.add_argument("--takeoff-time", type=float, default=2.0, metavar="S")
    parser.add_argument("--goto-time", type=float, default=3.0, metavar="S")
    parser.add_argument("--land-time", type=float, default=3.0, metavar="S")
    args = parser.parse_args(argv)
    try:
        polynomials, pieces, data = load(args.csv)
    except (OSError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    x, y, z, yaw = start_pose(polynomials)
    print(f"{args.csv}: {len(pieces)} pieces, {len(data)} of {TRAJECTORY_MEMORY_BYTES} bytes of "
          f"trajectory memory, {polynomials.duration:.3f} s")
    print(f"start ({x:.3f}, {y:.3f}, {z:.3f}) m, yaw {yaw:.3f} rad; end "
          "({:.3f}, {:.3f}, {:.3f}) m (absolute)".format(*end_position(polynomials)))
    if args.dry_run:
        print(f"would send: upload {len(data)} bytes at 0; define_trajectory({TRAJECTORY_ID}, 0, "
              f"{len(pieces)}); arm; takeoff({z:.3f}, {args.takeoff_time:g}); "
              f"go_to({x:.3f}, {y:.3f}, {z:.3f}, {yaw:.3f}, {args.goto_time:g}, relative=False); "
              f"start_trajectory({TRAJECTORY_ID}, 1.0, relative_position=False, relative_yaw=False); "
              f"land(0, {args.land_time:g})")
        if args.dump:
            with open(args.dump, "wb") as f:
                f.write(data)
        return 0
    from cflib.utils import uri_helper

    uri = args.uri or uri_helper.uri_from_env()
    try:
        fly(uri, polynomials, pieces, args.takeoff_time, args.goto_time, args.land_time)
    except Exception as exc:  # the radio's and the firmware's errors, as one line
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
