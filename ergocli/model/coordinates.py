"""From the posture's coordinates to Pinocchio's configuration, and back for generalized forces.

Most models map one to one: each coordinate is one 1-DOF Pinocchio joint, and Pinocchio's
Jacobian columns and torques are per coordinate. Three things break that, and this module
handles them with one exact rule (the chain rule):

* a joint axis driven by a non-linear function of a coordinate (OpenSim's spline-driven
  CustomJoint axes, e.g. the knee's rolling translation): the axis is a hidden Pinocchio joint
  set to f(coordinate) at each posture;
* a coordinate that follows others (``couplings``, OpenSim's CoordinateCouplerConstraint, of
  one coordinate or several): it has its Pinocchio joints but is not a coordinate of the
  posture (its rate is the function's slope, or gradient, times the independents' rates);
* a joint whose speeds are the angular velocity (``speeds: angular-velocity``, OpenSim's
  BallJoint and FreeJoint): the posture's coordinates are still its three angles, but moment
  arms and torques are per component of the angular velocity.

With u the posture's speeds (coordinate rates, or angular velocity where asked), the rates of
every Pinocchio coordinate are qdot_pin = S(q) u. A force doing work through Pinocchio's
coordinates as tau_pin does tau = S(q)^T tau_pin through u: moment arms, gravity and load
torques are all mapped this way, so the static balance is exact in u. Where u is the coordinate
rate (no angular-velocity joint) a moment arm equals -dL/dq, the total derivative.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ergocli.model.functions import ConstantFunction, Function, LinearFunction


@dataclass(frozen=True)
class FrameCoordinates:
    """The coordinate map evaluated at F postures.

    Attributes:
        values: Every model coordinate (dependent ones included), (F, n_all) [rad or m].
        pin_q: Pinocchio configurations, (F, nq).
        rates: d(values)/du, (F, n_all, n), or None when it is the identity.
        speed_map: S = d(pin_q)/du, (F, nv, n), or None when it is the identity.
    """

    values: np.ndarray
    pin_q: np.ndarray
    rates: np.ndarray | None
    speed_map: np.ndarray | None


@dataclass(frozen=True)
class AngularJoint:
    """A joint whose three rotations are measured by the angular velocity.

    Attributes:
        coordinates: Indices (into all coordinates) of its rotations, in chain order.
        axes: Their unit axes, each in the frame rotated by the previous ones, (3, 3).
    """

    coordinates: tuple[int, int, int]
    axes: np.ndarray
    speed_axes: np.ndarray | None = None  # rows: u_k = row_k · w (default: w's x, y, z)


class CoordinateMap:
    """The map from the posture's coordinates to Pinocchio's configuration.

    Args:
        all_names: Every coordinate of the model, dependent ones included.
        independent: Indices into ``all_names`` of the posture's coordinates, in q order.
        couplings: (dependent, independent, function) as indices into ``all_names``, ordered so
            every independent value is known before it is used; ``independent`` is a tuple of
            indices for a function of several coordinates (``value_gradient``).
        pin_direct: (Pinocchio q index, coordinate index) of joints moved by a coordinate itself.
        pin_derived: (Pinocchio q index, coordinate index, function) of hidden joints; a tuple
            of coordinate indices for a function of several (``value_gradient``: the
            ScapulothoracicJoint's glide on its ellipsoid).
        nq: Pinocchio's nq (= nv: every joint here has one DOF).
        angular: Joints measured by their angular velocity.
    """

    def __init__(
        self,
        all_names: tuple[str, ...],
        independent: list[int],
        couplings: list[tuple[int, int, Function]],
        pin_direct: list[tuple[int, int]],
        pin_derived: list[tuple[int, int, Function]],
        nq: int,
        angular: list[AngularJoint],
    ) -> None:
        self.all_names = tuple(all_names)
        self.independent = np.array(independent, dtype=np.intp)
        self.names = tuple(self.all_names[i] for i in independent)
        self.couplings = list(couplings)
        self.dependent_of = {
            self.all_names[d]: ", ".join(self.all_names[k] for k in _sources(s))
            for d, s, _ in couplings
        }
        self.pin_direct = list(pin_direct)
        self.pin_derived = list(pin_derived)
        self.nq = nq
        self.angular = list(angular)
        self._direct_pin = np.array([k for k, _ in pin_direct], dtype=np.intp)
        self._direct_all = np.array([c for _, c in pin_direct], dtype=np.intp)
        n, n_all = len(independent), len(all_names)
        self.identity = (
            not couplings
            and not pin_derived
            and not angular
            and n == n_all == nq
            and list(independent) == list(range(n))
            and sorted(pin_direct) == [(k, k) for k in range(nq)]
        )
        self.all_pattern = self._all_pattern(n, n_all)
        pattern = np.zeros((nq, n), dtype=bool)
        for k, c in pin_direct:
            pattern[k] |= self.all_pattern[c]
        for k, c, _ in pin_derived:
            pattern[k] |= self.all_pattern[list(_sources(c))].any(axis=0)
        self.pin_pattern = pattern

    @property
    def n(self) -> int:
        """Number of posture coordinates (speeds u)."""
        return len(self.independent)

    def _all_pattern(self, n: int, n_all: int) -> np.ndarray:
        """(n_all, n) booleans: which speeds can move each coordinate."""
        pattern = np.zeros((n_all, n), dtype=bool)
        pattern[self.independent, np.arange(n)] = True
        column = {int(c): i for i, c in enumerate(self.independent)}
        for joint in self.angular:
            cols = [column[c] for c in joint.coordinates]
            for c in joint.coordinates:
                pattern[c, cols] = True
        for d, s, _ in self.couplings:
            pattern[d] = pattern[list(_sources(s))].any(axis=0)
        return pattern

    def evaluate(self, qs: np.ndarray) -> FrameCoordinates:
        """All coordinates, Pinocchio configurations and rate maps at F postures (F, n)."""
        qs = np.atleast_2d(np.asarray(qs, dtype=float))
        if self.identity:
            return FrameCoordinates(qs, qs, None, None)
        n_frames = len(qs)
        values = np.zeros((n_frames, len(self.all_names)))
        values[:, self.independent] = qs
        rates = np.zeros((n_frames, len(self.all_names), self.n))
        rates[:, self.independent, np.arange(self.n)] = 1.0
        column = {int(c): i for i, c in enumerate(self.independent)}
        for joint in self.angular:
            cols = [column[c] for c in joint.coordinates]
            for f in range(n_frames):
                n_map = angle_rates_per_angular_velocity(
                    joint.axes, values[f, list(joint.coordinates)]
                )
                if joint.speed_axes is not None:  # w = P^-1 u (P orthonormal: P^T)
                    n_map = n_map @ joint.speed_axes.T
                rates[f][np.ix_(joint.coordinates, cols)] = n_map
        for d, s, fn in self.couplings:
            if isinstance(s, tuple):  # several independent coordinates: the gradient
                for f in range(n_frames):
                    v, grad = fn.value_gradient(values[f, list(s)])
                    values[f, d] = v
                    rates[f, d] = grad @ rates[f, list(s)]
                continue
            values[:, d], slope = _values_slopes(fn, values[:, s])
            rates[:, d] = slope[:, None] * rates[:, s]
        pin_q = np.zeros((n_frames, self.nq))
        speed = np.zeros((n_frames, self.nq, self.n))
        pin_q[:, self._direct_pin] = values[:, self._direct_all]
        speed[:, self._direct_pin] = rates[:, self._direct_all]
        for k, c, fn in self.pin_derived:
            if isinstance(c, tuple):  # a hidden joint of several coordinates: the gradient
                for f in range(n_frames):
                    v, grad = fn.value_gradient(values[f, list(c)])
                    pin_q[f, k] = v
                    speed[f, k] = grad @ rates[f, list(c)]
                continue
            pin_q[:, k], slope = _values_slopes(fn, values[:, c])
            speed[:, k] = slope[:, None] * rates[:, c]
        return FrameCoordinates(values, pin_q, rates, speed)


def _values_slopes(fn: Function, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Values and slopes of ``fn`` at every frame's ``x`` (F,). Linear and constant functions
    are evaluated as arrays with the operations of their ``value_slope`` (so the same numbers);
    any other function once per frame."""
    if type(fn) is LinearFunction:
        return fn.slope * x + fn.intercept, np.full(len(x), float(fn.slope))
    if type(fn) is ConstantFunction:
        return np.full(len(x), float(fn.value)), np.zeros(len(x))
    out = np.array([fn.value_slope(float(v)) for v in x], dtype=float).reshape(len(x), 2)
    return out[:, 0], out[:, 1]


def _sources(s: int | tuple[int, ...]) -> tuple[int, ...]:
    """The independent coordinate(s) of a coupling as a tuple of indices."""
    return s if isinstance(s, tuple) else (s,)


def rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix of ``angle`` [rad] about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis
    c, s = np.cos(angle), np.sin(angle)
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


def angular_velocity_per_angle_rates(axes: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """E(q) with w = E(q) qdot: the angular velocity (parent-frame components) of three
    successive body-fixed rotations about ``axes`` by ``angles`` per unit rate of each angle."""
    out = np.empty((3, 3))
    rot = np.eye(3)
    for k in range(3):
        out[:, k] = rot @ axes[k]
        rot = rot @ rotation_about(axes[k], angles[k])
    return out


def angle_rates_per_angular_velocity(axes: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """N(q) = E(q)^-1 with qdot = N(q) w (singular at gimbal lock, as for OpenSim's angles)."""
    return np.linalg.inv(angular_velocity_per_angle_rates(axes, angles))
