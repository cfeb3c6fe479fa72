"""Millard et al. (2013) force-length curves, built from their parameters as OpenSim 4.6 does.

Millard M, Uchida T, Seth A, Delp SL (2013) "Flexing computational muscle: modeling and
simulation of musculotendon dynamics", J Biomech Eng 135(2):021005. Each curve is a C1 chain
of quintic Bézier corners (:mod:`ergocli.model.bezier`) placed by a few parameters:

* the active force-length curve f_L(l~) (OpenSim ActiveForceLengthCurve): five corners through
  the steep ascending limb, the shallow ascending limb, the plateau at l~ = 1 and the
  descending limb, flat at ``minimum_value`` outside [min, max] active length;
* the passive fibre force-length curve f_PE(l~) (OpenSim FiberForceLengthCurve): a toe corner
  and a rise to 1 at ``1 + strain_at_one_norm_force``, zero below ``1 + strain_at_zero_force``
  and linear (slope ``stiffness_at_one_norm_force``) beyond.

The corner placements and fixed shape constants are those of OpenSim 4.6's
SmoothSegmentedFunctionFactory (the implementation of Millard 2013); tests compare every curve
with OpenSim's own objects.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ergocli.model.bezier import SQRT_EPS, BezierChain, BezierCurves, corner

# OpenSim 4.6 defaults, Millard et al. 2013 (ActiveForceLengthCurve; shape from Gollapudi &
# Lin 2009): min / transition / max active length, shallow ascending slope, minimum value
ACTIVE_DEFAULTS = {
    "min_norm_active_fiber_length": 0.4441,
    "transition_norm_fiber_length": 0.73,
    "max_norm_active_fiber_length": 1.8123,
    "shallow_ascending_slope": 0.8616,
    "minimum_value": 0.1,
}
# OpenSim 4.6 ActiveForceLengthCurve: curviness fixed at 1 (scaled to 0.9); the plateau's
# shoulders are 0.05 l~ wide and the steep limb's mid slope is 1.25 x its mean slope
ACTIVE_CURVINESS = 1.0
ACTIVE_SHOULDER = 0.05
ACTIVE_STEEP_SLOPE_GAIN = 1.25
# OpenSim 4.6 defaults, Millard et al. 2013 (FiberForceLengthCurve): strains at zero and at one
# normalised force; when the optional properties are all omitted, stiffness 0.2 at low force,
# 2 / (e1 - e0) at one normalised force and curviness 0.75
PASSIVE_DEFAULTS = {"strain_at_zero_force": 0.0, "strain_at_one_norm_force": 0.7}
PASSIVE_LOW_STIFFNESS = 0.2
PASSIVE_ISO_STIFFNESS_GAIN = 2.0
PASSIVE_CURVINESS = 0.75
# OpenSim 4.6 FiberForceLengthCurve: the toe ends 0.1 / k_iso (or 0.1 of the span) past e0
PASSIVE_TOE = 0.1


def _scale_curviness(c: float) -> float:
    """OpenSim's map of a user curviness in [0, 1] to the corner fraction 0.1 + 0.8 c."""
    return 0.1 + 0.8 * c


@lru_cache(maxsize=256)
def active_chain(
    min_length: float = 0.4441,
    transition_length: float = 0.73,
    max_length: float = 1.8123,
    shallow_slope: float = 0.8616,
    minimum_value: float = 0.1,
) -> BezierChain:
    """The five-corner active force-length curve f_L(l~) (OpenSim createFiberActiveForceLength
    Curve with l~_opt = 1).

    Args:
        min_length: Normalised fibre length where the steep ascending limb starts [-].
        transition_length: Where the steep limb meets the shallow ascending limb [-].
        max_length: Where the descending limb ends [-].
        shallow_slope: Slope of the shallow ascending limb [1/l~].
        minimum_value: f_L at and beyond both ends [-].

    Raises:
        ValueError: parameters OpenSim would refuse (with the bound that fails).
    """
    x0, x1, x2, x3, ylow, slope = (
        min_length, transition_length, 1.0, max_length, minimum_value, shallow_slope,
    )  # fmt: skip
    if not (x0 >= 0 and x1 > x0 + SQRT_EPS and x2 > x1 + SQRT_EPS and x3 > x2 + SQRT_EPS):
        raise ValueError(
            "need 0 <= min_norm_active_fiber_length < transition_norm_fiber_length < 1 < "
            f"max_norm_active_fiber_length, got {x0:g}, {x1:g}, {x3:g}"
        )
    if not 0 <= ylow < 1:
        raise ValueError(f"minimum_value must lie in [0, 1), got {ylow:g}")
    bound = (1 - ylow) / (x2 - x1)
    if not 0 <= slope < bound:
        raise ValueError(f"shallow_ascending_slope must lie in [0, {bound:.6g}), got {slope:g}")
    c = _scale_curviness(ACTIVE_CURVINESS)
    dx = ACTIVE_SHOULDER * x2
    xs = x2 - dx  # start of the plateau's left shoulder
    y1 = 1 - slope * (xs - x1)
    x01, y01, s01 = x0 + 0.5 * (x1 - x0), 0.5 * y1, ACTIVE_STEEP_SLOPE_GAIN * y1 / (x1 - x0)
    x1s, y1s = x1 + 0.5 * (xs - x1), y1 + 0.5 * (1 - y1)
    x23 = (x2 + dx) + 0.5 * (x3 - (x2 + dx))
    s23 = -1.0 / ((x3 - dx) - (x2 + dx))
    knots = [(x0, ylow, 0.0), (x01, y01, s01), (x1s, y1s, slope), (x2, 1.0, 0.0),
             (x23, 0.5, s23), (x3, ylow, 0.0)]  # fmt: skip
    return _chain(knots, c, 0.0, 0.0)


