"""A trajectory as the Crazyflie firmware's piecewise polynomials (``poly4d``).

The firmware flies piecewise 7th-degree polynomials in x, y, z and yaw, each piece with its
duration; its 4 KB trajectory memory holds 31 pieces. The CSV layout of the Crazyflie tools
(whoenig/uav_trajectories, read by crazyswarm's ``uav_trajectory.py``) is one header row
``Duration,x^0,...,x^7,y^0,...,y^7,z^0,...,z^7,yaw^0,...,yaw^7`` and one row per piece,
coefficients ascending in the time since the piece began (s), positions in m, yaw in rad.

:func:`fit_polynomials` fits the pieces by least squares to dense samples of the trajectory,
with position, velocity and acceleration continuous at the joints and the trajectory's
exact start and end (at rest; for a smooth trajectory also at zero acceleration). Joints
start evenly spaced in time and are added where the fit is worst (the time-optimal
profile's acceleration jumps) until the largest position error is below ``tolerance`` or
``max_pieces`` is reached.

:func:`fit_within_limits` then checks the fitted pieces' speed, acceleration, jerk and yaw
rate against the vehicle's limits on a fine grid (C++ ``hhpso::motion_peaks``), re-times the
path with the exceeded limits lowered and refits, and finally slows the pieces uniformly in
time by what is still over, so that the file holds the limits it was timed for
(docs/trajectories-lcm-and-the-crazyflie.md, "Limits that hold on the file").
"""

from __future__ import annotations

import io as _io
from dataclasses import dataclass

import numpy as np

from .._core import LIMITS, MotionPeaks, PolynomialTrajectory, Trajectory, VehicleProfile, motion_peaks
from .files import PathLike, display_name, parse_number, read_text_file, write_text_atomic

DEGREE = 7
MAX_PIECES = 31          # the firmware's trajectory memory: 4096 B / 132 B a piece
CONTINUITY = 2           # position, velocity and acceleration continuous at the joints
AXES = ("x", "y", "z", "yaw")
HEADER = ["Duration"] + list(PolynomialTrajectory.COLUMNS)  # x^0 .. yaw^7, the core's order


@dataclass
class Polynomials:
    """Pieces: ``durations`` (k,) in s and ``coefficients`` (k, 4, 8): axis x, y, z, yaw,
    ascending powers of the time within the piece."""
    durations: np.ndarray
    coefficients: np.ndarray

    @property
    def pieces(self) -> int:
        return len(self.durations)

    @property
    def duration(self) -> float:
        return float(self.durations.sum())

    def core(self) -> PolynomialTrajectory:
        """The core's :class:`pyhhpso._core.PolynomialTrajectory` of the pieces: their one
        evaluation, what the simulator flies (ValueError naming the piece and column of a
        duration <= 0 or a non-finite number)."""
        return PolynomialTrajectory(self.durations, self.coefficients.reshape(self.pieces, -1))

    def evaluate(self, t, derivative: int = 0) -> np.ndarray:
        """The ``derivative``-th time derivative at times ``t``: an (n, 4) array (x, y, z, yaw)."""
        return self.core().evaluate(np.atleast_1d(np.asarray(t, dtype=np.float64)), derivative)

    def stretched(self, factor: float) -> "Polynomials":
        """The same path flown ``factor`` (>= 1) times slower: t -> factor t, so speed / factor,
        acceleration / factor^2, jerk / factor^3."""
        powers = float(factor) ** -np.arange(DEGREE + 1)
        return Polynomials(self.durations * factor, self.coefficients * powers)

    def to_csv(self) -> str:
        buf = _io.StringIO()
        buf.write(",".join(HEADER) + "\n")
        for d, c in zip(self.durations, self.coefficients):
            buf.write(",".join(repr(float(v)) for v in [d, *c.reshape(-1)]) + "\n")
        return buf.getvalue()


