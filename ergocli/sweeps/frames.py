"""Solve many frames of one scenario fast, in fixed blocks.

Frames are solved in blocks of consecutive frames (a size fixed by the model), every frame
of a block at once by the exact solver of :mod:`ergocli.solver.batch`; the frames it does not
certify, and problems beyond its size, by one PIQP solver per block (``setup`` once, then
``update``). Every run
— serial, with worker processes or on a Dask cluster — cuts the same blocks, so results are
bit-identical whatever the number of workers.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ergocli.scenario.loader import Scenario
from ergocli.solver.batch import rows_of, solve_static_frames
from ergocli.solver.piqp_backend import PiqpSolver
from ergocli.solver.problem import frame_data
from ergocli.solver.static import frame_template, solve_frame
from ergocli.statics import LoadSet, required_torques_batch

BLOCK = 256  # frames per block (the unit of work of a parallel run) for small models
WRAPPED_BLOCK = 256  # for small models with wraps: their path geometry is array code over the
# block's frames, with a fixed cost per segment and block that larger blocks spread thinner
LARGE_BLOCK = 16  # for large models, so the per-block (F, nv, n_seg) arrays stay in cache
LARGE_MODEL = 20_000  # nv × n_seg above which a model is large


KNOWN_INFEASIBLE, KNOWN_FEASIBLE, UNKNOWN = 0, 1, -1


def block_size(scenario: Scenario) -> int:
    """Frames per block for this scenario's model (a function of the model alone)."""
    model = scenario.model
    if model.nv * model.n_segments > LARGE_MODEL:
        return LARGE_BLOCK
    return WRAPPED_BLOCK if model.paths.has_variable else BLOCK