@lru_cache(maxsize=256)
def passive_chain(
    strain_at_zero_force: float = 0.0,
    strain_at_one_norm_force: float = 0.7,
    stiffness_at_low_force: float | None = None,
    stiffness_at_one_norm_force: float | None = None,
    curviness: float | None = None,
) -> BezierChain:
    """The two-corner passive fibre force-length curve f_PE(l~) (OpenSim createFiberForce
    LengthCurve); the three optional parameters are given all together or not at all.

    Args:
        strain_at_zero_force: e0, fibre strain where the force starts [-].
        strain_at_one_norm_force: e1, fibre strain at one normalised force [-].
        stiffness_at_low_force: Slope at the end of the toe [1/l~].
        stiffness_at_one_norm_force: Slope at e1 and beyond [1/l~].
        curviness: Corner curviness in [0, 1].

    Raises:
        ValueError: parameters OpenSim would refuse.
    """
    e0, e1 = strain_at_zero_force, strain_at_one_norm_force
    optional = (stiffness_at_low_force, stiffness_at_one_norm_force, curviness)
    if e1 <= e0:
        raise ValueError(f"strain_at_one_norm_force ({e1:g}) must exceed strain_at_zero_force "
                         f"({e0:g})")  # fmt: skip
    if all(v is None for v in optional):
        k_low, k_iso = PASSIVE_LOW_STIFFNESS, PASSIVE_ISO_STIFFNESS_GAIN / (e1 - e0)
        curv = PASSIVE_CURVINESS
    elif any(v is None for v in optional):
        raise ValueError(
            "stiffness_at_low_force, stiffness_at_one_norm_force and curviness are given all "
            "together or not at all (as OpenSim requires)"
        )
    else:
        k_low, k_iso, curv = optional
    if not k_iso > 1 / (e1 - e0):
        raise ValueError(f"stiffness_at_one_norm_force must exceed {1 / (e1 - e0):.6g}, "
                         f"got {k_iso:g}")  # fmt: skip
    if not 0 < k_low < 1 / (e1 - e0):
        raise ValueError(f"stiffness_at_low_force must lie in (0, {1 / (e1 - e0):.6g}), "
                         f"got {k_low:g}")  # fmt: skip
    if not 0 <= curv <= 1:
        raise ValueError(f"curviness must lie in [0, 1], got {curv:g}")
    x_zero, x_iso = 1 + e0, 1 + e1
    dx = min(PASSIVE_TOE / k_iso, PASSIVE_TOE * (x_iso - x_zero))
    x_low = x_zero + dx
    y_low = k_low * (x_low - (x_zero + 0.5 * dx))  # the toe's line meets y = 0 half-way
    knots = [(x_zero, 0.0, 0.0), (x_low, y_low, k_low), (x_iso, 1.0, k_iso)]
    return _chain(knots, _scale_curviness(curv), 0.0, k_iso)


def _chain(knots, c: float, slope_lo: float, slope_hi: float) -> BezierChain:
    pts = [corner(*a, *b, c) for a, b in zip(knots[:-1], knots[1:], strict=True)]
    return BezierChain(
        px=np.array([p[0] for p in pts]), py=np.array([p[1] for p in pts]),
        slope_lo=slope_lo, slope_hi=slope_hi,
    )  # fmt: skip


def active_curves(specs: list) -> BezierCurves:
    """The active curves of ``MillardActiveCurve`` specs, evaluated together."""
    return BezierCurves(tuple(active_chain(*spec_active_parameters(s)) for s in specs))


def passive_curves(specs: list) -> BezierCurves:
    """The passive curves of ``MillardPassiveCurve`` specs, evaluated together."""
    return BezierCurves(tuple(passive_chain(*spec_passive_parameters(s)) for s in specs))


def spec_active_parameters(spec) -> tuple[float, ...]:
    """The five parameters of a ``MillardActiveCurve``, in :func:`active_chain` order."""
    return tuple(float(getattr(spec, k)) for k in ACTIVE_DEFAULTS)


def spec_passive_parameters(spec) -> tuple[float | None, ...]:
    """The five parameters of a ``MillardPassiveCurve``, in :func:`passive_chain` order."""
    return (
        spec.strain_at_zero_force, spec.strain_at_one_norm_force, spec.stiffness_at_low_force,
        spec.stiffness_at_one_norm_force, spec.curviness,
    )  # fmt: skip
