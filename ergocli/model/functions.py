"""Functions of one coordinate (value and slope): joint transform axes, moving path points.

The model format writes them as ``{type: linear, slope: 1, intercept: 0}``, ``{type: constant,
value: 0.1}``, ``{type: polynomial, coefficients: [c_n, ..., c_1, c_0]}`` (highest degree
first), ``{type: spline, kind: simm|natural|linear, x: [...], y: [...]}`` or ``{type:
multiplier, scale: s, function: {...}}``. Abscissae are in the coordinate's SI unit (rad or m),
values in the SI unit of what they drive. They mirror OpenSim's Constant, LinearFunction,
PolynomialFunction, SimmSpline, NaturalCubicSpline, PiecewiseLinearFunction and
MultiplierFunction, and evaluate the same way (tests compare with OpenSim's own objects).
"""

from __future__ import annotations

from functools import cached_property
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from ergocli.schema import Strict


class ConstantFunction(Strict):
    """f(x) = value."""

    type: Literal["constant"] = "constant"
    value: float

    def value_slope(self, x: float) -> tuple[float, float]:
        """(f(x), f'(x))."""
        return self.value, 0.0

    def is_linear(self) -> bool:
        """True for constant and linear functions (exact as Pinocchio mimic joints)."""
        return True

    def linear_coefficients(self) -> tuple[float, float]:
        """(slope, intercept) of a linear function."""
        return 0.0, self.value


class LinearFunction(Strict):
    """f(x) = slope · x + intercept."""

    type: Literal["linear"] = "linear"
    slope: float = 1.0
    intercept: float = 0.0

    def value_slope(self, x: float) -> tuple[float, float]:
        """(f(x), f'(x))."""
        return self.slope * x + self.intercept, self.slope

    def is_linear(self) -> bool:
        """True for constant and linear functions."""
        return True

    def linear_coefficients(self) -> tuple[float, float]:
        """(slope, intercept)."""
        return self.slope, self.intercept


class PolynomialFunction(Strict):
    """f(x) = c_0 x^n + c_1 x^(n-1) + ... + c_n (coefficients highest degree first)."""

    type: Literal["polynomial"] = "polynomial"
    coefficients: list[float] = Field(min_length=1)

    def value_slope(self, x: float) -> tuple[float, float]:
        """(f(x), f'(x))."""
        c = np.asarray(self.coefficients)
        return float(np.polyval(c, x)), float(np.polyval(np.polyder(c), x)) if c.size > 1 else 0.0

    def is_linear(self) -> bool:
        """True when the degree is at most one."""
        return all(c == 0.0 for c in self.coefficients[:-2])

    def linear_coefficients(self) -> tuple[float, float]:
        """(slope, intercept) of a polynomial of degree ≤ 1."""
        c = [0.0, 0.0, *self.coefficients][-2:]
        return c[0], c[1]


