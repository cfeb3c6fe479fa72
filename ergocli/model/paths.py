"""Muscle path geometry: lengths and moment arms of every segment at a batch of postures.

Most segments are straight bars: a chain of points fixed on bodies (origin, via points,
insertion), evaluated for all segments and frames in one numpy pass (:class:`StraightPaths`).
Segments with conditional or moving points or wrap surfaces change shape with the posture and
take a per-segment route (:mod:`ergocli.model.variable_paths`); :class:`MusclePaths` combines
both into the same arrays.

A straight segment's length is the sum of its straight pieces. A unit tension pulls each point
towards its neighbours; the generalized force it produces is column i of the moment-arm matrix
R(q), equal to -dL_i/dq. With Pinocchio's WORLD-frame joint Jacobians J (6 × nv), a force f at
a world point p on a body carried by joint j does generalized work through ``J^T [f; p × f]``
restricted to the joints supporting j — one matrix product for all points.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ergocli.model.kinematics import KinematicsBatch
from ergocli.model.variable_paths import VariablePath, rotate

FRAME_CHUNK = 64  # frames per product in StraightPaths.geometry (its temporaries stay in cache)


@dataclass(frozen=True)
class PathGeometry:
    """Lengths and moment arms of every segment at one posture.

    Attributes:
        lengths_m: Musculotendon length of each segment, shape (n_seg,) [m] (or (F, n_seg)
            for a batch of F postures).
        moment_arms_m: R(q), shape (nv, n_seg) (or (F, nv, n_seg)): generalized force per
            newton of tension [m] for rotational coordinates (positive = tension drives the
            coordinate positive).
    """

    lengths_m: np.ndarray
    moment_arms_m: np.ndarray


class StraightPaths:
    """The fixed topology of straight-bar segments (fixed points only), vectorised.

    Args:
        support: (njoints, nv) booleans: which coordinates move each Pinocchio joint.
        point_joint: Joint id carrying each path point, shape (n_pts,).
        point_local: Each point in its joint's frame [m], shape (n_pts, 3).
        segment_start: Index of each segment's first point; segment s owns points
            ``segment_start[s] : segment_start[s + 1]`` (at least 2).
    """

    def __init__(
        self,
        support: np.ndarray,
        point_joint: np.ndarray,
        point_local: np.ndarray,
        segment_start: np.ndarray,
    ) -> None:
        self.point_joint = np.array(point_joint, dtype=np.intp)
        self.point_local = np.array(point_local, dtype=float).reshape(-1, 3)
        self.segment_start = np.array(segment_start, dtype=np.intp)
        n_pts = len(self.point_joint)
        ends = np.append(self.segment_start[1:], n_pts).astype(np.intp)
        if np.any(ends - self.segment_start < 2):
            raise ValueError("every segment needs at least two path points")
        self.n_segments = len(self.segment_start)
        last = np.zeros(n_pts, dtype=bool)
        last[ends[ends > 0] - 1] = True
        self.piece_a = np.flatnonzero(~last)  # piece k runs from point a[k] to a[k] + 1
        self.piece_b = self.piece_a + 1
        # index of each segment's first piece (segment s has ends[s]-start[s]-1 pieces)
        counts = ends - self.segment_start - 1
        self.segment_piece_start = np.concatenate(([0], np.cumsum(counts)))[: len(counts)]
        self.segment_piece_start = self.segment_piece_start.astype(np.intp)
        self.point_support = support[self.point_joint]  # (n_pts, nv)
        self._prepare_sparse_products(support.shape[1])

    def _prepare_sparse_products(self, nv: int) -> None:
        """Index the (point, coordinate) pairs that can contribute to R.

        Entry R[v, s] sums J_v · w_p over the points p of segment s moved by coordinate v; only
        structurally non-zero entries are computed, so a large model costs what its sparsity
        costs, not nv × n_pts.
        """
        mask = self.structural_mask()
        seg_of_point = np.repeat(np.arange(self.n_segments), np.diff(self._segment_bounds()))
        p_idx, v_idx = np.nonzero(self.point_support & mask.T[seg_of_point])
        target = v_idx * self.n_segments + seg_of_point[p_idx]  # flat index in (nv, n_seg)
        order = np.argsort(target, kind="stable")
        self._t_point, self._t_dof, target = p_idx[order], v_idx[order], target[order]
        self._targets, self._t_start = np.unique(target, return_index=True)
        self._nv = nv

    def _segment_bounds(self) -> np.ndarray:
        return np.append(self.segment_start, len(self.point_joint))

    def structural_mask(self) -> np.ndarray:
        """(nv, n_seg) booleans: where R(q) can be non-zero for some q.

        A segment acts on a coordinate only if the coordinate moves some of its points but not
        all of them (a rigid motion of the whole path changes no length). The sparse QP uses
        this fixed pattern so its non-zero count never changes between frames.
        """
        starts = self.segment_start
        if self.n_segments == 0:
            return np.zeros((self.point_support.shape[1], 0), dtype=bool)
        moved = np.add.reduceat(self.point_support.astype(np.intp), starts, axis=0)
        counts = np.diff(self._segment_bounds())[:, None]
        return ((moved > 0) & (moved < counts)).T

    def _chunk(self, rot, trans, jac) -> tuple[np.ndarray, np.ndarray | None]:
        """Lengths (F, n_seg) and the structural non-zeros of R (F, targets) of F frames."""
        n_frames = len(rot)
        p = rotate(rot[:, self.point_joint], self.point_local)
        p += trans[:, self.point_joint]  # (F, n_pts, 3)
        d = p[:, self.piece_b] - p[:, self.piece_a]
        piece_len = np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2])
        lengths = np.add.reduceat(piece_len, self.segment_piece_start, axis=1)
        if not len(self._targets):
            return lengths, None
        # a piece of zero length has no direction: it pulls nowhere (u = 0), not NaN (such a
        # segment is refused where a posture is given; a sweep may still pass through one)
        u = d / np.where(piece_len > 0.0, piece_len, 1.0)[..., None]
        # a unit tension pulls each end towards the other: point i gains the direction of
        # the piece it starts and loses that of the piece it ends (piece a -> a + 1)
        start = np.zeros((n_frames, len(self.point_joint) + 1, 3))
        start[:, self.piece_a + 1] = u
        f = start[:, 1:] - start[:, :-1]
        wrench = np.empty((n_frames, len(self.point_joint), 6))  # at the world origin: [f; p × f]
        wrench[..., :3] = f
        wrench[..., 3] = p[..., 1] * f[..., 2] - p[..., 2] * f[..., 1]
        wrench[..., 4] = p[..., 2] * f[..., 0] - p[..., 0] * f[..., 2]
        wrench[..., 5] = p[..., 0] * f[..., 1] - p[..., 1] * f[..., 0]
        # R[v, s] = sum over the points of s moved by v of J_v · w_p (structural non-zeros
        # only): every point's wrench times the Jacobian, one product a frame, then the pairs
        # (einsum over the pairs is 4x slower)
        contrib = np.matmul(wrench, jac)[:, self._t_point, self._t_dof]
        return lengths, np.add.reduceat(contrib, self._t_start, axis=1)

    def lengths(self, points: np.ndarray) -> np.ndarray:
        """Segment lengths [m] from world points, (n_pts, 3) -> (n_seg,) or batched (F, ...)."""
        if self.n_segments == 0:
            return np.zeros(points.shape[:-2] + (0,))
        d = points[..., self.piece_b, :] - points[..., self.piece_a, :]
        return np.add.reduceat(np.linalg.norm(d, axis=-1), self.segment_piece_start, axis=-1)

    def geometry(self, kin: KinematicsBatch, nv: int) -> PathGeometry:
        """Lengths and moment arms from precomputed kinematics (one numpy pass for all frames).

        Pinocchio has run once per frame; everything here is one array operation over all
        frames and all points, which is what makes posture sweeps fast.
        """
        n_frames = len(kin.jac)
        if self.n_segments == 0:
            return PathGeometry(np.zeros((n_frames, 0)), np.zeros((n_frames, nv, 0)))
        lengths = np.empty((n_frames, self.n_segments))
        moment_arms = np.zeros((n_frames, nv * self.n_segments))
        for a in range(0, n_frames, FRAME_CHUNK):  # temporaries that stay in cache
            b = min(a + FRAME_CHUNK, n_frames)
            rot, trans, jac = kin.rot[a:b], kin.trans[a:b], kin.jac[a:b]
            lengths[a:b], arms = self._chunk(rot, trans, jac)
            if arms is not None:
                moment_arms[a:b, self._targets] = arms
        return PathGeometry(lengths, moment_arms.reshape(n_frames, nv, self.n_segments))


class MusclePaths:
    """All muscle paths of a model: straight segments vectorised, variable ones one by one.

    Args:
        support: (njoints, nv_pin) booleans: which Pinocchio velocities move each joint.
        point_joint: Joint id carrying each point of the straight segments, shape (n_pts,).
        point_local: Each such point in its joint's frame [m], shape (n_pts, 3).
        segment_start: Index of each straight segment's first point (see
            :class:`StraightPaths`).
        variable: (segment index, path) of the segments with conditional or moving points or
            wraps; the straight segments fill the other indices, in order.
        pin_pattern: (nv_pin, nv) booleans: which speeds move each Pinocchio velocity (see
            ergocli.model.coordinates), or None when they coincide.
    """

    def __init__(
        self,
        support: np.ndarray,
        point_joint: np.ndarray,
        point_local: np.ndarray,
        segment_start: np.ndarray,
        variable: list[tuple[int, VariablePath]] | None = None,
        pin_pattern: np.ndarray | None = None,
    ) -> None:
        self.straight = StraightPaths(support, point_joint, point_local, segment_start)
        self._pin_pattern = pin_pattern
        self.variable = sorted(variable or [], key=lambda iv: iv[0])
        self.n_segments = self.straight.n_segments + len(self.variable)
        taken = {i for i, _ in self.variable}
        if len(taken) != len(self.variable) or not taken <= set(range(self.n_segments)):
            raise ValueError("variable segment indices must be distinct and within range")
        self._straight_index = np.array(
            [i for i in range(self.n_segments) if i not in taken], dtype=np.intp
        )
        self._nv = support.shape[1] if pin_pattern is None else pin_pattern.shape[1]
        self._stacks = _stacks(self.variable)

    @property
    def has_variable(self) -> bool:
        """True when some segment takes the per-segment route."""
        return bool(self.variable)

    def structural_mask(self) -> np.ndarray:
        """(nv, n_seg) booleans: where R(q) can be non-zero for some q.

        A segment acts on a coordinate only if the coordinate moves some of its points (or wrap
        surfaces) but not all of them — a rigid motion of the whole path changes no length — or
        moves one of its moving points on its body. The sparse QP uses this fixed pattern so its
        non-zero count never changes between frames.
        """
        straight = self.straight.structural_mask()
        if self._pin_pattern is not None:  # Pinocchio velocities -> speeds
            straight = (self._pin_pattern.T.astype(np.intp) @ straight.astype(np.intp)) > 0
        if not self.variable:
            return straight
        mask = np.zeros((self._nv, self.n_segments), dtype=bool)
        mask[:, self._straight_index] = straight
        for i, path in self.variable:
            mask[:, i] = path.structural_mask()
        return mask

    def geometry(self, kin: KinematicsBatch, nv: int) -> PathGeometry:
        """Lengths and moment arms from precomputed kinematics (F frames).

        The straight segments are one numpy pass over all frames; the variable segments are
        evaluated for all frames at once, those of one structure together
        (:class:`ergocli.model.variable_batch.PathStack`), and written into the same arrays.
        """
        straight = self.straight.geometry(kin, kin.jac.shape[2])
        if kin.speed_map is not None:  # (one product per frame: einsum is 10x slower here)
            speeds = np.matmul(kin.speed_map.transpose(0, 2, 1), straight.moment_arms_m)
            straight = PathGeometry(straight.lengths_m, speeds)
        if not self.variable:
            return straight
        if kin.coords is None:
            raise ValueError("variable muscle paths need the postures in the kinematics batch")
        n_frames = len(kin.jac)
        lengths = np.empty((n_frames, self.n_segments))
        arms = np.zeros((n_frames, nv, self.n_segments))
        lengths[:, self._straight_index] = straight.lengths_m
        arms[:, :, self._straight_index] = straight.moment_arms_m
        for columns, stack in self._stacks:
            seg_lengths, seg_arms = stack.evaluate(
                kin.rot, kin.trans, kin.jac, kin.coords, kin.rates, kin.speed_map
            )
            lengths[:, columns] = seg_lengths.T
            arms[:, :, columns] = seg_arms.transpose(1, 2, 0)
        return PathGeometry(lengths, arms)

    def geometry_reference(self, kin: KinematicsBatch, nv: int) -> PathGeometry:
        """:meth:`geometry` with every variable segment evaluated frame by frame by the scalar
        route (:meth:`VariablePath.evaluate`), the reference the fast route is tested against."""
        straight = self.straight.geometry(kin, kin.jac.shape[2])
        if kin.speed_map is not None:  # (one product per frame: einsum is 10x slower here)
            speeds = np.matmul(kin.speed_map.transpose(0, 2, 1), straight.moment_arms_m)
            straight = PathGeometry(straight.lengths_m, speeds)
        n_frames = len(kin.jac)
        lengths = np.empty((n_frames, self.n_segments))
        arms = np.zeros((n_frames, nv, self.n_segments))
        lengths[:, self._straight_index] = straight.lengths_m
        arms[:, :, self._straight_index] = straight.moment_arms_m
        for f in range(n_frames):
            rot, trans, jac, q = kin.rot[f], kin.trans[f], kin.jac[f], kin.coords[f]
            rates = None if kin.rates is None else kin.rates[f]
            speed = None if kin.speed_map is None else kin.speed_map[f]
            for i, path in self.variable:
                lengths[f, i], arms[f, :, i] = path.evaluate(rot, trans, jac, q, rates, speed)
        return PathGeometry(lengths, arms)


def _stacks(variable: list[tuple[int, VariablePath]]) -> list[tuple[np.ndarray, object]]:
    """The variable segments stacked by structure: (segment indices, PathStack) each."""
    if not variable:
        return []
    from ergocli.model.variable_batch import PathStack, structure_key

    by_key: dict[tuple, list[tuple[int, VariablePath]]] = {}
    for i, path in variable:
        by_key.setdefault(structure_key(path), []).append((i, path))
    return [
        (np.array([i for i, _ in members], dtype=np.intp), PathStack([p for _, p in members]))
        for members in by_key.values()
    ]