def _basis(sigma: np.ndarray, derivative: int) -> np.ndarray:
    """Rows of d^k/dσ^k σ^j, j = 0..7, at the normalized times σ."""
    out = np.zeros((len(sigma), DEGREE + 1))
    for j in range(derivative, DEGREE + 1):
        factor = np.prod(np.arange(j - derivative + 1, j + 1)) if derivative else 1.0
        out[:, j] = factor * sigma ** (j - derivative)
    return out


def _fit(breaks: np.ndarray, t: np.ndarray, values: np.ndarray, start: np.ndarray,
         end: np.ndarray, rest_order: int = 1,
         derivatives: list[tuple[np.ndarray, float]] = ()) -> np.ndarray:
    """Constrained least squares on normalized pieces; returns (k, 4, 8) coefficients in
    the piece's own time (s). ``derivatives``: per order 1, 2, ... the sampled derivative and
    its weight in the squares (a Sobolev fit: the derivatives are fitted too)."""
    k = len(breaks) - 1
    n = DEGREE + 1
    h = np.diff(breaks)
    piece = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, k - 1)
    sigma = (t - breaks[piece]) / h[piece]
    normal = np.zeros((k * n, k * n))
    rhs = np.zeros((k * n, values.shape[1]))
    for i in range(k):
        rows = piece == i
        v = _basis(sigma[rows], 0)
        normal[i * n:(i + 1) * n, i * n:(i + 1) * n] = v.T @ v
        rhs[i * n:(i + 1) * n] = v.T @ values[rows]
        for order, (target, weight) in enumerate(derivatives, start=1):
            b = _basis(sigma[rows], order) / h[i] ** order
            normal[i * n:(i + 1) * n, i * n:(i + 1) * n] += weight * (b.T @ b)
            rhs[i * n:(i + 1) * n] += weight * (b.T @ target[rows])
    # Equality constraints: continuity of derivatives 0..CONTINUITY in real time at each
    # joint, position at both ends and derivatives 1..rest_order zero there (rest).
    constraints, targets = [], []
    one, zero = np.ones(1), np.zeros(1)
    for i in range(k - 1):
        for d in range(CONTINUITY + 1):
            row = np.zeros(k * n)
            row[i * n:(i + 1) * n] = _basis(one, d)[0] / h[i] ** d
            row[(i + 1) * n:(i + 2) * n] = -_basis(zero, d)[0] / h[i + 1] ** d
            constraints.append(row)
            targets.append(np.zeros(values.shape[1]))
    rest = [(d, np.zeros_like(start)) for d in range(1, rest_order + 1)]
    for d, value in [(0, start)] + rest:
        row = np.zeros(k * n)
        row[:n] = _basis(zero, d)[0] / h[0] ** d
        constraints.append(row)
        targets.append(value)
    for d, value in [(0, end)] + rest:
        row = np.zeros(k * n)
        row[(k - 1) * n:] = _basis(one, d)[0] / h[-1] ** d
        constraints.append(row)
        targets.append(value)
    c = np.array(constraints)
    m = len(c)
    kkt = np.block([[normal, c.T], [c, np.zeros((m, m))]])
    b = np.vstack([rhs, np.array(targets)])
    try:
        solution = np.linalg.solve(kkt, b)[:k * n]
    except np.linalg.LinAlgError:  # dependent constraints: the least-squares solution
        solution = np.linalg.lstsq(kkt, b, rcond=None)[0][:k * n]
    a = solution.reshape(k, n, values.shape[1]).transpose(0, 2, 1)  # (k, axes, n) in σ
    return a / (h[:, None, None] ** np.arange(n))                   # σ^j = (τ/h)^j


