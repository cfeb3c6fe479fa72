"""Wrapping through a torus (a ring) as OpenSim 4.6's WrapTorus does it: over a local cylinder.

The torus lies in the xy plane of its frame, centred on the origin: its tube, of radius
``inner_radius`` r, runs round the circle of radius ``outer_radius`` R (the ring's centre line;
the hole's radius is R - r). A path is meant to run through the hole and press on the inner side of
the ring, as a tendon in a pulley or a retinaculum.

OpenSim does not wrap over the torus itself. For each straight piece p1 -> p2 it

1. picks a point c on the centre circle "nearest" the piece's line (:func:`nearest_on_ring`;
   not the true nearest point: see there);
2. puts a cylinder of radius r along the circle's tangent at c (an infinitely long one,
   10 km), whose +x side faces the torus's axis;
3. wraps the piece over that cylinder with OpenSim's cylinder algorithm (our
   :class:`WrapCylinder` with ``tangency="opensim"``), always on its +x side: the inside of the
   ring.

So the contact points lie on that tangent cylinder; they are on the torus itself only where the
piece lies in the plane through the torus's axis and c (then the path is the exact arc of the
tube's cross-section). The arc length is that of the cylinder's helix. This is not a geodesic
of the torus; we reproduce OpenSim's construction so that a converted model reports OpenSim's
lengths and moment arms (the moment arm is that of a unit tension carried through the contact
points, as for every surface, not -dL/dq).

Every piece that gets past step 1 reports OpenSim's ``wrapped`` status, never ``mandatory``
or ``inside`` (OpenSim's WrapTorus returns that whatever the cylinder found): the path takes,
among the pieces in the wrap's range, the wrap that lengthens it least, and a piece the
cylinder leaves straight (or with an end inside the cylinder) stays straight. The cylinder
always wraps on its +x side, so a piece that passes outside the ring may still be pulled round
the inside of the tube, as in OpenSim. On a path with several wraps OpenSim also slides the
contact points towards tangency (:func:`slide_to_tangency`), and so do we.

Measured against OpenSim 4.6 (``tests/test_osim_torus.py``: random rings, every quadrant, via
points): the same lengths and moment arms to round-off on single wraps, and on paths whose other
wrap objects stay clear of the path. Where a second surface on the same path also wraps, OpenSim
4.6 and ergocli part (as for any two surfaces on one path; see README).
"""

from __future__ import annotations

import math

import numpy as np

from ergocli.model.wrapping.cylinder import WrapCylinder
from ergocli.model.wrapping.surface import NO_WRAP, WrapHit, WrapStatus, WrapSurface, side

TUBE_LENGTH = 10000.0  # [m] OpenSim's local cylinder: long enough never to end
NOT_WRAPPED = WrapHit(WrapStatus.WRAPPED)  # OpenSim's status when its cylinder wrapped nothing
CHORD_M = 0.002  # [m] OpenSim's chords along a cylinder's helix
TANGENCY_THRESHOLD = math.radians(0.1)  # OpenSim's tangency tolerance on a cylinder [rad]
TANGENCY_ITERATIONS = 100  # OpenSim's limit on sliding a cylinder's contacts

# OpenSim's search for the ring point (MINPACK's lmdif in OpenSim's copy: a fixed forward-
# difference step, and a step bound reset to the factor when it starts below 1e-4)
LM_FTOL = 1e-4
LM_XTOL = 1e-4
LM_FACTOR = 0.2
LM_MAX_EVALS = 500
LM_FD_STEP = 1e-5  # [m]
LM_MACHEP = 1.2e-16
LM_DWARF = 1e-38


