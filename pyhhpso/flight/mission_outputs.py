"""What a mission writes: its state history as CSV and its figure (the top view with the
checkpoints and each leg's plan, altitude and tracking error against time)."""

from __future__ import annotations

import io as _io
from typing import TYPE_CHECKING

import numpy as np

from ..io.files import PathLike, write_text_atomic
from .checkpoints import checkpoint_label

if TYPE_CHECKING:
    from .mission import Mission


def write_mission_csv(path: PathLike, mission: Mission) -> None:
    """The whole flight's state history as CSV (whole or not at all): t (from the mission's
    start), leg, position, velocity, quaternion (w x y z), body rates, motor speeds, the
    reference position and the tracking error (vehicle metres)."""
    h = mission.history
    buf = _io.StringIO()
    buf.write("t,leg,x,y,z,vx,vy,vz,qw,qx,qy,qz,p,q,r,w1,w2,w3,w4,x_ref,y_ref,z_ref,error\n")
    table = np.column_stack([h["t"], h["position"], h["velocity"], h["quaternion"],
                             h["body_rates"], h["motor_speeds"], h["reference"],
                             h["tracking_error"]])
    for leg, row in zip(h["leg"], table):
        buf.write(f"{repr(float(row[0]))},{int(leg)},"
                  + ",".join(repr(float(v)) for v in row[1:]) + "\n")
    write_text_atomic(path, buf.getvalue())


def plot_mission(mission: Mission, *, title: str | None = None):
    """The whole flight: top view with the checkpoints, their capture circles, each leg's
    plan (dashed) and the flown path; altitude against time; the tracking error over time
    with the replanning instants."""
    from matplotlib.patches import Circle

    from ..viz.plots import flight_figure

    crash = next((leg for leg in mission.legs if leg.report["outcome"] != "completed"), None)
    fig, top, alt, err = flight_figure(
        mission.scenario, mission.history, mission.vehicle.scale,
        [leg.result.waypoints for leg in mission.legs], mission.report,
        plans_label="plans (dashed, one colour a leg)",
        ended=crash.report if crash is not None else None, size=(12.0, 7.5))
    for k, leg in enumerate(mission.legs):
        if len(leg.lead_in):
            top.plot(leg.lead_in[:, 0], leg.lead_in[:, 1], "o", color=f"C{k % 10}", ms=3)
    for k, p in enumerate(mission.checkpoints):
        top.add_patch(Circle((p[0], p[1]), mission.capture_radius, facecolor="none",
                             edgecolor="tab:green", lw=1.0))
        top.plot(p[0], p[1], "*", color="tab:green", ms=11, mec="k", mew=0.5,
                 label="checkpoints (capture radius)" if k == 0 else None)
        top.annotate(checkpoint_label(k), (p[0], p[1]), textcoords="offset points",
                     xytext=(6, 6), fontsize=10, fontweight="bold")
    for leg in mission.legs[1:]:
        top.plot(leg.start[0], leg.start[1], "|", color="k", ms=9, mew=1.5)
        t0 = float(leg.history["t"][0])
        for ax in (alt, err):
            ax.axvline(t0, color="tab:green", lw=0.8, ls=":")
    top.legend(loc="upper left", fontsize=7)
    top.set_title("top view (scenario m); | = replanned there, dots = lead-in")
    err.set_xlabel("mission time (s); dotted = replanned")
    r = mission.report
    fig.suptitle(title or (
        f"{r['scenario']}: {r['vehicle']} mission, {r['checkpoints_visited']}/"
        f"{r['legs_planned']} checkpoints in order, {r['outcome']}, "
        f"{r['total_flight_time_s']:.1f} s"))
    return fig


def save_mission_plot(mission: Mission, out: PathLike, *, outputs=None, **kwargs) -> None:
    """:func:`plot_mission`, saved atomically (png, pdf, svg), or staged in ``outputs``
    (a :class:`pyhhpso.io.files.Outputs`)."""
    from ..viz.plots import save_figure

    save_figure(plot_mission(mission, **kwargs), out, outputs=outputs)


__all__ = ["plot_mission", "save_mission_plot", "write_mission_csv"]
