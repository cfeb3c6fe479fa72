"""OpenSim GeometryPaths -> a segment's ``path`` and ``wraps``; wrap objects -> ``wrap_objects``.

PathPoint, ConditionalPathPoint (-> ``active_when``) and MovingPathPoint (-> ``moving``, its
Constant components folded into ``position``) become path points; the PathWrapSet becomes the
segment's ``wraps`` (same order, ``range`` and ``method``). The wrap objects a path uses
(WrapCylinder, WrapSphere, WrapEllipsoid, WrapTorus on a body or the ground) are converted once,
placed in their body's frame. The *Obst wrap objects are errors when a path uses them.
"""

from __future__ import annotations

import numpy as np
from pydantic import TypeAdapter

from ergocli.model.functions import Function
from ergocli.osim.document import Node
from ergocli.osim.frames import FrameIndex, euler_xyz_matrix
from ergocli.osim.functions import find_function, function_doc
from ergocli.osim.joints import coordinate_nodes

POINT_TYPES = ("PathPoint", "ConditionalPathPoint", "MovingPathPoint")
WRAP_TYPES = {"WrapCylinder": "cylinder", "WrapSphere": "sphere", "WrapEllipsoid": "ellipsoid",
              "WrapTorus": "torus"}  # fmt: skip
# OpenSim 4.6 defaults of properties a file leaves out (read from the OpenSim API)
WRAP_DEFAULTS = {
    "WrapCylinder": {"radius": 1.0, "length": 1.0},
    "WrapSphere": {"radius": 0.05},
    "WrapEllipsoid": {"dimensions": (0.05, 0.05, 0.05)},
    "WrapTorus": {"inner_radius": 0.01, "outer_radius": 0.05},
}
_QUADRANTS = {"all": "all", "unassigned": "all", "x": "+x", "+x": "+x", "-x": "-x", "y": "+y",
              "+y": "+y", "-y": "-y", "z": "+z", "+z": "+z", "-z": "-z"}  # fmt: skip
_METHODS = ("hybrid", "midpoint", "axial")
SUPPORTED_WRAPS = tuple(WRAP_TYPES)