class WrapTorus(WrapSurface):
    """A torus in the xy plane of its frame, centred on the origin.

    Args:
        inner_radius: Radius of the tube [m] (OpenSim's ``inner_radius``).
        outer_radius: Radius of the tube's centre circle [m] (``outer_radius``), > inner.
        quadrant: The side of the torus frame the ring point c must lie on (``all``: any).
    """

    kind = "torus"

    def __init__(self, inner_radius: float, outer_radius: float, quadrant: str = "all") -> None:
        super().__init__(quadrant)
        self.inner_radius = float(inner_radius)
        self.outer_radius = float(outer_radius)
        if not 0.0 < self.inner_radius < self.outer_radius:
            raise ValueError(
                f"a torus needs 0 < inner_radius < outer_radius, got {self.inner_radius:g} "
                f"and {self.outer_radius:g} m"
            )
        # OpenSim's local cylinder is never finalized: it keeps the default side, +x
        self._tube = WrapCylinder(self.inner_radius, TUBE_LENGTH, "+x", tangency="opensim")

    def wrap(
        self, p1: np.ndarray, p2: np.ndarray, method: str = "hybrid", single: bool = True
    ) -> WrapHit:
        """Wrap the piece p1 -> p2 through the torus (see :meth:`WrapSurface.wrap`)."""
        c = nearest_on_ring(self.outer_radius, p1, p2, self.axis, self.sign)
        if c is None:
            return NO_WRAP
        if not math.isfinite(c[0]):
            # the search ended on the torus's axis: OpenSim's cylinder gets no direction there
            # (NaN) and its wrap is never taken
            return NOT_WRAPPED
        rotation, shift = tube_frame(c)
        q1, q2 = rotation @ p1 + shift, rotation @ p2 + shift
        hit = self._tube.wrap(q1, q2, method, True)
        if not hit.wraps:
            return NOT_WRAPPED
        r1, r2, arc = hit.r1, hit.r2, hit.arc_m
        if not single:
            r1, r2, arc = slide_to_tangency(q1, q2, r1, r2, self.inner_radius)
        return WrapHit(
            WrapStatus.WRAPPED, rotation.T @ (r1 - shift), rotation.T @ (r2 - shift), arc
        )


def tube_frame(c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rotation, shift) of OpenSim's local cylinder at the ring point c (torus frame [m]).

    A point p of the torus frame is ``rotation @ p + shift`` in the cylinder's frame: its
    origin at c, x towards the torus's axis, y along -z, z along the circle's tangent (x × y).
    """
    inward = -c
    x = inward / math.sqrt(float(inward @ inward))
    y = np.array([0.0, 0.0, -1.0])
    z = np.array([-x[1], x[0], 0.0])  # x × y for x in the xy plane
    rotation = np.array([x, y, z])
    return rotation, rotation @ inward


def slide_to_tangency(
    p1: np.ndarray, p2: np.ndarray, r1: np.ndarray, r2: np.ndarray, radius: float
) -> tuple[np.ndarray, np.ndarray, float]:
    """OpenSim's iteration of a cylinder's contact points towards tangency, on a path with
    several wraps: (r1, r2, arc length [m]) from its first contact points r1, r2.

    The cylinder (``radius`` [m], along z) is the torus's local one; OpenSim iterates any
    cylinder's contacts so when the path has more than one wrap (our own WrapCylinder takes the
    tangent points there instead). Each pass builds the helix from r1 to r2, cut into 2 mm chords;
    where the straight line from an end meets the helix at more than 0.1° from its slope,
    that contact point is moved 1.5 times the way to where the line from the end through the
    first chord point crosses the contact's line along the axis, and the helix is rebuilt, at
    most 100 times. The over-relaxed step does not always settle: the contacts can run far
    along the (10 km) cylinder, and OpenSim reports that path.
    """
    r1, r2 = r1.copy(), r2.copy()
    long_way = _long_way(p1, p2, r1, r2)
    sense = -1.0 if long_way else 1.0
    for iteration in range(TANGENCY_ITERATIONS + 1):
        turn = math.atan2(r1[0] * r2[1] - r1[1] * r2[0], r1[0] * r2[0] + r1[1] * r2[1])
        theta = 2.0 * math.pi - turn if long_way else turn
        axial = float(r2[2] - r1[2])
        arc = math.hypot(radius * theta, axial)
        chords = max(int(arc / CHORD_M), 1)
        if chords < 2 or iteration == TANGENCY_ITERATIONS:
            break
        t = 1.0 / chords
        moved1 = _slide(p1, r1, _helix_point(r1, sense * t * theta, t * axial))
        moved2 = _slide(p2, r2, _helix_point(r1, sense * (1.0 - t) * theta, (1.0 - t) * axial))
        if not (moved1 or moved2):
            break
    return r1, r2, arc


def _long_way(p1, p2, r1, r2) -> bool:
    """OpenSim's test of a constrained cylinder wrap going the long way round, from the contact
    points' positions round the axis (taken at the ends' heights, as it does)."""
    a = np.array([r1[0], r1[1], p1[2]])
    b = np.array([r2[0], r2[1], p2[2]])
    radial = np.array([a[0] + b[0], a[1] + b[1], 0.0])
    return float(radial @ ((a - p1) + (b - p2))) < 0.0


def _helix_point(r1: np.ndarray, angle: float, rise: float) -> np.ndarray:
    """r1 turned by ``angle`` about z and raised by ``rise`` [m]."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * r1[0] - s * r1[1], s * r1[0] + c * r1[1], r1[2] + rise])


