"""The coordinate map (ergocli.model.coordinates) as physics, without OpenSim: moment arms are
-dL/dq through spline-driven axes and couplings, gravity torques are dV/dq, and measuring a
ball joint by angular velocity changes moment arms but not the optimal activations."""

from __future__ import annotations

import numpy as np
import pytest

from ergocli.model.musculoskeletal import model_from_dict
from ergocli.scenario import scenario_from_dict
from ergocli.solver.static import solve_scenario

FD_STEP = 1e-6  # central differences: ~1e-12 truncation, ~1e-10 round-off
G = 9.80665

SPLINE = {"type": "spline", "x": [-1.5, -0.5, 0.0, 0.8, 1.5], "y": [0.02, -0.01, 0.0, 0.015, 0.01]}
CURVE = {"type": "polynomial", "coefficients": [0.2, -0.1, 0.6, 0.05]}


def _segment(name, a, pa, b, pb, fmax=600.0):
    path = [{"body": a, "position": pa}, {"body": b, "position": pb}]
    return {"name": name, "segments": [
        {"name": name, "fmax": fmax, "optimal_fiber_length": 0.1, "path": path}]}  # fmt: skip


def shoulder_doc(speeds=None) -> dict:
    """An upper arm on a ball joint under gravity and eight muscles around it."""
    joint = {"type": "ball", "coordinates": [{"name": f"sh_{a}", "range": [-1.2, 1.2]}
                                             for a in "xyz"]}  # fmt: skip
    if speeds:
        joint["speeds"] = speeds
    muscles = []
    for k, (sx, sz) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)]):
        muscles.append(_segment(f"up{k}", "ground", [0.1 * sx, 0.1, 0.1 * sz], "arm",
                                [0.03 * sx, -0.12, 0.03 * sz]))  # fmt: skip
        muscles.append(_segment(f"dn{k}", "ground", [0.12 * sx, -0.15, 0.12 * sz], "arm",
                                [0.02 * sx, -0.2, 0.02 * sz]))  # fmt: skip
    return {
        "name": "shoulder",
        "gravity": [0.0, -G, 0.0],
        "bodies": [
            {
                "name": "arm",
                "parent": "ground",
                "joint": joint,
                "mass": 2.0,
                "com": [0.0, -0.15, 0.01],
                "inertia": [0.01, 0.002, 0.01],
            }
        ],  # fmt: skip
        "muscles": muscles,
    }


def knee_doc() -> dict:
    """A shank on a knee rolling by splines, a kneecap whose angle follows the knee angle by a
    spline (and its tilt the kneecap angle by a polynomial)."""
    knee = {"type": "custom", "coordinates": [{"name": "knee", "range": [-1.5, 1.5]}],
            "transform": [
                {"type": "translation", "axis": [1, 0, 0], "coordinate": "knee", "function": SPLINE},
                {"type": "translation", "axis": [0, 1, 0], "coordinate": "knee", "function": CURVE},
                {"type": "rotation", "axis": [1, 0, 0], "coordinate": "knee", "function": SPLINE},
                {"type": "rotation", "axis": [0, 0, 1], "coordinate": "knee"}]}  # fmt: skip
    pin = {"type": "revolute"}
    return {
        "name": "knee",
        "gravity": [0.0, -G, 0.0],
        "bodies": [
            {
                "name": "thigh",
                "parent": "ground",
                "mass": 5.0,
                "com": [0, -0.2, 0],
                "joint": {**pin, "coordinates": [{"name": "hip", "axis": [0, 0, 1]}]},
            },
            {
                "name": "shank",
                "parent": "thigh",
                "placement": {"position": [0, -0.4, 0]},
                "mass": 3.0,
                "com": [0.01, -0.2, 0.02],
                "joint": knee,
            },
            {
                "name": "cap",
                "parent": "thigh",
                "placement": {"position": [0.05, -0.38, 0]},
                "mass": 0.3,
                "com": [0.02, 0.0, 0.0],
                "joint": {
                    **pin,
                    "coordinates": [{"name": "cap", "axis": [0, 0, 1], "range": [-4, 4]}],
                },
            },
            {
                "name": "tip",
                "parent": "cap",
                "placement": {"position": [0.03, 0, 0]},
                "mass": 0.2,
                "com": [0.01, 0.01, 0.0],
                "joint": {
                    **pin,
                    "coordinates": [{"name": "tilt", "axis": [1, 0, 0], "range": [-4, 4]}],
                },
            },
        ],  # fmt: skip
        "couplings": [
            {
                "name": "cap_follows_knee",
                "dependent": "cap",
                "independent": "knee",
                "function": SPLINE,
            },
            {
                "name": "tip_follows_cap",
                "dependent": "tilt",
                "independent": "cap",
                "function": CURVE,
            },
        ],  # fmt: skip
        "muscles": [
            _segment("quad", "thigh", [0.03, -0.1, 0], "tip", [0.01, 0.02, 0], 5000.0),
            _segment("rectus", "ground", [0.05, 0.05, 0], "shank", [0.04, -0.08, 0], 5000.0),
            _segment("ham", "ground", [-0.05, -0.02, 0.01], "shank", [-0.03, -0.06, 0], 5000.0),
            _segment("cap_tether", "cap", [0.02, 0.01, 0.0], "shank", [0.03, -0.03, 0.01], 5000.0),
        ],
    }