@dataclass(frozen=True)
class FrameSet:
    """The frames of a sweep: a posture and load scales per frame.

    Attributes:
        qs: Postures, (F, nv) [rad].
        scales: Scale of each scenario load per frame, (F, n_loads).
        feasible: Per frame KNOWN_FEASIBLE / KNOWN_INFEASIBLE when known in advance (from
            the exact strength limit) or UNKNOWN; None when nothing is known.
    """

    qs: np.ndarray
    scales: np.ndarray
    feasible: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.qs)

    def block(self, k: int, size: int) -> FrameSet:
        """Frames of block k of the given size."""
        sl = slice(k * size, (k + 1) * size)
        feas = None if self.feasible is None else self.feasible[sl]
        return FrameSet(self.qs[sl], self.scales[sl], feas)

    def n_blocks(self, size: int) -> int:
        """Number of blocks of the given size."""
        return -(-len(self) // size)


@dataclass(frozen=True)
class FrameArrays:
    """Per-frame results of a sweep (arrays with a leading frame axis).

    Attributes:
        optimal: True where the muscles hold the load, (F,).
        activations: (F, n_seg).
        reserves_Nm: Missing torque per free DOF, (F, n_free) [N·m].
        required_Nm: Required torque per free DOF, (F, n_free) [N·m].
        residual_Nm: max |R·F + tau_p + reserve - tau| per frame, (F,) [N·m].
        iterations: Solver iterations per frame (Newton steps, or PIQP's), (F,).
        solve_time_s: Wall time of the whole run [s].
        extra: Further per-frame columns (joint reactions, support and grip forces), name ->
            (F,), or None.
    """

    optimal: np.ndarray
    activations: np.ndarray
    reserves_Nm: np.ndarray
    required_Nm: np.ndarray
    residual_Nm: np.ndarray
    iterations: np.ndarray
    solve_time_s: float
    extra: dict[str, np.ndarray] | None = None

    @staticmethod
    def concatenate(parts: list[FrameArrays]) -> FrameArrays:
        """Join block results in order."""
        cat = np.concatenate
        return FrameArrays(
            cat([p.optimal for p in parts]),
            cat([p.activations for p in parts]),
            cat([p.reserves_Nm for p in parts]),
            cat([p.required_Nm for p in parts]),
            cat([p.residual_Nm for p in parts]),
            cat([p.iterations for p in parts]),
            sum(p.solve_time_s for p in parts),
            None
            if parts[0].extra is None
            else {k: cat([p.extra[k] for p in parts]) for k in parts[0].extra},
        )


def solve_block(scenario: Scenario, frames: FrameSet) -> FrameArrays:
    """Solve the frames of one block (at most a few hundred) at once: the exact dual solver
    (:mod:`ergocli.solver.batch`), and PIQP for any frame it does not certify."""
    if scenario.contacts is not None and not scenario.contacts.empty:
        from ergocli.sweeps.contact_frames import solve_block_with_contacts

        return solve_block_with_contacts(scenario, frames)
    t0 = time.perf_counter()
    model = scenario.model
    free = scenario.free
    n_frames = len(frames)
    same_posture = bool(np.all(frames.qs == frames.qs[0]))
    kin = model.kinematics(frames.qs[:1] if same_posture else frames.qs, gravity=True)
    states = model.muscle_state_from(kin)
    scales = frames.scales
    if same_posture:  # one posture: torques are linear in the load scales
        columns = LoadSet(model, scenario.loads).columns_batch(kin)[0]  # (nv, n_loads)
        tau = (kin.gravity[0][None, :] - scales @ columns.T)[:, free]
    else:
        tau = required_torques_batch(model, kin, scenario.loads, scales)[:, free]
    arms = states.moment_arms_m[:, free]
    passive = states.passive_N if scenario.passive else np.zeros_like(states.passive_N)
    c = scenario.cocontraction
    # a load ramp has one posture: scale its rows for the largest demand of the block
    tau_qp = tau[[int(np.argmax(np.abs(tau).max(axis=1, initial=0.0)))]] if same_posture else tau
    template = frame_template(scenario)
    qp = frame_data(arms, states.fmax_N, passive, tau_qp, c, scenario.objective, template.pattern)
    codes = np.full(n_frames, UNKNOWN) if frames.feasible is None else frames.feasible
    n, m = template.n_segments, template.n_free
    # one posture: only the required torques change
    b = (tau - qp.passive_torque[0]) / qp.row_scale[0] if same_posture else qp.b
    rows = rows_of(qp, template.pattern)
    if rows is None:  # beyond the exact solver's size: PIQP for every frame
        out_x = np.empty((n_frames, template.size))
        optimal = np.empty(n_frames, dtype=bool)
        iterations = np.empty(n_frames, dtype=np.int64)
        left = np.arange(n_frames)
    else:
        exact = solve_static_frames(
            rows, b, qp.weights, qp.linear, template.x_l[:n], template.x_u[:n], qp.row_scale,
            float(template.c[n]) if m else 1.0, codes,
        )  # fmt: skip
        out_x, optimal, iterations = exact.x, exact.optimal, exact.iterations
        left = np.flatnonzero(~exact.certified)
    if len(left):  # frames the exact solver did not settle: PIQP, setup once, then update
        solver = PiqpSolver(template)
        for k, f in enumerate(left):
            if not same_posture or k == 0:
                template.load(qp, 0 if same_posture else f, c)
            if same_posture:
                template.set_rhs(tau[f], qp.passive_torque[0])
            known = None if codes[f] == UNKNOWN else bool(codes[f] == KNOWN_FEASIBLE)
            rhs_only = same_posture and k > 0  # one posture: only b changed since
            x, status, _, iters = solve_frame(solver, known, rhs_only=rhs_only, exact=False)
            out_x[f] = x
            optimal[f] = status == "optimal"
            iterations[f] = iters
    activations = np.clip(out_x[:, :n], template.x_l[:n], 1.0)
    reserves = qp.row_scale * (out_x[:, n : n + m] - out_x[:, n + m : n + 2 * m])
    # R·(a·Fmax + Fp) from the QP's rows (A = R·Fmax / s), with the activations as reported
    if template.pattern is None:
        a_block = np.broadcast_to(qp.A, (n_frames, m, n))
        scaled = np.einsum("fkn,fn->fk", a_block, activations)
    else:
        pat = template.pattern
        a_nz = np.broadcast_to(qp.A_nz, (n_frames, pat.nnz))
        scaled = pat.row_reduce(a_nz * activations[:, pat.cols], np.add)
    muscle = scaled * qp.row_scale + qp.passive_torque
    residual = np.abs(muscle + reserves - tau).max(axis=1, initial=0.0)
    extra = None
    if scenario.reactions is not None:
        from ergocli.sweeps.contact_frames import reaction_columns

        tension = activations * states.fmax_N + passive
        extra = reaction_columns(scenario, kin, tension, scales, same_posture)
    return FrameArrays(
        optimal, activations, reserves, tau, residual, iterations, time.perf_counter() - t0, extra
    )


def solve_blocks(scenario: Scenario, frames: FrameSet, blocks: range | None = None) -> FrameArrays:
    """Solve a contiguous range of blocks (default: all; a range is the work of one worker)."""
    size = block_size(scenario)
    blocks = range(frames.n_blocks(size)) if blocks is None else blocks
    return FrameArrays.concatenate([solve_block(scenario, frames.block(k, size)) for k in blocks])


__all__ = ["FrameArrays", "FrameSet", "block_size", "solve_block", "solve_blocks"]
