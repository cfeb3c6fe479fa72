"""Hill-type muscle curves (normalised), after Thelen (2003).

Source: Thelen DG (2003) "Adjustment of muscle mechanics model parameters to simulate dynamic
contractions in older adults", J Biomech Eng 125(1):70-77, Eqs. (2)-(4) and (6), with the
young-adult parameters given there. These are also OpenSim's Thelen2003Muscle defaults.

All functions take normalised fibre length l~ = l_m / l_opt (or normalised velocity
v~ = v_m / (v_max · l_opt), shortening negative) and return force / Fmax. They accept scalars or
numpy arrays.
"""

from __future__ import annotations

import numpy as np

from ergocli.model import millard

# Thelen 2003, Eq. (3): Gaussian active force-length, shape factor gamma = 0.45 (young adults)
ACTIVE_SHAPE = 0.45
# Thelen 2003, Eq. (2): exponential passive curve, young adults: k_PE = 5, strain at Fmax eps0 = 0.6
PASSIVE_SHAPE = 5.0
PASSIVE_STRAIN_AT_FMAX = 0.6
# Thelen 2003, Eq. (6): force-velocity shape A_f = 0.25, max eccentric force F_len = 1.4
FV_SHAPE = 0.25
FV_MAX_ECCENTRIC = 1.4


def active_force_length(l_norm, shape: float = ACTIVE_SHAPE):
    """Active force-length factor f_L = exp(-(l~ - 1)² / gamma) (Thelen 2003, Eq. 3).

    Args:
        l_norm: Normalised fibre length l_m / l_opt [-].
        shape: gamma [-].

    Returns:
        f_L in (0, 1], equal to 1 at the optimal length.
    """
    x = np.asarray(l_norm, dtype=float)
    return np.exp(-((x - 1.0) ** 2) / shape)


def passive_force_length(
    l_norm, shape: float = PASSIVE_SHAPE, strain_at_fmax: float = PASSIVE_STRAIN_AT_FMAX
):
    """Passive force-length f_PE (Thelen 2003, Eq. 2), zero at and below the optimal length.

    f_PE = (exp(k_PE (l~ - 1) / eps0) - 1) / (exp(k_PE) - 1) for l~ > 1; reaches 1 (= Fmax) at
    l~ = 1 + eps0.
    """
    x = np.asarray(l_norm, dtype=float)
    stretched = np.maximum(x - 1.0, 0.0)
    return np.expm1(shape * stretched / strain_at_fmax) / np.expm1(shape)


def degroote_passive_force_length(l_norm, shape, strain_at_fmax, min_norm_length):
    """De Groote et al. (2016) passive f_PE through zero at ``min_norm_length`` (OpenSim 4.6's
    DeGrooteFregly2016Muscle form; see ``spec.DeGrootePassiveCurve``)."""
    x = np.asarray(l_norm, dtype=float)
    offset = np.exp(shape * (np.asarray(min_norm_length) - 1.0) / strain_at_fmax)
    return (np.exp(shape * (x - 1.0) / strain_at_fmax) - offset) / (np.exp(shape) - offset)


def force_velocity(v_norm, shape: float = FV_SHAPE, max_eccentric: float = FV_MAX_ECCENTRIC):
    """Force-velocity factor f_V for a fully active fibre (Thelen 2003, Eq. 6 inverted).

    Args:
        v_norm: Fibre velocity / (v_max · l_opt) [-]; shortening is negative, in [-1, inf).

    Returns:
        f_V: 0 at v~ = -1 (maximal shortening), 1 isometric, rising towards ``max_eccentric``
        when lengthening (Thelen's hyperbola, continuous at v~ = 0).
    """
    v = np.asarray(v_norm, dtype=float)
    shortening = np.minimum(v, 0.0)
    conc = (1.0 + shortening) / (1.0 - shortening / shape)
    # lengthening (a = 1): v = (f - 1)(F_len - 1) / ((2 + 2/A)(F_len - f)), solved for f
    k = 2.0 + 2.0 / shape
    d = max_eccentric - 1.0
    ecc = (d + k * max_eccentric * v) / (d + k * np.maximum(v, 0.0))
    return np.where(v < 0, np.maximum(conc, 0.0), ecc)


def fiber_state(
    length_mt, optimal_fiber_length, tendon_slack_length, pennation_at_optimal
) -> tuple[np.ndarray, np.ndarray]:
    """Fibre length and pennation cosine for a rigid tendon (constant-thickness fibre).

    With a rigid tendon, the fibre spans L_mt - l_ts along the line of action, and its height
    l_opt·sin(phi0) is constant (Zajac 1989, Crit Rev Biomed Eng 17:359-411, Fig. 4), so
    l_m = sqrt((L_mt - l_ts)² + (l_opt sin phi0)²) and cos(phi) = (L_mt - l_ts) / l_m.

    Returns:
        (normalised fibre length l_m / l_opt, cos(phi)), both arrays.
    """
    along = np.maximum(np.asarray(length_mt, dtype=float) - tendon_slack_length, 1e-6)
    height = optimal_fiber_length * np.sin(pennation_at_optimal)
    l_m = np.hypot(along, height)
    return l_m / optimal_fiber_length, along / l_m