@pytest.fixture(scope="module")
def knee():
    return model_from_dict(knee_doc(), source="knee.yaml")


def _potential(model, q) -> float:
    """V(q) = sum of m g h over bodies [J], from the body frames' world placements."""
    data = model.new_data()
    model.kinematics(q, data=data)
    total = 0.0
    for b in model.spec.bodies:
        placement = model.frame_placement(data, b.name)
        com = placement.act(np.asarray(b.com, dtype=float))
        total += b.mass * G * com[1]
    return total


def test_coupled_coordinates_leave_the_posture(knee):
    assert knee.coordinates == ("hip", "knee")
    assert knee.coordinate_map.dependent_of == {"cap": "knee", "tilt": "cap"}


def test_moment_arms_are_total_derivatives_through_splines_and_couplings(knee):
    quad_on_knee = 0.0
    for q in ([0.2, -0.7], [-0.4, 0.9], [0.0, 0.05]):
        q = np.array(q)
        arms = knee.muscle_state(q).moment_arms_m
        for i in range(knee.nv):
            dq = np.zeros(knee.nv)
            dq[i] = FD_STEP
            fd = -(knee.segment_lengths(q + dq) - knee.segment_lengths(q - dq)) / (2 * FD_STEP)
            np.testing.assert_allclose(arms[i], fd, atol=1e-8)
        quad_on_knee = max(quad_on_knee, abs(arms[1, 0]))
    assert quad_on_knee > 1e-3  # [m] the quadriceps reaches the knee only via the couplings


def test_gravity_torques_are_the_potential_gradient(knee):
    from ergocli.statics import gravity_torques

    for q in ([0.2, -0.7], [-0.4, 0.9]):
        q = np.array(q)
        tau = gravity_torques(knee, knee.new_data(), q)
        fd = np.empty(knee.nv)
        for i in range(knee.nv):
            dq = np.zeros(knee.nv)
            dq[i] = FD_STEP
            fd[i] = (_potential(knee, q + dq) - _potential(knee, q - dq)) / (2 * FD_STEP)
        np.testing.assert_allclose(tau, fd, atol=1e-7)


def test_angular_velocity_speeds_do_not_change_the_optimum(tmp_path):
    """Ball-joint moment arms per angle rate or per angular velocity: an invertible change of
    speeds, so the same balance and the same optimal activations."""
    import yaml

    posture = {"sh_x": "20 deg", "sh_y": "-15 deg", "sh_z": "35 deg"}
    results = {}
    for speeds in (None, "angular-velocity"):
        path = tmp_path / f"shoulder_{speeds}.yaml"
        path.write_text(yaml.safe_dump(shoulder_doc(speeds)), encoding="utf-8")
        doc = {"model": str(path), "posture": posture, "passive": False}
        results[speeds] = solve_scenario(scenario_from_dict(doc, source="s.yaml"))
    a, b = results[None], results["angular-velocity"]
    assert a.status == b.status == "optimal"
    assert np.max(np.abs(a.moment_arms_m - b.moment_arms_m)) > 1e-3
    np.testing.assert_allclose(a.activations, b.activations, atol=1e-7)
    assert np.max(a.activations) > 0.02  # a loaded hold