class PathConverter:
    """Converts muscle paths; collects the wrap objects they use.

    Args:
        model: The ``<Model>`` element.
        bodies: The Body elements.
        frames: The model's frames.
        notes: Where approximations worth a warning are appended.
        supported_wraps: The wrap object types that can be converted.
    """

    def __init__(
        self,
        model: Node,
        bodies: list[Node],
        frames: FrameIndex,
        notes: list[str],
        supported_wraps: tuple[str, ...] = SUPPORTED_WRAPS,
    ) -> None:
        self.frames = frames
        self.notes = notes
        self.supported_wraps = supported_wraps
        self.coordinates = {c.name for j in model.objects("JointSet") for c in coordinate_nodes(j)}
        self._wrap_nodes: dict[str, tuple[Node, str]] = {}  # name -> (element, frame path)
        ground = model.child("Ground")
        owners = [(ground, f"/{frames.ground}")] if ground is not None else []
        owners += [(b, f"/bodyset/{b.name}") for b in bodies]
        owners += [(f, path) for path, f in frames.offset_frames()]  # frames hold wraps too
        for owner, path in owners:
            for w in owner.objects("WrapObjectSet"):
                self._wrap_nodes.setdefault(w.name, (w, path))
        self._wraps: dict[str, dict] = {}

    def path_doc(self, muscle: Node, geometry: Node) -> dict:
        """``{"path": [...], "wraps": [...]}`` for one GeometryPath."""
        points = geometry.objects("PathPointSet")
        if len(points) < 2:
            raise geometry.error(f"muscle '{muscle.name}' needs at least two path points")
        owner = f"/forceset/{muscle.name}/{geometry.name or 'geometrypath'}/pathpointset"
        path = [self._point(p, f"{owner}/{p.name}") for p in points]
        wraps = []
        for pw in geometry.objects("PathWrapSet"):
            doc = self._path_wrap(pw, len(points))
            if doc is not None:
                wraps.append(doc)
        if not wraps:
            return {"path": path}
        doc = {"path": path, "wraps": wraps}
        if len(wraps) > 1:  # measured as OpenSim 4.6 does (see SegmentSpec.multi_wrap)
            doc["multi_wrap"] = "opensim"
        return doc

    # ------------------------------------------------------------------ path points
    def _point(self, p: Node, owner: str) -> dict:
        if p.tag not in POINT_TYPES:
            raise p.error(
                f"path point type {p.tag} is not supported",
                hint=f"supported: {', '.join(POINT_TYPES)}",
            )
        at = self.frames.resolve(p.text("socket_parent_frame"), owner, p)
        if p.tag == "MovingPathPoint":
            return self._moving_point(p, at)
        doc = {"body": at.body, "position": at.point(p.floats("location", 3, default=(0, 0, 0)))}
        if p.tag == "ConditionalPathPoint":
            coord = self._coordinate(p, "coordinate")
            lo, hi = p.floats("range", 2, default=(0.0, 0.0))
            if coord is None:
                raise p.error("a ConditionalPathPoint needs a coordinate")
            if lo > hi:
                raise p.error(f"<range> minimum {lo:g} is above its maximum {hi:g}")
            doc["active_when"] = {"coordinate": coord, "range": [lo, hi]}
        return doc

    def _moving_point(self, p: Node, at) -> dict:
        if not np.allclose(at.rotation, np.eye(3), rtol=0, atol=1e-12):
            raise p.error(
                "a MovingPathPoint on a rotated offset frame is not supported",
                hint="attach it to the body itself (or an offset frame without rotation)",
            )
        coords = {self._coordinate(p, f"{axis}_coordinate") for axis in "xyz"}
        if len(coords) != 1:
            raise p.error(
                "the x, y and z functions of a MovingPathPoint must depend on the same "
                f"coordinate (got {', '.join(sorted(c or 'none' for c in coords))})"
            )
        coord = coords.pop()
        position = [float(v) for v in at.position]
        moving = {}
        for k, axis in enumerate("xyz"):
            fn = find_function(p, f"{axis}_location")
            what = f"{p.label()} {axis}_location"
            doc = function_doc(fn, what) if fn is not None else {"type": "constant", "value": 0.0}
            if doc["type"] == "constant" or coord is None:
                position[k] += _value_at_zero(doc) if coord is None else doc["value"]
            else:
                moving[axis] = doc
        out = {"body": at.body, "position": position}
        if moving:
            out["moving"] = {"coordinate": coord, **moving}
        return out

    def _coordinate(self, p: Node, socket: str) -> str | None:
        """The coordinate a socket (4.x) or property (older files) names, checked to exist."""
        ref = p.text(f"socket_{socket}") or p.text(socket)
        if not ref:
            return None
        name = ref.rstrip("/").rsplit("/", 1)[-1]
        if name not in self.coordinates:
            known = ", ".join(sorted(self.coordinates)[:12]) or "none"
            raise p.error(
                f"coordinate '{name}' is used but not defined by any joint",
                hint=f"defined coordinates: {known}",
            )
        return name

    # ------------------------------------------------------------------ wrapping
    def _path_wrap(self, pw: Node, n_points: int) -> dict | None:
        name = pw.text("wrap_object")
        if not name:
            raise pw.error("<wrap_object> is empty: a PathWrap must name a wrap object")
        if name not in self._wrap_nodes:
            known = ", ".join(sorted(self._wrap_nodes)[:12]) or "none"
            raise pw.error(
                f"wrap object '{name}' is not defined on any body",
                hint=f"wrap objects in the model: {known}",
            )
        node, _ = self._wrap_nodes[name]
        if not node.flag("active", True):
            self.notes.append(f"{pw.label()}: wrap object '{name}' is not active, skipped")
            return None
        self._wrap_object(name)
        method = (pw.text("method") or "hybrid").lower()
        if method not in _METHODS:
            raise pw.error(f"wrapping method '{method}' is unknown", hint="use hybrid, midpoint "
                           "or axial")  # fmt: skip
        first, last = (int(v) for v in pw.floats("range", 2, default=(-1, -1)))
        first = first if first >= 1 else 1
        last = last if last >= 1 else n_points
        if last > n_points:
            raise pw.error(f"<range> ends at point {last} but the path has {n_points} points")
        if first > last:
            self.notes.append(f"{pw.label()}: empty <range>, wrap skipped")
            return None
        doc: dict = {"object": name}
        if (first, last) != (1, n_points):
            doc["range"] = [first, last]
        if method != "hybrid":
            doc["method"] = method
        return doc

    def _wrap_object(self, name: str) -> dict:
        if name in self._wraps:
            return self._wraps[name]
        node, frame_path = self._wrap_nodes[name]
        if node.tag not in self.supported_wraps:
            raise node.error(
                f"wrap object type {node.tag} is not supported",
                hint=f"supported: {', '.join(self.supported_wraps)}",
            )
        at = self.frames.resolve(frame_path, "", node)
        rot = euler_xyz_matrix(node.floats("xyz_body_rotation", 3, default=(0, 0, 0)))
        frame = at.compose(rot, node.floats("translation", 3, default=(0, 0, 0))).as_doc()
        quadrant = (node.text("quadrant") or "all").strip()
        if quadrant.lower() not in _QUADRANTS:
            raise node.error(f"quadrant '{quadrant}' is unknown", hint="use all, +x, -x, +y, "
                             "-y, +z or -z")  # fmt: skip
        doc = {"name": name, "type": WRAP_TYPES[node.tag], "body": at.body, **frame,
               "quadrant": _QUADRANTS[quadrant.lower()]}  # fmt: skip
        for key, default in WRAP_DEFAULTS[node.tag].items():
            if key == "dimensions":
                doc[key] = node.floats(key, 3, default=default)
            else:
                doc[key] = node.number(key, default)
        if node.tag == "WrapCylinder":
            doc["tangency"] = "opensim"  # OpenSim's own contact points, for the same numbers
        if node.tag == "WrapTorus" and not 0 < doc["inner_radius"] < doc["outer_radius"]:
            raise node.error(
                f"inner_radius {doc['inner_radius']:g} and outer_radius {doc['outer_radius']:g} "
                "do not make a ring",
                hint="0 < inner_radius (the tube's radius) < outer_radius (the ring's radius)",
            )
        self._wraps[name] = doc
        return doc

    def wrap_object_docs(self) -> list[dict]:
        """The wrap objects used by the converted paths."""
        return list(self._wraps.values())


def _value_at_zero(doc: dict) -> float:
    """A function document's value at 0 (OpenSim evaluates an unconnected component there)."""
    return _FUNCTION.validate_python(doc).value_slope(0.0)[0]


_FUNCTION = TypeAdapter(Function)