def fit_polynomials(trajectory: Trajectory, *, max_pieces: int = MAX_PIECES,
                    tolerance: float = 2e-4, samples_per_second: float = 400.0,
                    initial_pieces: int = 8) -> Polynomials:
    """Fit :class:`Polynomials` to ``trajectory`` (already at the vehicle's scale).

    Stops when the largest position error on the dense samples is below ``tolerance`` (m)
    or when ``max_pieces`` pieces are used. A smooth trajectory's pieces also start and end
    at zero acceleration (hover to hover).
    """
    if not 1 <= max_pieces <= MAX_PIECES:
        raise ValueError(f"max_pieces must be in 1..{MAX_PIECES}, got {max_pieces}")
    total = trajectory.duration
    cap = LIMITS["max_trajectory_samples"]
    if total * samples_per_second > cap:
        raise ValueError(f"a trajectory of {total:.6g} s takes more than {cap:g} samples to fit "
                         f"at {samples_per_second:g} Hz: too long for Crazyflie polynomials "
                         "(a smaller --scale?)")
    n = max(4000, int(total * samples_per_second))
    t = np.linspace(0.0, total, n)
    s = trajectory.sample(t)
    yaw = np.unwrap(s["yaw"])
    values = np.column_stack([s["position"], yaw])
    start, end = values[0], values[-1]
    breaks = np.linspace(0.0, total, min(initial_pieces, max_pieces) + 1)
    rest_order = 2 if trajectory.profile == "smooth" else 1
    derivatives = []
    if trajectory.profile == "smooth":
        # Fit velocity, acceleration and jerk too, each weighted so that a residual of a
        # fraction of its limit weighs as a position residual of ``tolerance``: the limits
        # then hold on the pieces nearly as on the trajectory. (The time-optimal profile's
        # acceleration jumps: no derivative to fit.) Yaw's higher derivatives by differences.
        v = trajectory.vehicle
        yaw_rate = s["yaw_rate"]
        yaw_acc = np.gradient(yaw_rate, t)
        for target, scale in ((np.column_stack([s["velocity"], yaw_rate]), 1e-3 * v.v_max),
                              (np.column_stack([s["acceleration"], yaw_acc]), 1e-3 * v.a_max),
                              (np.column_stack([s["jerk"], np.gradient(yaw_acc, t)]), 1e-3 * v.j_max)):
            derivatives.append((target, (tolerance / scale) ** 2))
    while True:
        coefficients = _fit(breaks, t, values, start, end, rest_order, derivatives)
        poly = Polynomials(np.diff(breaks), coefficients)
        error = np.linalg.norm(poly.evaluate(t)[:, :3] - values[:, :3], axis=1)
        if error.max() <= tolerance or poly.pieces >= max_pieces:
            return poly
        # Split the piece holding the worst error at its midpoint.
        worst = int(np.clip(np.searchsorted(breaks, t[np.argmax(error)], side="right") - 1,
                            0, poly.pieces - 1))
        breaks = np.insert(breaks, worst + 1, 0.5 * (breaks[worst] + breaks[worst + 1]))


def polynomial_peaks(polynomials: Polynomials, samples_per_second: float = 2000.0) -> MotionPeaks:
    """The peaks of the pieces' speed, accelerations, jerk and yaw rate, every piece sampled
    from its start to its end at ``samples_per_second`` (at least 64 samples a piece)."""
    # Per piece in its own time, from 0 to its duration (evaluate() would take the next piece
    # at a joint).
    counts = [max(64, int(np.ceil(d * samples_per_second))) for d in polynomials.durations]
    piece = np.repeat(np.arange(polynomials.pieces), counts)
    tau = np.concatenate([np.linspace(0.0, d, c) for d, c in zip(polynomials.durations, counts)])

    core = polynomials.core()
    velocity, acceleration, jerk = (core.evaluate_in_pieces(piece, tau, order) for order in (1, 2, 3))
    return motion_peaks(velocity[:, :3], acceleration[:, :3], jerk[:, :3], velocity[:, 3])


