"""A trajectory as the Crazyflie firmware's piecewise polynomials (``poly4d``).

The firmware flies piecewise 7th-degree polynomials in x, y, z and yaw, each piece with its
duration; its 4 KB trajectory memory holds 31 pieces. The CSV layout of the Crazyflie tools
(whoenig/uav_trajectories, read by crazyswarm's ``uav_trajectory.py``) is one header row
``Duration,x^0,...,x^7,y^0,...,y^7,z^0,...,z^7,yaw^0,...,yaw^7`` and one row per piece,
coefficients ascending in the time since the piece began (s), positions in m, yaw in rad.

:func:`fit_polynomials` fits the pieces by least squares to dense samples of the trajectory,
with position, velocity and acceleration continuous at the joints and the trajectory's
exact start and end (at rest). Joints start evenly spaced in time and are added where the
fit is worst (the time-optimal profile's acceleration jumps) until the largest position
error is below ``tolerance`` or ``max_pieces`` is reached.
"""

from __future__ import annotations

import io as _io
from dataclasses import dataclass

import numpy as np

from .._core import LIMITS, Trajectory
from .files import PathLike, write_text_atomic

DEGREE = 7
MAX_PIECES = 31          # the firmware's trajectory memory: 4096 B / 132 B a piece
CONTINUITY = 2           # position, velocity and acceleration continuous at the joints
AXES = ("x", "y", "z", "yaw")
HEADER = ["Duration"] + [f"{a}^{j}" for a in AXES for j in range(DEGREE + 1)]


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

    def evaluate(self, t, derivative: int = 0) -> np.ndarray:
        """The ``derivative``-th time derivative at times ``t``: an (n, 4) array (x, y, z, yaw)."""
        t = np.atleast_1d(np.asarray(t, dtype=np.float64))
        starts = np.concatenate([[0.0], np.cumsum(self.durations)[:-1]])
        piece = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, self.pieces - 1)
        tau = np.clip(t - starts[piece], 0.0, self.durations[piece])
        out = np.zeros((len(t), 4))
        for j in range(derivative, DEGREE + 1):
            factor = np.prod(np.arange(j - derivative + 1, j + 1)) if derivative else 1.0
            out += factor * self.coefficients[piece, :, j] * (tau ** (j - derivative))[:, None]
        return out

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
         end: np.ndarray) -> np.ndarray:
    """Constrained least squares on normalized pieces; returns (k, 4, 8) coefficients in
    the piece's own time (s)."""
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
    # Equality constraints: continuity of derivatives 0..CONTINUITY in real time at each
    # joint, and position and velocity (rest) at both ends.
    constraints, targets = [], []
    one, zero = np.ones(1), np.zeros(1)
    for i in range(k - 1):
        for d in range(CONTINUITY + 1):
            row = np.zeros(k * n)
            row[i * n:(i + 1) * n] = _basis(one, d)[0] / h[i] ** d
            row[(i + 1) * n:(i + 2) * n] = -_basis(zero, d)[0] / h[i + 1] ** d
            constraints.append(row)
            targets.append(np.zeros(values.shape[1]))
    for d, value in ((0, start), (1, np.zeros_like(start))):
        row = np.zeros(k * n)
        row[:n] = _basis(zero, d)[0] / h[0] ** d
        constraints.append(row)
        targets.append(value)
    for d, value in ((0, end), (1, np.zeros_like(end))):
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
    or when ``max_pieces`` pieces are used.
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
    while True:
        coefficients = _fit(breaks, t, values, start, end)
        poly = Polynomials(np.diff(breaks), coefficients)
        error = np.linalg.norm(poly.evaluate(t)[:, :3] - values[:, :3], axis=1)
        if error.max() <= tolerance or poly.pieces >= max_pieces:
            return poly
        # Split the piece holding the worst error at its midpoint.
        worst = int(np.clip(np.searchsorted(breaks, t[np.argmax(error)], side="right") - 1,
                            0, poly.pieces - 1))
        breaks = np.insert(breaks, worst + 1, 0.5 * (breaks[worst] + breaks[worst + 1]))


def write_csv(path: PathLike, polynomials: Polynomials) -> None:
    """Write the pieces in the Crazyflie tools' CSV layout (atomically)."""
    write_text_atomic(path, polynomials.to_csv())


def read_csv(path: PathLike) -> Polynomials:
    """Read a Crazyflie polynomial CSV (the layout :func:`write_csv` writes)."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        if header != HEADER:
            raise ValueError(f"{path}: not a Crazyflie polynomial CSV (header {header[:3]}...)")
        rows = np.loadtxt(f, delimiter=",", ndmin=2)
    if rows.shape[1] != len(HEADER):
        raise ValueError(f"{path}: rows must hold {len(HEADER)} values, got {rows.shape[1]}")
    return Polynomials(rows[:, 0].copy(), rows[:, 1:].reshape(-1, 4, DEGREE + 1).copy())


__all__ = ["AXES", "CONTINUITY", "DEGREE", "HEADER", "MAX_PIECES", "Polynomials",
           "fit_polynomials", "read_csv", "write_csv"]
