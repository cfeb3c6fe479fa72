"""Schema of muscle paths beyond fixed points: conditional and moving path points, wrap surfaces.

A path point is fixed on its body (``body`` + ``position``), and may also be

* active only while a coordinate lies in a range (``active_when``: OpenSim's
  ConditionalPathPoint), or
* moving on its body: ``position`` plus x, y, z offsets that are functions of one coordinate
  (``moving``: OpenSim's MovingPathPoint; a component without a function does not move).

Wrap surfaces (``wrap_objects`` of the model: cylinder, sphere, ellipsoid, torus) are fixed on
a body at a ``position`` and XYZ body-fixed ``rotation``; a segment lists the ones its path wraps
over, in order (``wraps``: OpenSim's PathWrapSet), each optionally limited to a ``range`` of its
path points. Values are SI once parsed.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field, field_validator, model_validator

from ergocli.errors import ErgoError
from ergocli.model.functions import Function
from ergocli.schema import Length, Position, Rotation, Strict
from ergocli.units import parse_coordinate


def _coordinate_value(value: Any) -> float:
    """An angle or a length (a coordinate value of either kind) to SI."""
    try:
        return parse_coordinate(value)
    except ErgoError as e:
        raise ValueError(e.one_line()) from e


CoordinateValue = Annotated[float, BeforeValidator(_coordinate_value)]


class ActiveWhenSpec(Strict):
    """A path point that exists only while ``coordinate`` lies in ``range`` (inclusive) [rad or
    m] (OpenSim ConditionalPathPoint, which also accepts values 1e-5 outside the range)."""

    coordinate: str = Field(min_length=1)
    range: tuple[CoordinateValue, CoordinateValue]

    @model_validator(mode="after")
    def _ordered(self):
        if self.range[0] > self.range[1]:
            raise ValueError("range lower bound must not be above its upper bound")
        return self


class MovingSpec(Strict):
    """A path point moving on its body: offsets x, y, z [m] (body axes, added to the point's
    ``position``) as functions of one coordinate [rad or m], evaluated at the coordinate
    clamped to its range (OpenSim MovingPathPoint)."""

    coordinate: str = Field(min_length=1)
    x: Function | None = None
    y: Function | None = None
    z: Function | None = None

    @model_validator(mode="after")
    def _some_function(self):
        if self.x is None and self.y is None and self.z is None:
            raise ValueError("a moving point needs a function for at least one of x, y, z")
        return self

    def functions(self) -> tuple[Function | None, Function | None, Function | None]:
        """(x, y, z) functions, None where the component does not move."""
        return self.x, self.y, self.z


class PathPointSpec(Strict):
    """A point of a muscle path (origin, via point or insertion) in body coordinates [m].

    ``position`` may be left out (the body origin) only on a moving point.
    """

    body: str = Field(min_length=1)
    position: Position | None = None
    active_when: ActiveWhenSpec | None = None
    moving: MovingSpec | None = None

    @model_validator(mode="after")
    def _has_position(self):
        if self.position is None and self.moving is None:
            raise ValueError("position is required")
        return self

    def fixed_position(self) -> tuple[float, float, float]:
        """``position``, or the body origin for a moving point without one [m]."""
        return self.position if self.position is not None else (0.0, 0.0, 0.0)

    @property
    def is_fixed(self) -> bool:
        """True for a plain point (always active, fixed on its body)."""
        return self.active_when is None and self.moving is None


QUADRANTS = ("all", "+x", "-x", "+y", "-y", "+z", "-z")


class _WrapBase(Strict):
    """Common keys of a wrap surface: where it sits and on which side paths may wrap.

    ``quadrant`` restricts wrapping to one side of the surface's own frame (``+x``: paths pass
    on the side of positive x; OpenSim's quadrant), ``all`` lets them take the shorter way.
    """

    name: str = Field(min_length=1)
    body: str = Field(min_length=1)
    position: Position = (0.0, 0.0, 0.0)
    rotation: Rotation = (0.0, 0.0, 0.0)
    quadrant: Literal["all", "+x", "-x", "+y", "-y", "+z", "-z"] = "all"


def _positive(name: str, value: float) -> float:
    if not value > 0:
        raise ValueError(f"{name} must be positive, got {value:g} m")
    return value


class CylinderWrapSpec(_WrapBase):
    """A cylinder along the z axis of its frame, centred on the origin [m].

    ``tangency: exact`` (the default) puts the contact points where the path is the shortest
    helix (a geodesic: the moment arm is then -dL/dq); ``opensim`` places them as OpenSim 4.6
    does (it slides them towards tangency without reaching it), which ``ergo import-osim``
    writes so that converted models report OpenSim's numbers.
    """

    type: Literal["cylinder"]
    radius: Length
    length: Length
    tangency: Literal["exact", "opensim"] = "exact"

    @field_validator("radius", "length")
    @classmethod
    def _pos(cls, v: float, info):
        return _positive(info.field_name, v)


class SphereWrapSpec(_WrapBase):
    """A sphere centred on the origin of its frame [m]."""

    type: Literal["sphere"]
    radius: Length

    @field_validator("radius")
    @classmethod
    def _pos(cls, v: float, info):
        return _positive(info.field_name, v)


class EllipsoidWrapSpec(_WrapBase):
    """An ellipsoid with semi-axes ``dimensions`` [m] along x, y, z of its frame."""

    type: Literal["ellipsoid"]
    dimensions: Position

    @field_validator("dimensions")
    @classmethod
    def _pos(cls, v: tuple[float, float, float]):
        for a in v:
            _positive("every semi-axis", a)
        return v


class TorusWrapSpec(_WrapBase):
    """A torus (a ring) in the xy plane of its frame, centred on the origin [m], as OpenSim's
    WrapTorus: its tube of radius ``inner_radius`` runs round the circle of radius
    ``outer_radius`` (the hole's radius is ``outer_radius - inner_radius``). Paths pass through
    the hole and wrap on the inner side of the ring, over the cylinder tangent to the tube where
    OpenSim places it (see :mod:`ergocli.model.wrapping.torus`)."""

    type: Literal["torus"]
    inner_radius: Length
    outer_radius: Length

    @field_validator("inner_radius", "outer_radius")
    @classmethod
    def _pos(cls, v: float, info):
        return _positive(info.field_name, v)

    @model_validator(mode="after")
    def _ring(self):
        if not self.outer_radius > self.inner_radius:
            raise ValueError(
                f"outer_radius ({self.outer_radius:g} m) must be larger than inner_radius "
                f"({self.inner_radius:g} m): outer is the ring's radius, inner the tube's"
            )
        return self


WrapObjectSpec = Annotated[
    CylinderWrapSpec | SphereWrapSpec | EllipsoidWrapSpec | TorusWrapSpec,
    Field(discriminator="type"),
]


class PathWrapSpec(Strict):
    """One wrap surface a segment's path may wrap over (OpenSim PathWrap).

    ``range`` limits it to the straight pieces between path points ``first`` and ``last``
    (1-based numbers into ``path``, inclusive, counted whether or not a point is active);
    ``method`` is OpenSim's ellipsoid wrapping method (ignored by other surfaces).
    """

    object: str = Field(min_length=1)
    range: tuple[int, int] | None = None
    method: Literal["hybrid", "midpoint", "axial"] = "hybrid"

    @field_validator("range")
    @classmethod
    def _range(cls, r: tuple[int, int] | None):
        if r is not None and not 1 <= r[0] <= r[1]:
            raise ValueError(f"range must be [first, last] path point numbers, 1 <= first <= "
                             f"last, got {list(r)}")  # fmt: skip
        return r
