"""Benchmark: the analytic inverse kinematics against PyBullet's ``calculateInverseKinematics``.

``python bench/ik.py [--n N] [--repeat R] [--seed S] [--n-pybullet M]``

Targets are random top-down tool poses near the tower and the feeder: x in [-0.3, 0.15],
y in [0.2, 0.4], z in [0.0, 0.3] (m), yaw in [-pi, pi], drawn with ``numpy.random.default_rng(seed)``;
only those :func:`jenga_gym.kinematics.inverse_kinematics` accepts within the default limits are kept.

Measured, each over ``R`` repeats (the median rate is the table's; the best is shown beside it):

1. analytic IK, one call per target (a Python loop over tuples of floats, scalar yaw);
2. analytic IK, one call on the (N, 3) batch with a per-target yaw array;
3. PyBullet's ``calculateInverseKinematics`` on the generated URDF (DIRECT mode), one call per
   target on the first M targets, with the top-down orientation at the analytic solution's
   heading and the joint limits / ranges / rest poses (middle of the limits) of ``ArmSpec``;
   once with PyBullet's defaults (maxNumIterations 20, residualThreshold 1e-4) and once with
   maxNumIterations 100, residualThreshold 1e-10. The arm rests at the rest pose, which is the
   solver's starting point for every call.

Errors come from :func:`jenga_gym.kinematics.forward_kinematics` of the returned joint angles
(the URDF joints are the report's q): tool-tip position error (m) and tool orientation error
(rotation angle between the reached and the asked tool frame, rad). Ratios are the point;
absolute rates drift with machine load.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time

from common import machine_info, quiet_stdout  # also puts the checkout on sys.path

with quiet_stdout():
    import pybullet as p  # its build banner goes to fd 1 on import

import numpy as np

from jenga_gym.kinematics import (
    ArmSpec,
    UnreachableError,
    forward_kinematics,
    inverse_kinematics,
    tool_yaw,
    within_limits,
)
from jenga_gym.sim.arm import TOOL_LINK_INDEX  # the `tool` link = DH frame E
from jenga_gym.urdf import TOOL_LINK, arm_urdf, urdf_file

PACKAGES = ("numpy", "pybullet")  # versions on the report's first line
BOX_LO = np.array([-0.3, 0.2, 0.0])
BOX_HI = np.array([0.15, 0.4, 0.3])
PYBULLET_SETTINGS = (
    ("default", {}),  # maxNumIterations 20, residualThreshold 1e-4 (PyBullet's defaults)
    ("iter100/1e-10", {"maxNumIterations": 100, "residualThreshold": 1e-10}),
)


def make_targets(n: int, seed: int, spec: ArmSpec) -> tuple[np.ndarray, np.ndarray, int]:
    """n accepted targets (positions (n, 3), yaws (n,)) and how many candidates were drawn."""
    rng = np.random.default_rng(seed)
    pos, yaw, drawn = [], [], 0
    while len(pos) < n:
        m = max(1024, 2 * (n - len(pos)))
        cand = rng.uniform(BOX_LO, BOX_HI, size=(m, 3))
        cyaw = rng.uniform(-math.pi, math.pi, size=m)
        for c, y in zip(cand.tolist(), cyaw.tolist(), strict=True):
            drawn += 1
            try:
                inverse_kinematics(tuple(c), y, spec=spec)
            except UnreachableError:
                continue
            pos.append(c)
            yaw.append(y)
            if len(pos) == n:
                break
    return np.array(pos), np.array(yaw), drawn


def timed(fn, repeat: int) -> list[float]:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return times


def rot_z(psi: np.ndarray) -> np.ndarray:
    c, s = np.cos(psi), np.sin(psi)
    R = np.zeros(psi.shape + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1], R[..., 2, 2] = c, -s, s, c, 1.0
    return R


def rotation_error(R_reached: np.ndarray, R_target: np.ndarray) -> np.ndarray:
    """Angle (rad) of R_target^T R_reached, robust near 0 (atan2 of sin and cos)."""
    E = np.swapaxes(R_target, -1, -2) @ R_reached
    v = np.stack([E[..., 2, 1] - E[..., 1, 2], E[..., 0, 2] - E[..., 2, 0], E[..., 1, 0] - E[..., 0, 1]], -1)
    cos = 0.5 * (np.trace(E, axis1=-2, axis2=-1) - 1.0)
    return np.arctan2(0.5 * np.linalg.norm(v, axis=-1), cos)


def errors(q: np.ndarray, pos: np.ndarray, psi: np.ndarray, spec: ArmSpec) -> tuple[np.ndarray, np.ndarray]:
    T = forward_kinematics(q, spec)
    return np.linalg.norm(T[:, :3, 3] - pos, axis=-1), rotation_error(T[:, :3, :3], rot_z(psi))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="targets for the analytic IK (default 100000)")
    ap.add_argument("--repeat", type=int, default=5, help="timing repeats (default 5)")
    ap.add_argument("--seed", type=int, default=0, help="numpy default_rng seed (default 0)")
    ap.add_argument("--n-pybullet", type=int, default=2000, help="targets for PyBullet (default 2000)")
    args = ap.parse_args(argv)
    if args.n < 1 or args.repeat < 1 or args.n_pybullet < 1:
        ap.error("--n, --repeat and --n-pybullet must be >= 1")
    spec = ArmSpec()
    t_start = time.perf_counter()

    print(machine_info(PACKAGES))
    pos, yaw, drawn = make_targets(args.n, args.seed, spec)
    n = len(pos)
    print(
        f"targets: {n} accepted of {drawn} drawn (seed {args.seed}); box x [-0.3, 0.15] y [0.2, 0.4] "
        f"z [0, 0.3] m, yaw [-pi, pi]; repeats {args.repeat}"
    )

    # 1. Analytic, one call at a time.
    singles = [tuple(c) for c in pos.tolist()]
    yaws = yaw.tolist()
    pairs = list(zip(singles, yaws, strict=True))
    ik = inverse_kinematics

    def single_loop():
        for c, y in pairs:
            ik(c, y)

    single_loop()  # warm-up
    t_single = timed(single_loop, args.repeat)
    q_single = np.array([ik(c, y) for c, y in pairs])

    # 2. Analytic, batched.
    ik(pos, yaw)  # warm-up
    t_batch = timed(lambda: ik(pos, yaw), args.repeat)
    q_batch = ik(pos, yaw)
    if not np.array_equal(q_single, q_batch):
        print(f"note: single and batch paths differ by up to {np.max(np.abs(q_single - q_batch)):.3g} rad")
    psi = tool_yaw(q_batch)  # the heading the analytic solution reaches (yaw, or yaw + 180 deg folded)
    pos_err_a, rot_err_a = errors(q_batch, pos, psi, spec)

    # 3. PyBullet.
    m = min(args.n_pybullet, n)
    client = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(str(urdf_file(arm_urdf(spec))), useFixedBase=True, physicsClientId=client)
        n_joints = p.getNumJoints(body, physicsClientId=client)
        assert p.getJointInfo(body, TOOL_LINK_INDEX, physicsClientId=client)[12].decode() == TOOL_LINK
        lower, upper = list(spec.q_min), list(spec.q_max)
        ranges = [hi - lo for lo, hi in zip(lower, upper, strict=True)]
        rest = [0.5 * (lo + hi) for lo, hi in zip(lower, upper, strict=True)]
        for j in range(5):
            p.resetJointState(body, j, rest[j], physicsClientId=client)
        # Sanity check: PyBullet's tool frame at an analytic solution equals forward_kinematics.
        for j in range(5):
            p.resetJointState(body, j, float(q_batch[0, j]), physicsClientId=client)
        frame = p.getLinkState(body, TOOL_LINK_INDEX, computeForwardKinematics=True, physicsClientId=client)[4]
        urdf_dev = float(np.linalg.norm(np.array(frame) - forward_kinematics(q_batch[0], spec)[:3, 3]))
        for j in range(5):
            p.resetJointState(body, j, rest[j], physicsClientId=client)

        pb_targets = [(tuple(c), p.getQuaternionFromEuler((0.0, 0.0, float(h))))
                      for c, h in zip(pos[:m].tolist(), psi[:m], strict=True)]
        calc = p.calculateInverseKinematics
        pb_rows = []
        for label, extra in PYBULLET_SETTINGS:
            kwargs = dict(lowerLimits=lower, upperLimits=upper, jointRanges=ranges, restPoses=rest,
                          physicsClientId=client, **extra)

            def pb_loop(kwargs=kwargs):
                out = []
                for c, quat in pb_targets:
                    out.append(calc(body, TOOL_LINK_INDEX, c, quat, **kwargs))
                return out

            q_pb = np.array(pb_loop())  # warm-up, and the solutions (the arm's state never changes)
            t_pb = timed(pb_loop, args.repeat)
            pe, re = errors(q_pb, pos[:m], psi[:m], spec)
            in_lim = float(np.mean(within_limits(q_pb, spec)))
            pb_rows.append((label, extra, t_pb, pe, re, in_lim))
    finally:
        p.disconnect(client)

    # Table.
    def rate(times, count):
        return count / statistics.median(times), count / min(times)

    ref = rate(pb_rows[0][2], m)[0]
    rows = [
        ("analytic, single call", n, *rate(t_single, n), pos_err_a, rot_err_a, 1.0),
        ("analytic, batched (1 call)", n, *rate(t_batch, n), pos_err_a, rot_err_a, 1.0),
    ]
    for label, _, t_pb, pe, re, in_lim in pb_rows:
        rows.append((f"PyBullet {label}", m, *rate(t_pb, m), pe, re, in_lim))

    print(f"PyBullet: {n_joints} joints, tool link {TOOL_LINK_INDEX}; URDF tool frame vs forward_kinematics: "
          f"{urdf_dev:.2e} m")
    print("PyBullet settings: lowerLimits/upperLimits = ArmSpec limits, jointRanges = upper - lower, "
          "restPoses = middle of the limits (also the start state), targetOrientation = Rz(tool_yaw(q_analytic))")
    for label, extra, *_ in pb_rows:
        desc = (", ".join(f"{k}={v:g}" for k, v in extra.items())
                or "maxNumIterations=20, residualThreshold=1e-4 (PyBullet defaults)")
        print(f"  PyBullet {label}: {desc}")
    print()
    header = (f"{'method':<28} {'targets':>7} {'solves/s':>11} {'(best)':>11} {'x PB dflt':>9} "
              f"{'pos max m':>9} {'pos med m':>9} {'rot max':>8} {'rot med':>8} {'in lim':>6}")
    print(header)
    print("-" * len(header))
    for label, count, med, best, pe, re, in_lim in rows:
        print(f"{label:<28} {count:>7} {med:>11,.0f} {best:>11,.0f} {med / ref:>9.1f} "
              f"{pe.max():>9.2e} {np.median(pe):>9.2e} {re.max():>8.1e} {np.median(re):>8.1e} {in_lim:>6.1%}")
    print()
    print("solves/s: median of the repeats (best beside it); x PB dflt: ratio of median rates to PyBullet default; "
          "rot: tool orientation error (rad); in lim: solutions within the joint limits.")
    single_ratio = rows[0][2] / ref
    batch_rate = rows[1][2]
    max_err = float(pos_err_a.max())
    print(f"aims: single call >= 50x PyBullet: {single_ratio:.1f}x {'met' if single_ratio >= 50 else 'NOT met'}; "
          f"batched >= 1 M solves/s: {batch_rate / 1e6:.2f} M {'met' if batch_rate >= 1e6 else 'NOT met'}; "
          f"analytic error < 1e-9 m: {max_err:.1e} m {'met' if max_err < 1e-9 else 'NOT met'}")
    print(f"total time {time.perf_counter() - t_start:.1f} s")


if __name__ == "__main__":
    sys.exit(main())