def _slide(end: np.ndarray, contact: np.ndarray, along: np.ndarray) -> bool:
    """Move ``contact`` (in place) along z if the line end -> contact is not tangent to the
    helix through ``along`` (its next chord point); True if it moved."""
    to_contact = _unit_or_zero(contact - end)
    to_next = _unit_or_zero(along - contact)
    alpha = math.acos(max(-1.0, min(1.0, float(to_contact[2]))))
    omega = math.acos(max(-1.0, min(1.0, float(to_next[2]))))
    if abs(alpha - omega) <= TANGENCY_THRESHOLD:
        return False
    # where the line from the end through the chord point passes the contact's axial line
    d = _unit_or_zero(along - end)
    w = np.array([end[0] - contact[0], end[1] - contact[1], end[2]])  # end - (x, y, 0) of contact
    # the point (x, y, z) of the contact's axial line nearest the line end + s d
    denom = 1.0 - d[2] * d[2]
    if denom > 1e-10:
        s = (d[2] * w[2] - float(w @ d)) / denom
        z = end[2] + s * d[2]
        contact[2] += 1.5 * (z - contact[2])
    return True


def _unit_or_zero(v: np.ndarray) -> np.ndarray:
    n = math.sqrt(float(v @ v))
    return v / n if n > 0.0 else v * 0.0


def nearest_on_ring(
    radius: float, p1: np.ndarray, p2: np.ndarray, axis: int = 0, sign: int = 0
) -> np.ndarray | None:
    """OpenSim's point of the circle (``radius`` [m], xy plane, centred) for the line p1 p2.

    Along the line, from each end in turn, a Levenberg-Marquardt search (:func:`_lm_root`)
    looks for a zero of the derivative OpenSim writes for the squared distance to the circle.
    That expression doubles the circle term, so its zeros are where the line comes nearest
    the circle of *twice* the radius (to a local minimum or maximum: whichever the search from
    that end reaches). Of the two points found, the one truly nearer the circle is kept (with a
    quadrant, the one on its side, if either is), and c is its projection onto the circle.
    None when a quadrant is set and neither point lies on its side; NaN when the point kept lies
    on the torus's axis (as OpenSim's: a search that starts on the axis never moves).
    """
    found = []
    for a, b in ((p1, p2), (p2, p1)):
        seg = b - a
        n = seg / math.sqrt(float(seg @ seg))
        u = _lm_root(_ring_residual(a, n, radius))
        point = a + u * n
        rho = math.hypot(point[0], point[1])
        dist2 = float(point @ point) + radius * radius - 2.0 * radius * rho
        found.append((point, math.sqrt(max(dist2, 0.0)), rho))
    (a1, d1, rho1), (a2, d2, rho2) = found
    if sign != 0:
        on1, on2 = side(a1[axis]) == sign, side(a2[axis]) == sign
        if not (on1 or on2):
            return None
        first = d1 < d2 if on1 and on2 else on1
    else:
        first = d1 < d2
    point, rho = (a1, rho1) if first else (a2, rho2)
    if rho == 0.0:
        return np.array([math.nan, math.nan, 0.0])
    return np.array([point[0] * radius / rho, point[1] * radius / rho, 0.0])


def _ring_residual(start: np.ndarray, n: np.ndarray, radius: float):
    """u -> OpenSim's residual at start + u n: d/du of |p|² - 4 R sqrt(x² + y²)."""
    c2 = 2.0 * float(start @ n)
    c3 = float(start[0] * n[0] + start[1] * n[1])
    c4 = float(n[0] * n[0] + n[1] * n[1])
    c5 = float(start[0] * start[0] + start[1] * start[1])

    def residual(u: float) -> float:
        rho2 = u * u * c4 + 2.0 * c3 * u + c5
        if rho2 <= 0.0:
            return math.nan  # on the axis: OpenSim divides 0 by 0
        return c2 + 2.0 * u - 2.0 * radius * (2.0 * c4 * u + 2.0 * c3) / math.sqrt(rho2)

    return residual