@dataclass
class LimitedPolynomials:
    """The pieces that hold the vehicle's limits, with what it took: ``rounds`` re-timings of
    the path with lowered limits, then a uniform slow-down by ``stretch`` (>= 1)."""
    polynomials: Polynomials
    peaks: MotionPeaks
    vehicle: VehicleProfile
    total_acceleration_cap: bool
    rounds: int
    stretch: float
    trajectory_duration: float
    max_error_m: float  # largest position error against the (re-)timed path fitted
    #: the trajectory fitted: the one given, or its path re-timed with the lowered limits
    #: (vehicle metres, scale 1): what the pieces follow within max_error_m before a stretch
    fitted: Trajectory | None = None

    def report(self) -> dict:
        """The peaks beside the limits, for ``--json``."""
        v = self.vehicle
        limits = {"speed": v.v_max, "tangential_acceleration": v.a_max,
                  "normal_acceleration": v.a_max, "acceleration": v.a_max if self.total_acceleration_cap else None,
                  "jerk": v.j_max, "yaw_rate": v.yaw_rate_max}
        return {"peaks": self.peaks.to_dict(), "limits": limits,
                "worst_ratio": self.peaks.worst_ratio(v, self.total_acceleration_cap),
                "max_error_m": self.max_error_m,
                "retime_rounds": self.rounds, "time_stretch": self.stretch,
                "file_duration_s": self.polynomials.duration,
                "trajectory_duration_s": self.trajectory_duration}


# The file's peaks are brought this far below the limits, so that a grid finer than the
# check's still finds them within.
_MARGIN = 1e-5


def fit_within_limits(trajectory: Trajectory, *, max_rounds: int = 3, max_refits: int = 2,
                      tolerance: float = 2e-4, **fit_options) -> LimitedPolynomials:
    """Fit :class:`Polynomials` to ``trajectory`` whose sampled speed, accelerations, jerk
    (when the vehicle gives ``j_max``) and yaw rate hold the vehicle's limits (the total
    acceleration too when the trajectory caps it).

    While the fit exceeds a limit, it is refitted with a 4 times smaller position tolerance
    (more pieces, at most ``max_refits`` times while pieces are left); then the path is
    re-timed for each exceeded limit divided by its ratio r and refitted (at most
    ``max_rounds`` times); what is left over is taken by slowing the pieces uniformly in time
    (:meth:`Polynomials.stretched`)."""
    vehicle, cap = trajectory.vehicle, trajectory.total_acceleration_cap
    control = np.asarray(trajectory.control_points)  # already at the vehicle's scale
    timed, rounds = trajectory, 0
    poly = fit_polynomials(timed, tolerance=tolerance, **fit_options)
    peaks = polynomial_peaks(poly)
    max_pieces = fit_options.get("max_pieces", MAX_PIECES)
    for _ in range(max_refits):
        if peaks.worst_ratio(vehicle, cap) <= 1.0 - _MARGIN or poly.pieces >= max_pieces:
            break
        tolerance /= 4.0
        poly = fit_polynomials(timed, tolerance=tolerance, **fit_options)
        peaks = polynomial_peaks(poly)
    limits = {"v": vehicle.v_max, "a": vehicle.a_max, "w": vehicle.yaw_rate_max, "j": vehicle.j_max}
    while peaks.worst_ratio(vehicle, cap) > 1.0 - _MARGIN and rounds < max_rounds:
        a_peak = max(peaks.tangential_acceleration, peaks.normal_acceleration,
                     peaks.acceleration if cap else 0.0)
        ratios = {"v": peaks.speed / vehicle.v_max, "a": a_peak / vehicle.a_max,
                  "w": peaks.yaw_rate / vehicle.yaw_rate_max,
                  "j": peaks.jerk / vehicle.j_max if vehicle.j_max else 0.0}
        for key, r in ratios.items():
            if r > 1.0 - _MARGIN:
                limits[key] /= r * (1.0 + 10 * _MARGIN)
        lowered = VehicleProfile(limits["v"], limits["a"], limits["w"], 1.0, vehicle.name,
                                 j_max=limits["j"])
        timed = Trajectory(control, lowered, 1.0, profile=trajectory.profile,
                           total_acceleration_cap=cap)
        poly = fit_polynomials(timed, tolerance=tolerance, **fit_options)
        peaks = polynomial_peaks(poly)
        rounds += 1
    t = np.linspace(0.0, timed.duration, 20001)
    error = float(np.linalg.norm(poly.evaluate(t)[:, :3] - timed.sample(t)["position"], axis=1).max())
    stretch = 1.0
    if peaks.worst_ratio(vehicle, cap) > 1.0 - _MARGIN:
        stretch = peaks.time_stretch(vehicle, cap) / (1.0 - _MARGIN)
        poly = poly.stretched(stretch)
        peaks = polynomial_peaks(poly)
    return LimitedPolynomials(poly, peaks, vehicle, cap, rounds, stretch, trajectory.duration,
                              error, timed)


