"""Millard (2013) Bézier curves without OpenSim: exact on the curve, C1 at the segment joins,
monotone where the physiology says so, and the same through the fast and the safe solver."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ergocli.model import bezier, millard
from ergocli.model.spec import MillardActiveCurve, MillardPassiveCurve

# (min, transition, max active length, shallow slope, minimum value): OpenSim 4.6 defaults,
# Rajagopal et al. (2016, IEEE TBME 63(10):2068-2079) model file's, and a narrow test shape
ACTIVE = [(0.4441, 0.73, 1.8123, 0.8616, 0.1), (0.25, 0.77, 1.9, 0.75, 0.0),
          (0.6, 0.85, 1.35, 0.5, 0.05)]  # fmt: skip
# (e0, e1, k_low, k_iso, curviness): OpenSim defaults, then explicit test shapes
PASSIVE = [(0.0, 0.7, None, None, None), (0.1, 0.5, 0.3, 4.0, 0.2), (-0.05, 0.9, 0.9, 1.5, 1.0)]


def _chains():
    return [millard.active_chain(*p) for p in ACTIVE] + [millard.passive_chain(*p) for p in PASSIVE]


def _bernstein(p: np.ndarray, u: np.ndarray) -> np.ndarray:
    return sum(math.comb(5, i) * (1 - u) ** (5 - i) * u**i * p[..., i, None] for i in range(6))


@pytest.mark.parametrize("chain", _chains())
def test_points_on_the_curve_are_reproduced(chain):
    """(x(u), y(u)) from the Bernstein form: y(x) must give y back (the root solve is exact)."""
    u = np.random.default_rng(0).uniform(0, 1, 400)
    xs, ys = _bernstein(chain.px, u).ravel(), _bernstein(chain.py, u).ravel()
    got = bezier.BezierCurves((chain,))(xs[:, None])[:, 0]
    np.testing.assert_allclose(got, ys, rtol=0, atol=1e-13)


@pytest.mark.parametrize("chain", _chains())
def test_c1_at_joins_and_slope_matches_finite_differences(chain):
    curves = bezier.BezierCurves((chain,))
    joins = chain.px[1:, 0]
    h = 1e-7  # [l~] one-sided offset; value jumps would show as >> h·slope
    for x in joins:
        left, right = curves(np.array([[x - h], [x + h]]))[:, 0]
        assert abs(right - left) < 10 * h
        s = curves.slope(np.array([[x - h], [x + h]]))[:, 0]
        assert s[0] == pytest.approx(s[1], abs=1e-5)
    x = np.linspace(*chain.domain, 301)[1:-1, None]
    fd = (curves(x + 1e-6) - curves(x - 1e-6)) / 2e-6
    np.testing.assert_allclose(curves.slope(x), fd, rtol=0, atol=1e-6)


@pytest.mark.parametrize("params", ACTIVE)
def test_active_curve_rises_to_one_then_falls(params):
    x0, _, x3, _, ylow = params
    curves = bezier.BezierCurves((millard.active_chain(*params),))
    up, down = np.linspace(x0, 1.0, 500), np.linspace(1.0, x3, 500)
    assert np.all(np.diff(curves(up[:, None])[:, 0]) >= -1e-15)
    assert np.all(np.diff(curves(down[:, None])[:, 0]) <= 1e-15)
    assert curves(np.array([[1.0]]))[0, 0] == pytest.approx(1.0, abs=1e-14)
    outside = curves(np.array([[0.0], [x0 - 0.01], [x3 + 0.01], [3.0]]))[:, 0]
    np.testing.assert_allclose(outside, ylow, rtol=0, atol=1e-15)  # flat at the floor


@pytest.mark.parametrize("params", PASSIVE)
def test_passive_curve_rises_and_extrapolates_linearly(params):
    chain = millard.passive_chain(*params)
    curves = bezier.BezierCurves((chain,))
    e0, e1 = params[:2]
    x = np.linspace(0.5, 2.5, 2001)[:, None]
    y = curves(x)[:, 0]
    assert np.all(np.diff(y) >= 0)
    assert np.all(y[x[:, 0] <= 1 + e0] == 0)
    assert curves(np.array([[1 + e1]]))[0, 0] == pytest.approx(1.0, abs=1e-14)
    k_iso = chain.slope_hi  # beyond e1: 1 + k_iso (l~ - 1 - e1)
    np.testing.assert_allclose(curves(np.array([[1 + e1 + 0.3]])), 1 + 0.3 * k_iso, atol=1e-14)
    if params[2] is None:  # OpenSim 4.6 defaults, Millard et al. 2013: k_iso = 2 / (e1 - e0)
        assert k_iso == pytest.approx(2 / (e1 - e0))


def test_batches_and_the_safe_solver_agree_with_the_fast_path(monkeypatch):
    chains = tuple(_chains())
    curves = bezier.BezierCurves(chains)
    x = np.random.default_rng(1).uniform(0.0, 2.5, (64, len(chains)))
    fast = curves(x)
    for j, c in enumerate(chains):  # one column at a time = all together
        np.testing.assert_array_equal(bezier.BezierCurves((c,))(x[:, j : j + 1])[:, 0], fast[:, j])
    monkeypatch.setattr(bezier, "STEP_TOL", 0.0)  # every point through Newton-bisection
    np.testing.assert_allclose(curves(x), fast, rtol=0, atol=1e-12)
    assert np.isnan(curves(np.full((1, len(chains)), np.nan))).all()


def test_specs_refuse_curves_opensim_refuses():
    with pytest.raises(ValueError, match="all together or not at all"):
        MillardPassiveCurve(stiffness_at_one_norm_force=3.0)
    with pytest.raises(ValueError, match="stiffness_at_one_norm_force must exceed"):
        MillardPassiveCurve(stiffness_at_low_force=0.2, stiffness_at_one_norm_force=1.0,
                            curviness=0.5)  # fmt: skip
    with pytest.raises(ValueError, match="shallow_ascending_slope"):
        MillardActiveCurve(shallow_ascending_slope=5.0)
    with pytest.raises(ValueError, match="transition_norm_fiber_length"):
        MillardActiveCurve(transition_norm_fiber_length=0.3)