class SplineFunction(Strict):
    """An interpolating curve through (x, y): ``simm`` (OpenSim's SimmSpline: cubic with the
    end conditions of Forsythe, Malcolm & Moler 1977, "Computer Methods for Mathematical
    Computations", §4.4; OpenSim's NaturalCubicSpline uses the same end conditions and is read
    as ``simm``), ``natural`` (zero end curvature) or ``linear``. Outside [x_0, x_n]
    it continues along the end tangent, as OpenSim's splines do."""

    type: Literal["spline"] = "spline"
    kind: Literal["simm", "natural", "linear"] = "simm"
    x: list[float] = Field(min_length=2)
    y: list[float] = Field(min_length=2)

    @model_validator(mode="after")
    def _check(self):
        if len(self.x) != len(self.y):
            raise ValueError(f"x has {len(self.x)} values but y has {len(self.y)}")
        if any(b <= a for a, b in zip(self.x, self.x[1:], strict=False)):
            raise ValueError("spline abscissae x must increase strictly")
        return self

    @cached_property
    def _coefficients(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        x, y = np.asarray(self.x), np.asarray(self.y)
        if self.kind == "linear" or len(x) == 2:
            b = np.diff(y) / np.diff(x)
            b = np.append(b, b[-1])
            return x, y, b, np.zeros((2, len(x)))
        sigma = _spline_second_derivatives(x, y, self.kind)
        h = np.diff(x)
        # slope at each knot of the cubic s_i(t) = y_i + b_i t + sigma_i t² + d_i t³
        b = np.empty(len(x))
        b[:-1] = np.diff(y) / h - h * (sigma[1:] + 2.0 * sigma[:-1])
        b[-1] = (y[-1] - y[-2]) / h[-1] + h[-1] * (sigma[-2] + 2.0 * sigma[-1])
        d = np.append(np.diff(sigma) / h, 0.0)
        return x, y, b, np.vstack((3.0 * sigma, d))

    def value_slope(self, x: float) -> tuple[float, float]:
        """(f(x), f'(x))."""
        xs, ys, b, cd = self._coefficients
        if x <= xs[0]:
            return float(ys[0] + b[0] * (x - xs[0])), float(b[0])
        if x >= xs[-1]:
            return float(ys[-1] + b[-1] * (x - xs[-1])), float(b[-1])
        i = int(np.searchsorted(xs, x, side="right")) - 1
        t = x - xs[i]
        c, d = cd[0, i], cd[1, i]
        return float(ys[i] + t * (b[i] + t * (c + t * d))), float(b[i] + t * (2 * c + 3 * t * d))

    def is_linear(self) -> bool:
        """A spline is only treated as linear when it has two knots."""
        return len(self.x) == 2

    def linear_coefficients(self) -> tuple[float, float]:
        """(slope, intercept) of a two-knot spline."""
        slope = (self.y[1] - self.y[0]) / (self.x[1] - self.x[0])
        return slope, self.y[0] - slope * self.x[0]


def _spline_second_derivatives(x: np.ndarray, y: np.ndarray, kind: str) -> np.ndarray:
    """sigma_i = s''(x_i) / 6 at each knot, from the tridiagonal continuity equations."""
    n = len(x)
    h = np.diff(x)
    slopes = np.diff(y) / h
    A = np.zeros((n, n))
    rhs = np.zeros(n)
    for i in range(1, n - 1):
        A[i, i - 1], A[i, i], A[i, i + 1] = h[i - 1], 2.0 * (h[i - 1] + h[i]), h[i]
        rhs[i] = slopes[i] - slopes[i - 1]
    if kind == "natural":
        A[0, 0] = A[-1, -1] = 1.0
    else:
        # FMM: third derivative at each end equals that of the cubic through the 4 end knots
        # (for 3 knots: zero third derivative, i.e. parabolic ends)
        A[0, 0], A[0, 1] = -h[0], h[0]
        A[-1, -2], A[-1, -1] = h[-1], -h[-1]
        if n > 3:
            dd3_start = (slopes[2] - slopes[1]) / (x[3] - x[1]) - (slopes[1] - slopes[0]) / (
                x[2] - x[0]
            )
            dd3_end = (slopes[-1] - slopes[-2]) / (x[-1] - x[-3]) - (slopes[-2] - slopes[-3]) / (
                x[-2] - x[-4]
            )
            rhs[0] = dd3_start * h[0] ** 2 / (x[3] - x[0])
            rhs[-1] = -dd3_end * h[-1] ** 2 / (x[-1] - x[-4])
    return np.linalg.solve(A, rhs)


class MultiplierFunction(Strict):
    """f(x) = scale · g(x) (OpenSim's MultiplierFunction, written by its model scaling)."""

    type: Literal["multiplier"] = "multiplier"
    scale: float
    function: Function

    def value_slope(self, x: float) -> tuple[float, float]:
        """(f(x), f'(x))."""
        v, s = self.function.value_slope(x)
        return self.scale * v, self.scale * s

    def is_linear(self) -> bool:
        """True when the wrapped function is linear."""
        return self.function.is_linear()

    def linear_coefficients(self) -> tuple[float, float]:
        """(slope, intercept)."""
        a, b = self.function.linear_coefficients()
        return self.scale * a, self.scale * b


Function = Annotated[
    ConstantFunction | LinearFunction | PolynomialFunction | SplineFunction | MultiplierFunction,
    Field(discriminator="type"),
]
# MultiplierFunction's ``function: Function`` is resolved when its validator is first built
# (schema classes defer their build, see ergocli.schema.Strict): no eager model_rebuild here.


class MultivariatePolynomialFunction(Strict):
    """f(x_1..x_d) = sum_k c_k prod_i x_i^(e_ki) over every exponent tuple e_k with
    sum e_k ≤ ``order``, listed in ascending lexicographic order of (e_1, ..., e_d) (OpenSim
    4.x's MultivariatePolynomialFunction: "ascending powers starting from the last independent
    component"; the order checked against OpenSim 4.6's own evaluation in
    tests/test_osim_constraints.py). It drives a coupling of several coordinates."""

    type: Literal["multivariate_polynomial"] = "multivariate_polynomial"
    dimension: int = Field(ge=1)
    order: int = Field(ge=0)
    coefficients: list[float]

    @model_validator(mode="after")
    def _count(self):
        n = len(self.exponents)
        if len(self.coefficients) != n:
            raise ValueError(
                f"a polynomial of dimension {self.dimension} and order {self.order} has {n} "
                f"coefficients, {len(self.coefficients)} given"
            )
        return self

    @cached_property
    def exponents(self) -> np.ndarray:
        """(n_terms, dimension) exponent of each variable in each term."""
        import itertools

        terms = [e for e in itertools.product(range(self.order + 1), repeat=self.dimension)
                 if sum(e) <= self.order]  # fmt: skip
        return np.array(terms, dtype=int).reshape(-1, self.dimension)

    def value_gradient(self, x) -> tuple[float, np.ndarray]:
        """(f(x), grad f(x)) at the point x (dimension,)."""
        x = np.asarray(x, dtype=float)
        e = self.exponents
        c = np.asarray(self.coefficients)
        powers = x[None, :] ** e  # (n, d)
        value = float(c @ np.prod(powers, axis=1))
        grad = np.zeros(self.dimension)
        for i in range(self.dimension):
            d = e.copy()
            d[:, i] = np.maximum(e[:, i] - 1, 0)
            grad[i] = float(c @ (e[:, i] * np.prod(x[None, :] ** d, axis=1)))
        return value, grad


class EllipsoidPointFunction:
    """One component of the point of an ellipsoid of radii r at longitude a and latitude e:
    (r_x sin a cos e, r_y sin e, r_z cos a cos e)[component] (a ScapulothoracicJoint's glide;
    internal to the skeleton, not a model-file function)."""

    def __init__(self, component: int, radius: float) -> None:
        self.component, self.radius = component, float(radius)

    def value_gradient(self, x) -> tuple[float, np.ndarray]:
        """(value [m], d value / d(a, e))."""
        a, e = float(x[0]), float(x[1])
        r, sa, ca, se, ce = self.radius, np.sin(a), np.cos(a), np.sin(e), np.cos(e)
        if self.component == 0:
            return r * sa * ce, np.array([r * ca * ce, -r * sa * se])
        if self.component == 1:
            return r * se, np.array([0.0, r * ce])
        return r * ca * ce, np.array([-r * sa * ce, -r * ca * se])


CouplingFunction = Annotated[
    ConstantFunction
    | LinearFunction
    | PolynomialFunction
    | SplineFunction
    | MultiplierFunction
    | MultivariatePolynomialFunction,
    Field(discriminator="type"),
]
