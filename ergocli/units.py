"""Quantities with explicit units, converted to SI at the edge (the loaders).

A quantity is a bare number (taken as SI) or a string ``"<number> <unit>"`` such as ``"90 deg"``,
``"2 kg"``, ``"4 cm"``, ``"3 cm2"``. A vector is a list of such quantities, e.g. ``[0, 0, -15 N]``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

from ergocli.errors import UnitError

STANDARD_GRAVITY = 9.80665  # [m/s²] CGPM 1901 conventional value, used for kilogram-force

# unit -> (dimension, factor to SI)
_UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0),
    "cm": ("length", 1e-2),
    "mm": ("length", 1e-3),
    "rad": ("angle", 1.0),
    "deg": ("angle", math.pi / 180.0),
    "°": ("angle", math.pi / 180.0),
    "kg": ("mass", 1.0),
    "g": ("mass", 1e-3),
    "lb": ("mass", 0.45359237),
    "N": ("force", 1.0),
    "kN": ("force", 1e3),
    "kgf": ("force", STANDARD_GRAVITY),
    "N*m": ("torque", 1.0),
    "N.m": ("torque", 1.0),
    "N·m": ("torque", 1.0),
    "Nm": ("torque", 1.0),
    "m2": ("area", 1.0),
    "cm2": ("area", 1e-4),
    "mm2": ("area", 1e-6),
    "Pa": ("stress", 1.0),
    "kPa": ("stress", 1e3),
    "MPa": ("stress", 1e6),
    "N/m2": ("stress", 1.0),
    "N/cm2": ("stress", 1e4),
    "N/mm2": ("stress", 1e6),
    "kg*m2": ("inertia", 1.0),
    "kg.m2": ("inertia", 1.0),
    "kg·m2": ("inertia", 1.0),
    "m/s2": ("acceleration", 1.0),
    "s": ("time", 1.0),
    "ms": ("time", 1e-3),
    "%": ("fraction", 1e-2),
}

_SI_NAME = {
    "length": "m",
    "angle": "rad",
    "mass": "kg",
    "force": "N",
    "torque": "N·m",
    "area": "m2",
    "stress": "Pa",
    "inertia": "kg·m2",
    "acceleration": "m/s2",
    "time": "s",
    "fraction": "(a number, or %)",
}

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([^\d\s].*?)?\s*$")


def units_for(dimension: str) -> list[str]:
    """The unit spellings accepted for a dimension."""
    return [u for u, (d, _) in _UNITS.items() if d == dimension]


def parse_quantity(value: object, dimension: str) -> float:
    """Convert a YAML value to a float in SI units.

    Args:
        value: A number (SI), or a string "<number> <unit>".
        dimension: The expected dimension (``length``, ``angle``, ``mass``, ``force``...).

    Returns:
        The value in SI units ([m], [rad], [kg], [N], [N·m], [m²], [Pa]...).

    Raises:
        UnitError: The value is not a number, the unit is unknown or of another dimension.
    """
    if isinstance(value, bool):
        raise UnitError(f"expected a {dimension}, got {value!r}", hint=_example(dimension))
    if isinstance(value, int | float):
        x = float(value)
    elif isinstance(value, str):
        match = _QUANTITY.match(value)
        if not match:
            raise UnitError(f"cannot read {value!r} as a {dimension}", hint=_example(dimension))
        number, unit = match.groups()
        x = float(number)
        if unit:
            unit = unit.strip().replace(" ", "")
            if unit not in _UNITS:
                raise UnitError(
                    f"unknown unit '{unit}' in {value!r}",
                    hint=f"use one of {', '.join(units_for(dimension))} for a {dimension}",
                )
            unit_dim, factor = _UNITS[unit]
            if unit_dim != dimension:
                article = "an" if dimension[0] in "aeiou" else "a"
                raise UnitError(
                    f"'{unit}' is a unit of {unit_dim}, but {article} {dimension} is expected here",
                    hint=_example(dimension),
                )
            x *= factor
    else:
        raise UnitError(f"expected a {dimension}, got {value!r}", hint=_example(dimension))
    if not math.isfinite(x):
        raise UnitError(f"{value!r} is not a finite number")
    return x


def parse_vector(value: object, dimension: str, size: int = 3) -> tuple[float, ...]:
    """Convert a YAML list of quantities (e.g. ``[0, 0, -15 N]``) to a tuple in SI units."""
    if isinstance(value, str) or not isinstance(value, Sequence):
        raise UnitError(
            f"expected a list of {size} values ({dimension}), got {value!r}",
            hint=f"write e.g. [0, 0, 1] with optional units ({', '.join(units_for(dimension))})",
        )
    if len(value) != size:
        raise UnitError(f"expected {size} values, got {len(value)}: {list(value)!r}")
    return tuple(parse_quantity(v, dimension) for v in value)


def _example(dimension: str) -> str:
    units = units_for(dimension)
    if not units:
        return "write a plain number"
    listed = ", ".join(units)
    return f"write e.g. '1.5 {units[0]}' ({listed}); a bare number is in {_SI_NAME[dimension]}"


def parse_coordinate(value: object) -> float:
    """A coordinate value of either kind: an angle [rad] or a length [m] (a bare number is SI).

    Raises:
        UnitError: neither an angle nor a length (the angle's message is kept).
    """
    try:
        return parse_quantity(value, "angle")
    except UnitError as angle_error:
        try:
            return parse_quantity(value, "length")
        except UnitError:
            raise angle_error from None