def limits_text(report: dict) -> str:
    """Two lines for the text report: the file's peaks against the limits, and what it took."""
    p, lim = report["peaks"], report["limits"]
    parts = [f"speed {p['speed']:.3f}/{lim['speed']:g} m/s",
             f"acceleration {max(p['tangential_acceleration'], p['normal_acceleration']):.3f}"
             f"/{lim['tangential_acceleration']:g} m/s^2 (total {p['acceleration']:.3f})",
             f"yaw rate {p['yaw_rate']:.3f}/{lim['yaw_rate']:.3f} rad/s"]
    if lim["jerk"] is not None:
        parts.insert(2, f"jerk {p['jerk']:.2f}/{lim['jerk']:g} m/s^3")
    how = (f"re-timed {report['retime_rounds']}x, slowed x{report['time_stretch']:.4f}: "
           f"{report['file_duration_s']:.3f} s (trajectory {report['trajectory_duration_s']:.3f} s)")
    return "peaks on the file: " + ", ".join(parts) + "\n" + how


def write_csv(path: PathLike, polynomials: Polynomials) -> None:
    """Write the pieces in the Crazyflie tools' CSV layout (atomically)."""
    write_text_atomic(path, polynomials.to_csv())


def read_csv(path: PathLike, max_pieces: int | None = MAX_PIECES) -> Polynomials:
    """Read a Crazyflie polynomial CSV (the layout :func:`write_csv` writes). ValueError in
    one line naming the file, the line (the header is line 1) and the column for a wrong
    header, a malformed row, a non-finite number, a duration <= 0 (each piece checked by the
    core, :meth:`pyhhpso._core.PolynomialTrajectory.piece_problem`), no pieces, or more
    than ``max_pieces`` (the firmware's trajectory memory holds 31; None: no limit, for a
    caller that checks the memory itself)."""
    lines = read_text_file(path).splitlines()
    path = display_name(path)
    header = lines[0].strip().split(",") if lines else []
    if header != HEADER:
        raise ValueError(f"{path}: line 1: not a Crazyflie polynomial CSV header "
                         f"(Duration,x^0,...,yaw^7), got {','.join(header[:3])!r}...")
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        where = f"{path}: line {number} (piece {len(rows)})"
        if max_pieces is not None and len(rows) == max_pieces:
            raise ValueError(f"{where}: more than {max_pieces} pieces, the most the Crazyflie's "
                             f"trajectory memory (4096 bytes) holds")
        fields = line.split(",")
        if len(fields) != len(HEADER):
            raise ValueError(f"{where}: {len(HEADER)} values expected (Duration, x^0 .. yaw^7), "
                             f"got {len(fields)}")
        values = []
        for column, text in zip(HEADER, fields):
            try:
                values.append(parse_number(text))
            except ValueError as exc:
                raise ValueError(f"{where}: {column}: {exc}") from None
        problem = PolynomialTrajectory.piece_problem(values[0], np.asarray(values[1:]))
        if problem:
            raise ValueError(f"{where}: {problem}")
        rows.append(values)
    if not rows:
        raise ValueError(f"{path}: no pieces (only the header)")
    table = np.asarray(rows, dtype=np.float64)
    return Polynomials(table[:, 0].copy(), table[:, 1:].reshape(-1, 4, DEGREE + 1).copy())


__all__ = ["AXES", "CONTINUITY", "DEGREE", "HEADER", "MAX_PIECES", "LimitedPolynomials",
           "Polynomials", "fit_polynomials", "fit_within_limits", "limits_text", "polynomial_peaks", "read_csv",
           "write_csv"]