def test_a_posture_sweep_runs_through_the_coupled_knee(tmp_path):
    import yaml

    from ergocli.sweeps.frames import FrameSet, solve_block

    path = tmp_path / "knee.yaml"
    path.write_text(yaml.safe_dump(knee_doc()), encoding="utf-8")
    sc = scenario_from_dict({"model": str(path), "posture": {"knee": "-20 deg"},
                             "passive": False}, source="k.yaml")  # fmt: skip
    qs = np.column_stack([np.zeros(9), np.linspace(-0.2, 0.3, 9)])
    arrays = solve_block(sc, FrameSet(qs, np.ones((9, len(sc.loads)))))
    single = [solve_scenario(sc, q=q) for q in qs]
    assert arrays.optimal.all() and all(r.status == "optimal" for r in single)
    for f, r in enumerate(single):
        np.testing.assert_allclose(arrays.activations[f], r.activations, atol=1e-7)


def test_a_massless_leaf_body_beside_a_carrier_keeps_its_moment_arms():
    """A coordinate with slope 0.5 needs a massless carrier joint on the ground; a massless leaf
    body on its own ground joint looks alike but carries a muscle: its moment arm is -dL/dq,
    not dropped with the carrier's column (a regression)."""
    joint_a = {"type": "custom", "coordinates": [{"name": "a"}], "transform": [
        {"type": "rotation", "axis": [0, 0, 1], "coordinate": "a",
         "function": {"type": "linear", "slope": 0.5}}]}  # fmt: skip
    doc = {
        "name": "leaf",
        "bodies": [
            {"name": "b1", "parent": "ground", "mass": 1.0, "joint": joint_a},
            {
                "name": "lever",
                "parent": "ground",
                "placement": {"position": [0.3, 0.1, 0]},
                "joint": {"type": "revolute", "coordinates": [{"name": "lev", "axis": [0, 0, 1]}]},
            },
        ],  # fmt: skip
        "muscles": [
            _segment("m1", "ground", [0.1, 0.2, 0.05], "lever", [0.05, -0.3, 0.1]),
            _segment("m2", "ground", [0.1, 0.2, 0.05], "b1", [0.05, -0.3, 0.1]),
        ],
    }
    model = model_from_dict(doc, source="leaf.yaml")
    q = np.array([0.3, 0.2])
    arms = model.muscle_state(q).moment_arms_m
    for i in range(2):
        dq = np.eye(2)[i] * FD_STEP
        fd = -(model.segment_lengths(q + dq) - model.segment_lengths(q - dq)) / (2 * FD_STEP)
        np.testing.assert_allclose(arms[i], fd, atol=1e-8)
    assert abs(arms[model.coordinate_index("lev"), 0]) > 0.05  # [m]


def test_a_coordinate_driving_only_spline_axes():
    """A coordinate with no linear axis at all (only splines: no Pinocchio joint of its own)
    is still a posture coordinate: moment arms are -dL/dq, gravity dV/dq."""
    joint = {"type": "custom", "coordinates": [{"name": "s", "range": [-1.5, 1.5]}],
             "transform": [
                 {"type": "rotation", "axis": [0, 0, 1], "coordinate": "s", "function": CURVE},
                 {"type": "translation", "axis": [1, 0, 0], "coordinate": "s", "function": SPLINE},
                 {"type": "translation", "axis": [0, 1, 0], "coordinate": "s", "function": CURVE}]}  # fmt: skip
    doc = {
        "name": "only_splines",
        "gravity": [0.0, -G, 0.0],
        "bodies": [
            {"name": "b", "parent": "ground", "mass": 2.0, "com": [0.1, -0.2, 0.0], "joint": joint}
        ],  # fmt: skip
        "muscles": [_segment("m", "ground", [0.2, 0.1, 0.0], "b", [0.05, -0.3, 0.01])],
    }
    model = model_from_dict(doc, source="only_splines.yaml")
    assert model.coordinates == ("s",) and model.model.nq == 3  # three hidden joints
    from ergocli.statics import gravity_torques

    for s in (-0.8, 0.3, 1.1):
        q, dq = np.array([s]), np.array([FD_STEP])
        fd = -(model.segment_lengths(q + dq) - model.segment_lengths(q - dq)) / (2 * FD_STEP)
        np.testing.assert_allclose(model.muscle_state(q).moment_arms_m[0], fd, atol=1e-8)
        dv = (_potential(model, q + dq) - _potential(model, q - dq)) / (2 * FD_STEP)
        np.testing.assert_allclose(gravity_torques(model, model.new_data(), q), [dv], atol=1e-7)
