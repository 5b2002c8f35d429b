#!/usr/bin/env python3
"""Cross-check of coopdyn's generated per-arm kernels against Pinocchio (PyPI `pin`).

For every compiled-in bundled pair (`coopdyn pairs`), each arm is rebuilt in Pinocchio straight from
its URDF (joints off the path base_link -> tip_link locked at 0 with buildReducedModel, which lumps
their links as coopdyn does), placed at the pair's base_pose, and compared on random states with
`coopdyn eval`: D (crba), C (nonLinearEffects), J (LOCAL_WORLD_ALIGNED frame Jacobian), J̇q̇
(frame classical acceleration at q̈ = 0) and the tip pose. This checks the whole chain — URDF
reading, fixed-joint folding, lumping, the symbolic algorithms, emission — against an independent
library. Usage: check.py path/to/coopdyn [robots_dir]. Exit code 1 on any mismatch.
"""
import json
import math
import pathlib
import subprocess
import sys
import tomllib

import numpy as np
import pinocchio as pin

TOL = 1e-9
STATES = 200


def rpy_matrix(rpy):
    r, p, y = rpy
    return pin.rpy.rpyToMatrix(r, p, y)


def pose(entry):
    entry = entry or {}
    return rpy_matrix(entry.get("rpy", [0.0, 0.0, 0.0])), np.array(entry.get("xyz", [0.0, 0.0, 0.0]))


def arm_model(urdf, base_link, tip_link, gravity_world, base_rot):
    full = pin.buildModelFromUrdf(str(urdf))
    tip = full.getFrameId(tip_link)
    if tip >= len(full.frames):
        raise SystemExit(f"{urdf}: Pinocchio has no frame '{tip_link}'")
    path = list(full.supports[full.frames[tip].parentJoint])
    above = []
    if base_link is not None and full.existFrame(base_link):
        base_joint = full.frames[full.getFrameId(base_link)].parentJoint
        above = list(full.supports[base_joint])
    keep = [j for j in path if j not in above and j != 0]
    lock = [j for j in range(1, full.njoints) if j not in keep]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    # Pinocchio's root is the URDF root; coopdyn's arm starts at base_link, whose (fixed) pose in the
    # root frame is root_M_base. world <- root = base_pose * root_M_base^-1.
    root_M_base = pin.SE3.Identity()
    if base_link is not None and model.existFrame(base_link):
        data = model.createData()
        pin.framesForwardKinematics(model, data, pin.neutral(model))
        root_M_base = data.oMf[model.getFrameId(base_link)]
    rot = base_rot @ root_M_base.rotation.T
    xyz_shift = -rot @ root_M_base.translation
    model.gravity.linear = rot.T @ np.array(gravity_world)
    return model, rot, xyz_shift


def to_pin_q(model, q):
    """coopdyn joint angles -> Pinocchio configuration (continuous joints are (cos, sin))."""
    out = []
    for k, joint in enumerate(model.joints[1:]):
        if joint.nq == 2:
            out += [math.cos(q[k]), math.sin(q[k])]
        else:
            out.append(q[k])
    return np.array(out)


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = np.max(np.abs(b))
    diff = np.max(np.abs(a - b))
    return diff / scale if scale > 0 else diff


def main():
    exe = sys.argv[1]
    robots = pathlib.Path(sys.argv[2] if len(sys.argv) > 2 else pathlib.Path(__file__).resolve().parents[2] / "robots")
    names = [line.split("\t")[0] for line in subprocess.run([exe, "pairs"], check=True, capture_output=True, text=True).stdout.splitlines()]
    rng = np.random.default_rng(1)
    failures = 0
    checked = 0
    for name in names:
        cfg_path = robots / name / "pair.toml"
        if not cfg_path.exists():
            print(f"skip {name}: not a bundled pair")
            continue
        cfg = tomllib.loads(cfg_path.read_text())
        gravity = cfg.get("gravity", [0.0, 0.0, -9.81])
        arms = []
        for arm in cfg["arm"]:
            base_rot, base_xyz = pose(arm.get("base_pose"))
            model, rot, shift = arm_model(cfg_path.parent / arm["urdf"], arm.get("base_link"), arm["tip_link"], gravity, base_rot)
            arms.append((model, model.createData(), model.getFrameId(arm["tip_link"]), rot, base_xyz + shift))
        dofs = [m.nv for m, *_ in arms]
        states = []
        for _ in range(STATES):
            q = rng.uniform(-math.pi, math.pi, sum(dofs))
            qd = rng.uniform(-2.0, 2.0, sum(dofs))
            state = {"q": q.tolist(), "qd": qd.tolist()}
            if cfg.get("base", {}).get("kind", "fixed") != "fixed":
                # A moving base (SPEC.md §6) at the identity, at rest: the arms' world values are
                # then their mounts' (base_pose in the base frame), C the fixed-base bias.
                m = 3 if cfg.get("planar", False) else 6
                state.update({"base_p": [0.0, 0.0, 0.0], "base_R": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "base_v": [0.0] * m})
            states.append(state)
        out = subprocess.run([exe, "eval", "--pair", name], input=json.dumps({"states": states}), check=True, capture_output=True, text=True)
        result = json.loads(out.stdout)
        if result["n"] != dofs:
            print(f"FAIL {name}: coopdyn joint counts {result['n']} vs Pinocchio {dofs}")
            failures += 1
            continue
        worst = {}
        for state, got in zip(states, result["states"]):
            at = 0
            for i, (model, data, tip, rot, xyz) in enumerate(arms):
                n = dofs[i]
                q = to_pin_q(model, state["q"][at:at + n])
                v = np.array(state["qd"][at:at + n])
                at += n
                a = got["arms"][i]
                D = pin.crba(model, data, q)
                D = np.triu(D) + np.triu(D, 1).T
                C = pin.nonLinearEffects(model, data, q, v)
                pin.forwardKinematics(model, data, q, v, np.zeros(n))
                pin.computeJointJacobians(model, data, q)
                pin.updateFramePlacements(model, data)
                J = pin.getFrameJacobian(model, data, tip, pin.LOCAL_WORLD_ALIGNED)
                acc = pin.getFrameClassicalAcceleration(model, data, tip, pin.LOCAL_WORLD_ALIGNED)
                X = np.zeros((6, 6))
                X[:3, :3] = rot
                X[3:, 3:] = rot
                oMf = data.oMf[tip]
                checks = {
                    "D": (a["D"], D),
                    "C": (a["C"], C),
                    "J": (a["J"], X @ J),
                    "Jdot_qd": (a["Jdot_qd"], X @ np.concatenate([acc.linear, acc.angular])),
                    "tip_p": (a["tip_p"], rot @ oMf.translation + xyz),
                    "tip_R": (a["tip_R"], rot @ oMf.rotation),
                }
                for key, (mine, theirs) in checks.items():
                    e = rel(mine, theirs)
                    k = (i, key)
                    worst[k] = max(worst.get(k, 0.0), e)
        for (i, key), e in sorted(worst.items()):
            checked += 1
            status = "ok  " if e <= TOL else "FAIL"
            if e > TOL:
                failures += 1
            print(f"{status} {name} arm {i + 1} {key:8s} max relative error {e:.2e} over {STATES} states")
    print(f"{checked - failures} passed, {failures} failed")
    sys.exit(1 if failures or checked == 0 else 0)


if __name__ == "__main__":
    main()
