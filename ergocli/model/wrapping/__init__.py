"""Wrap surfaces (cylinder, sphere, ellipsoid, torus) and building them from a model spec."""

from __future__ import annotations

from ergocli.model.wrapping.cylinder import WrapCylinder
from ergocli.model.wrapping.ellipsoid import WrapEllipsoid
from ergocli.model.wrapping.sphere import WrapSphere
from ergocli.model.wrapping.surface import WrapHit, WrapStatus, WrapSurface
from ergocli.model.wrapping.torus import WrapTorus


def surface_from_spec(spec) -> WrapSurface:
    """The wrap surface of a ``wrap_objects`` entry (a validated spec)."""
    if spec.type == "cylinder":
        return WrapCylinder(spec.radius, spec.length, spec.quadrant, spec.tangency)
    if spec.type == "sphere":
        return WrapSphere(spec.radius, spec.quadrant)
    if spec.type == "ellipsoid":
        return WrapEllipsoid(spec.dimensions, spec.quadrant)
    if spec.type == "torus":
        return WrapTorus(spec.inner_radius, spec.outer_radius, spec.quadrant)
    raise ValueError(f"unknown wrap surface type {spec.type!r}")  # the schema admits no other


__all__ = [
    "WrapEllipsoid",
    "WrapCylinder",
    "WrapHit",
    "WrapSphere",
    "WrapStatus",
    "WrapSurface",
    "WrapTorus",
    "surface_from_spec",
]
