"""Chains of quintic Bézier "corners" y(x), evaluated exactly and vectorised over many curves.

Millard M, Uchida T, Seth A, Delp SL (2013) "Flexing computational muscle: modeling and
simulation of musculotendon dynamics", J Biomech Eng 135(2):021005, Appendix: each muscle curve
is a C1 chain of quintic Bézier segments, each a "corner" between two points with given slopes,
whose control points lie on the two tangent lines, a ``curviness`` fraction of the way to their
intersection. Outside its first and last points a curve continues as a straight line with its
end slope (as OpenSim's SmoothSegmentedFunction does).

A segment is parametric, (x(u), y(u)) for u in [0, 1]; y at a given x needs the root of
x(u) = x, found here by Newton's method from a tabulated guess, with a bracketed
Newton-bisection fallback for any point that did not converge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

SQRT_EPS = math.sqrt(np.finfo(float).eps)
U_TOL = 1e-13  # [-] step or bracket size at which the safe solver stops
GUESS_KNOTS = 512  # uniform-x Hermite intervals per segment for the guess of u(x) (err < 1e-8)
STEP_TOL = 1e-6  # a Newton step below this leaves an error of order step² (~1e-13 at most)
_POWERS = np.arange(6)
# columns of a segment's row: start x, knots per unit x, x(u) - x0 (u^1..u^5), dx/du (u^0..u^4),
# y(u) (u^0..u^5), dy/du (u^0..u^4)
_START, _SCALE = 0, 1
_AX, _DX, _AY, _DY = slice(2, 7), slice(7, 12), slice(12, 18), slice(18, 23)
_COLS = 23
# Bernstein -> power basis of a quintic: x(u) = sum_k (M @ p)_k u^k
_BERNSTEIN = np.array(
    [[math.comb(5, k) * math.comb(k, i) * (-1) ** (k - i) if i <= k else 0 for i in range(6)]
     for k in range(6)], dtype=float,
)  # fmt: skip


def corner(
    x0: float, y0: float, slope0: float, x1: float, y1: float, slope1: float, c: float
) -> tuple[np.ndarray, np.ndarray]:
    """Control points of one quintic Bézier corner from (x0, y0) to (x1, y1).

    The two tangent lines meet at C; the inner control points are doubled at x0 + c·(C - x0)
    and x1 + c·(C - x1) (Millard et al. 2013, Appendix).

    Args:
        c: Scaled curviness in [0, 1] (0 a straight-ish corner, 1 sharp).

    Raises:
        ValueError: the end points and slopes do not make a C-shaped corner.
    """
    if abs(slope0 - slope1) > SQRT_EPS:
        xc = (y1 - y0 - x1 * slope1 + x0 * slope0) / (slope0 - slope1)
    else:  # parallel tangents: meet half-way
        xc = 0.5 * (x0 + x1)
    yc = (xc - x1) * slope1 + y1
    chord = (x1 - x0) ** 2 + (y1 - y0) ** 2
    if not (chord > (xc - x0) ** 2 + (yc - y0) ** 2 and chord > (xc - x1) ** 2 + (yc - y1) ** 2):
        raise ValueError(
            f"no C-shaped corner from ({x0:g}, {y0:g}) slope {slope0:g} to ({x1:g}, {y1:g}) "
            f"slope {slope1:g}"
        )
    mx0, my0 = x0 + c * (xc - x0), y0 + c * (yc - y0)
    mx1, my1 = x1 + c * (xc - x1), y1 + c * (yc - y1)
    return (
        np.array([x0, mx0, mx0, mx1, mx1, x1]),
        np.array([y0, my0, my0, my1, my1, y1]),
    )


@dataclass(frozen=True)
class BezierChain:
    """A C1 chain of quintic Bézier segments, linear with the end slopes outside it.

    Args:
        px: x control points, (n_segments, 6), non-decreasing within and across segments.
        py: y control points, (n_segments, 6).
        slope_lo: dy/dx left of the chain.
        slope_hi: dy/dx right of the chain.
    """

    px: np.ndarray
    py: np.ndarray
    slope_lo: float
    slope_hi: float

    def __post_init__(self) -> None:
        px = np.array(self.px, dtype=float, ndmin=2)
        py = np.array(self.py, dtype=float, ndmin=2)
        if px.shape != py.shape or px.shape[1] != 6:
            raise ValueError("control points are (n_segments, 6) for both x and y")
        if np.any(np.diff(px, axis=1) < 0) or np.any(px[1:, 0] != px[:-1, 5]):
            raise ValueError("x control points must be non-decreasing and segments joined")
        object.__setattr__(self, "px", px)
        object.__setattr__(self, "py", py)

    @property
    def domain(self) -> tuple[float, float]:
        """[x_lo, x_hi] covered by the Bézier segments."""
        return float(self.px[0, 0]), float(self.px[-1, 5])


@dataclass(frozen=True)
class BezierCurves:
    """Several Bézier chains evaluated together: ``curves(x)`` with x of shape (..., n_curves).

    Per point: the segment holding x, a guess of its u from a cubic Hermite table of u(x)
    (|error| ~ 1e-9), then one Newton step on x(u) = x, applied to y through y'(u). The step is
    below :data:`STEP_TOL`, so the error left is of the order of step² (~1e-16, below 1e-12 at
    worst); points whose step is larger go to a bracketed Newton-bisection solve instead.

    Args:
        chains: One chain per column of x.
    """

    chains: tuple[BezierChain, ...]
    _t: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        unique: dict[int, int] = {}
        for c in self.chains:
            unique.setdefault(id(c), len(unique))
        distinct = list({id(c): c for c in self.chains}.values())
        n_seg = max((c.px.shape[0] for c in distinct), default=1)
        rows = np.zeros((len(distinct), n_seg, _COLS))
        rows[..., _SCALE] = 1.0
        guess = np.zeros((len(distinct), n_seg, GUESS_KNOTS, 4))
        guess[..., 1] = 1.0 / GUESS_KNOTS  # unused padding rows: u = r / N
        breaks = np.full((len(self.chains), max(n_seg - 1, 0)), np.inf)
        for j, c in enumerate(distinct):
            k = c.px.shape[0]
            a, b = c.px @ _BERNSTEIN.T, c.py @ _BERNSTEIN.T
            width = c.px[:, 5] - c.px[:, 0]
            rows[j, :k, _START] = c.px[:, 0]
            rows[j, :k, _SCALE] = GUESS_KNOTS / width
            rows[j, :k, _AX] = a[:, 1:]
            rows[j, :k, _DX] = a[:, 1:] * _POWERS[1:]
            rows[j, :k, _AY] = b
            rows[j, :k, _DY] = b[:, 1:] * _POWERS[1:]
            guess[j, :k] = _hermite_table(a[:, 1:], width)
        for i, c in enumerate(self.chains):
            breaks[i, : c.px.shape[0] - 1] = c.px[1:, 0]
        self.__dict__["_t"] = {
            "n_seg": n_seg,
            "breaks": breaks,
            "base": np.array([unique[id(c)] * n_seg for c in self.chains], dtype=np.intp),
            "rows": rows.reshape(-1, _COLS),
            "guess": guess.reshape(-1, GUESS_KNOTS, 4),
            "lo": np.array([c.domain[0] for c in self.chains]),
            "hi": np.array([c.domain[1] for c in self.chains]),
            "slope_lo": np.array([c.slope_lo for c in self.chains]),
            "slope_hi": np.array([c.slope_hi for c in self.chains]),
        }

    def __len__(self) -> int:
        return len(self.chains)

    def __call__(self, x) -> np.ndarray:
        """y(x) per curve; ``x`` is (n_curves,) or (..., n_curves)."""
        x = np.asarray(x, dtype=float)
        t = self._t
        y = self._evaluate(x, derivative=False)
        if t["slope_lo"].any():
            y = y + t["slope_lo"] * np.minimum(x - t["lo"], 0.0)
        if t["slope_hi"].any():
            y = y + t["slope_hi"] * np.maximum(x - t["hi"], 0.0)
        return y

    def slope(self, x) -> np.ndarray:
        """dy/dx per curve, the end slopes outside the chains."""
        x = np.asarray(x, dtype=float)
        t = self._t
        dydx = self._evaluate(x, derivative=True)
        dydx = np.where(x < t["lo"], t["slope_lo"], dydx)
        return np.where(x > t["hi"], t["slope_hi"], dydx)

    def _evaluate(self, x: np.ndarray, derivative: bool) -> np.ndarray:
        t = self._t
        xc = np.clip(x, t["lo"], t["hi"])
        row = t["base"] + (xc[..., None] > t["breaks"]).sum(-1) if t["n_seg"] > 1 else t["base"]
        row = np.broadcast_to(row, xc.shape)
        r = np.take(t["rows"], row, axis=0)
        local = xc - r[..., _START]
        s = local * r[..., _SCALE]
        k = np.fmin(s, GUESS_KNOTS - 1).astype(np.intp)  # s >= 0; NaN -> the last (stays NaN)
        u = np.einsum("...k,...k->...", t["guess"][row, k], _powers(s - k, 4))
        p = _powers(u, 6)
        step = (np.einsum("...k,...k->...", p[..., 1:], r[..., _AX]) - local) / np.einsum(
            "...k,...k->...", p[..., :5], r[..., _DX]
        )
        dy = np.einsum("...k,...k->...", p[..., :5], r[..., _DY])
        if derivative:  # the slope needs no better than the guess's u (error ~1e-9)
            return dy / np.einsum("...k,...k->...", p[..., :5], r[..., _DX])
        y = np.einsum("...k,...k->...", p, r[..., _AY]) - dy * step
        if not np.abs(step).max(initial=0.0) <= STEP_TOL:  # a far guess or NaN: safe solver
            bad = ~(np.abs(step) <= STEP_TOL) & np.isfinite(local)
            rb = r[bad]
            ub = _solve(rb[:, _AX], rb[:, _DX], local[bad])
            y[bad] = np.einsum("ij,ij->i", ub[:, None] ** _POWERS, rb[:, _AY])
        return y


def _powers(u: np.ndarray, n: int) -> np.ndarray:
    """u^0 .. u^(n-1) along a new last axis (repeated products for large arrays: faster)."""
    if u.size <= 512:
        return u[..., None] ** _POWERS[:n]
    p = np.empty((*u.shape, n))
    p[..., 0] = 1.0
    p[..., 1] = u
    for i in range(2, n):
        np.multiply(p[..., i - 1], u, out=p[..., i])
    return p


def _hermite_table(ax: np.ndarray, width: np.ndarray) -> np.ndarray:
    """Cubic Hermite pieces of u(x) on GUESS_KNOTS uniform intervals of each segment, as power
    coefficients in the interval's local coordinate r in [0, 1): (n_seg, GUESS_KNOTS, 4)."""
    targets = np.linspace(0.0, 1.0, GUESS_KNOTS + 1)[None, :] * width[:, None]
    dx = ax * _POWERS[1:]
    u = _solve(ax[:, None, :], dx[:, None, :], targets)
    u[:, 0], u[:, -1] = 0.0, 1.0  # the ends exactly: the curve's end values come out exact
    dxdu = np.einsum("sjk,sk->sj", u[..., None] ** _POWERS[:5], dx)
    m = (width / GUESS_KNOTS)[:, None] / np.maximum(dxdu, 1e-300)  # du/dr
    m = np.minimum(m, 1.0)  # a vertical tangent: any bounded slope (Newton corrects)
    u0, u1, m0, m1 = u[:, :-1], u[:, 1:], m[:, :-1], m[:, 1:]
    return np.stack([u0, m0, 3 * (u1 - u0) - 2 * m0 - m1, 2 * (u0 - u1) + m0 + m1], axis=-1)


def _solve(ax: np.ndarray, dx: np.ndarray, target: np.ndarray, max_iter: int = 100):
    """u in [0, 1] with sum_k ax_k u^k = target (k = 1..5), bracketed Newton-bisection.

    x(u) - x0 rises monotonically from 0 to the segment width, so [0, 1] brackets every root;
    a Newton step that leaves the bracket (or stalls) is replaced by bisection.
    """
    target = np.asarray(target, dtype=float)
    lo, hi = np.zeros_like(target), np.ones_like(target)
    u = np.full_like(target, 0.5)
    for _ in range(max_iter):
        p = u[..., None] ** _POWERS
        f = (p[..., 1:] * ax).sum(-1) - target
        lo = np.where(f < 0, u, lo)
        hi = np.where(f > 0, u, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            new = u - f / (p[..., :5] * dx).sum(-1)
        inside = (new > lo) & (new < hi)
        new = np.where(inside, new, 0.5 * (lo + hi))
        done = (np.abs(new - u) <= U_TOL) | (f == 0) | (hi - lo <= U_TOL)
        u = np.where(f == 0, u, new)
        if np.all(done):
            break
    return u