def _lm_root(fun) -> float:
    """MINPACK's Levenberg-Marquardt (lmdif) for one residual of one unknown, from 0.

    The steps, step bound and stopping tests are lmdif's with OpenSim's settings (ftol = xtol
    = 1e-4, factor 0.2, a forward-difference slope over 1e-5), so the search ends on the same
    zero as OpenSim's when the residual has several.
    """
    x = 0.0
    f = fun(x)
    if math.isnan(f):
        return x  # lmdif never accepts a step from an undefined residual
    fnorm = abs(f)
    par = 0.0
    first = True
    evals = 1
    diag = delta = xnorm = 0.0
    while True:
        jac = (fun(x + LM_FD_STEP) - f) / LM_FD_STEP
        acnorm = abs(jac)
        if first:
            diag = acnorm if acnorm != 0.0 else 1.0
            xnorm = abs(diag * x)
            delta = LM_FACTOR * xnorm
            if abs(delta) <= 1e-4:
                delta = LM_FACTOR
        if fnorm == 0.0 or acnorm == 0.0:
            return x  # the scaled gradient is zero (lmdif's gtol test with gtol = 0)
        diag = max(diag, acnorm)
        r, qtb = -jac, -f  # the 1 × 1 QR factorization of the slope and Q^T f
        while True:
            par, step = _lm_parameter(r, qtb, diag, delta, par)
            p = -step
            x_new = x + p
            pnorm = abs(diag * p)
            if first:
                delta = min(delta, pnorm)
            f_new = fun(x_new)
            evals += 1
            fnorm1 = abs(f_new)
            actred = 1.0 - (fnorm1 / fnorm) ** 2 if 0.1 * fnorm1 < fnorm else -1.0
            temp1 = abs(r * p) / fnorm
            temp2 = math.sqrt(par) * pnorm / fnorm
            prered = temp1 * temp1 + temp2 * temp2 / 0.5
            dirder = -(temp1 * temp1 + temp2 * temp2)
            ratio = actred / prered if prered != 0.0 else 0.0
            if ratio <= 0.25:
                temp = 0.5 if actred >= 0.0 else 0.5 * dirder / (dirder + 0.5 * actred)
                if 0.1 * fnorm1 >= fnorm or temp < 0.1:
                    temp = 0.1
                delta = temp * min(delta, pnorm / 0.1)
                par /= temp
            elif par == 0.0 or ratio >= 0.75:
                delta = pnorm / 0.5
                par *= 0.5
            accepted = ratio >= 1e-4
            if accepted:
                x, f, fnorm = x_new, f_new, fnorm1
                xnorm = abs(diag * x)
                first = False
            small_reduction = abs(actred) <= LM_FTOL and prered <= LM_FTOL and ratio <= 2.0
            if small_reduction or delta <= LM_XTOL * xnorm or evals >= LM_MAX_EVALS:
                return x
            tiny = abs(actred) <= LM_MACHEP and prered <= LM_MACHEP and ratio <= 2.0
            if tiny or delta <= LM_MACHEP * xnorm:
                return x
            if accepted:
                break


def _lm_parameter(r: float, qtb: float, diag: float, delta: float, par: float):
    """lmdif's lmpar in one unknown: the damping ``par`` and the step x (lmdif moves by -x)
    with |diag x| within 10 % of ``delta``, or the Gauss-Newton step when that is shorter."""
    x = qtb / r if r != 0.0 else 0.0
    dxnorm = abs(diag * x)
    fp = dxnorm - delta
    if fp <= 0.1 * delta:
        return 0.0, x
    parl = 0.0
    if r != 0.0:
        temp = abs(diag * math.copysign(1.0, x) / r)
        parl = fp / delta / temp / temp
    gnorm = abs(r * qtb / diag)
    paru = gnorm / delta
    if paru == 0.0:
        paru = LM_DWARF / min(delta, 0.1)
    par = min(max(par, parl), paru)
    if par == 0.0:
        par = gnorm / dxnorm
    for iteration in range(1, 11):
        if par == 0.0:
            par = max(LM_DWARF, 0.001 * paru)
        x, sdiag = _damped_solve(r, qtb, math.sqrt(par) * diag)
        dxnorm = abs(diag * x)
        previous, fp = fp, dxnorm - delta
        if abs(fp) <= 0.1 * delta or (parl == 0.0 and fp <= previous < 0.0) or iteration == 10:
            break
        temp = abs(diag / sdiag)  # |diag (diag x / |diag x|) / sdiag|
        parc = fp / delta / temp / temp
        if fp > 0.0:
            parl = max(parl, par)
        elif fp < 0.0:
            paru = min(paru, par)
        par = max(parl, par + parc)
    return par, x


def _damped_solve(r: float, qtb: float, d: float) -> tuple[float, float]:
    """lmdif's qrsolv in one unknown: x solving [r; d] x = [qtb; 0] by a Givens rotation,
    and the rotated diagonal."""
    if d == 0.0:
        return (qtb / r if r != 0.0 else 0.0), r
    if abs(r) < abs(d):
        cotan = r / d
        sin = 0.5 / math.sqrt(0.25 + 0.25 * cotan * cotan)
        cos = sin * cotan
    else:
        tan = d / r
        cos = 0.5 / math.sqrt(0.25 + 0.25 * tan * tan)
        sin = cos * tan
    s = cos * r + sin * d
    return (cos * qtb / s if s != 0.0 else 0.0), s