# De Groote F, Kinney AL, Rao AV, Fregly BJ (2016) "Evaluation of direct collocation optimal
# control problem formulations for solving the muscle redundancy problem", Ann Biomed Eng
# 44(10):2922-2936, Appendix, Eq. (A2): three Gaussians (b1, b2, b3, b4) per row. b11 is the
# value OpenSim 4.6's DeGrooteFregly2016Muscle uses (0.8150671134243542, from the authors' code at
# simtk.org/projects/optcntrlmuscle, adjusted so that f_L(1) = 1; the supplement's 0.814483 gives
# 0.99942): imported models then give OpenSim's forces.
DEGROOTE_ACTIVE = np.array(
    [
        [0.8150671134243542, 1.05503342897057, 0.162384573599574, 0.0633034484654646],
        [0.433004984392647, 0.716775413397760, -0.0299471169706956, 0.200356847296188],
        [0.1, 1.0, 0.353553390593274, 0.0],
    ]
)


def degroote_active_force_length(l_norm, width_scale=1.0):
    """De Groote et al. (2016) active force-length f_L(l~), widths scaled about l~ = 1."""
    x = 1.0 + (np.asarray(l_norm, dtype=float) - 1.0) / width_scale
    out = np.zeros_like(x)
    for b1, b2, b3, b4 in DEGROOTE_ACTIVE:
        out = out + b1 * np.exp(-0.5 * (x - b2) ** 2 / (b3 + b4 * x) ** 2)
    return out


class CurveSet:
    """The force-length curves of every segment, evaluated as few array operations as possible.

    Segments with the default curves (Thelen's Gaussian and exponential) share one vectorised
    evaluation with per-segment shapes, as do the Bézier curves of Millard 2012 muscles
    (:mod:`ergocli.model.millard`); tabulated curves (OpenSim RigidTendonMuscle and the
    deprecated muscles) are evaluated per segment.

    Args:
        active: Each segment's active curve spec (``model.spec.ActiveCurve``).
        passive: Each segment's passive curve spec.
    """

    def __init__(self, active: list, passive: list) -> None:
        self._active = _group(active, "gaussian", lambda c: c.shape, ACTIVE_SHAPE)
        self._degroote = _group(active, "degroote", lambda c: c.width_scale, 1.0)
        self._passive = _group(
            passive, "exponential", lambda c: (c.shape, c.strain_at_fmax),
            (PASSIVE_SHAPE, PASSIVE_STRAIN_AT_FMAX),
        )  # fmt: skip
        self._passive_degroote = _group(
            passive, "degroote", lambda c: (c.shape, c.strain_at_fmax, c.min_norm_length),
            (4.0, 0.6, 0.2),
        )  # fmt: skip
        self._active_millard = _bezier(active, millard.active_curves)
        self._passive_millard = _bezier(passive, millard.passive_curves)
        self._active_other = [(i, c) for i, c in enumerate(active) if c.type == "curve"]
        self._passive_curve = [(i, c) for i, c in enumerate(passive) if c.type == "curve"]
        self._passive_none = [i for i, c in enumerate(passive) if c.type == "none"]
        self.n = len(active)

    def active(self, l_norm: np.ndarray) -> np.ndarray:
        """f_L per segment; ``l_norm`` is (n_seg,) or (F, n_seg)."""
        idx, curves = self._active_millard
        if self.n and len(idx) == self.n:  # all Millard (Rajagopal 2015): one evaluation
            return curves(l_norm)
        idx, shape = self._active
        out = np.empty_like(l_norm)
        out[..., idx] = active_force_length(l_norm[..., idx], shape)
        idx, width = self._degroote
        if len(idx):
            out[..., idx] = degroote_active_force_length(l_norm[..., idx], width)
        idx, curves = self._active_millard
        if len(idx):
            out[..., idx] = curves(l_norm[..., idx])
        for i, c in self._active_other:
            out[..., i] = _evaluate_curve(c, l_norm[..., i])
        return out

    def passive(self, l_norm: np.ndarray) -> np.ndarray:
        """f_PE per segment; ``l_norm`` is (n_seg,) or (F, n_seg)."""
        idx, curves = self._passive_millard
        if self.n and len(idx) == self.n:
            return curves(l_norm)
        idx, (shape, strain) = self._passive
        out = np.zeros_like(l_norm)
        out[..., idx] = passive_force_length(l_norm[..., idx], shape, strain)
        idx, params = self._passive_degroote
        if len(idx):
            out[..., idx] = degroote_passive_force_length(l_norm[..., idx], *params)
        idx, curves = self._passive_millard
        if len(idx):
            out[..., idx] = curves(l_norm[..., idx])
        for i, c in self._passive_curve:
            out[..., i] = _evaluate_curve(c, l_norm[..., i])
        return out


def _group(curves: list, kind: str, params, default) -> tuple[np.ndarray, object]:
    idx = np.array([i for i, c in enumerate(curves) if c.type == kind], dtype=np.intp)
    values = [params(curves[i]) for i in idx]
    if not values:
        return idx, default
    arr = np.array(values, dtype=float)
    return idx, tuple(arr.T) if arr.ndim == 2 else arr


def _bezier(curves: list, build) -> tuple[np.ndarray, object]:
    idx = np.array([i for i, c in enumerate(curves) if c.type == "millard"], dtype=np.intp)
    return idx, build([curves[i] for i in idx]) if len(idx) else None


def _evaluate_curve(curve, x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    flat = [curve.function.value_slope(float(v))[0] for v in x.ravel()]
    return np.reshape(flat, x.shape)
