"""Re-derive every numeric result of the kinematics report and set it beside what the report printed.

Run ``python -m jenga_gym.report`` (add ``--plots DIR`` to also write the figures). The report is the
student kinematics report the arm comes from (not part of this repository); its errors are listed
and numbered in ``docs/report_errata.md``, "Errata of the report". Every comparison below is a :class:`Row`:
the value computed here (SI: metres, radians), the value the report printed (converted to SI), and
a verdict:

* ``✓``            agrees within the printed rounding;
* ``✗ erratum N``  differs, and erratum N of docs/report_errata.md explains why;
* ``⚠ erratum N``  the printed number is right but erratum N applies to it (e.g. below the table);
* ``✗ unexplained`` / ``? erratum N not reproduced`` mean the code or the tables below are wrong.

The computation (:func:`fk_results`, :func:`ik_results`, :func:`vertex_results`,
:func:`report_rows`) returns plain data; :func:`main` only formats it.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from jenga_gym.kinematics import (
    JOINT_NAMES,
    ArmSpec,
    forward_kinematics,
    frame_yaw,
    inverse_kinematics,
    within_limits,
)
from jenga_gym.tower import TowerLayout

__all__ = [
    "Row",
    "FKResult",
    "IKResult",
    "VertexResult",
    "VERTICES",
    "REPORTED_FK",
    "REPORTED_IK",
    "REPORTED_VERTEX_IK",
    "REPORTED_PARAMETERS",
    "KNOWN_DISCREPANCIES",
    "ERRATA_NOTES",
    "SPEC",
    "limit_failures",
    "fk_results",
    "ik_results",
    "vertex_results",
    "report_rows",
    "format_report",
    "main",
]

# The report's arm with the resolved lengths and the default (section 2.6.2) joint limits.
SPEC = ArmSpec()
d1, d2, d3, d4, d5 = SPEC.lengths  # 0.15, 0.20, 0.25, 0.10, 0.05 m (docs/report_errata.md)
_S2, _S3 = math.sqrt(2.0), math.sqrt(3.0)

# Printed-rounding tolerances. Angles printed with 4 decimals carry the report's own rounding of
# intermediate values, so they get 6e-4 deg rather than a strict half unit of the last digit.
_ANGLE_TOL_4DP = math.radians(6e-4)
_EXACT_TOL = 1e-9  # symbolic results (in d1..d5) substituted exactly


def _tolerance(unit: str, decimals: int | None) -> float:
    """Half a unit of the last printed digit (SI), floored at 6e-4 deg for angles."""
    if decimals is None:
        return _EXACT_TOL
    half = 0.5 * 10.0 ** (-decimals)
    if unit == "rad":
        return max(math.radians(half), _ANGLE_TOL_4DP)
    return half


# ---------------------------------------------------------------------------------------------
# What the report printed. Angles in degrees and positions in metres exactly as printed; symbolic
# results are written in the report's own symbols (d1..d5 above), i.e. substituted exactly.
# ---------------------------------------------------------------------------------------------

#: Section 2.4: the configurations (deg), the MATLAB matrices TE0_config* and the hand-derived
#: position r_OE and rotation R (all symbolic in d_i, hence exact: decimals None).
REPORTED_FK: dict[str, dict] = {
    "zero": {
        "q_deg": (0, 0, 0, 0, 0),
        "T": ((0, -1, 0, 0), (0, 0, -1, d2 + d3 + d4 + d5), (1, 0, 0, d1), (0, 0, 0, 1)),
        "hand_p": (0, d2 + d3 + d4 + d5, d1),
        "hand_R": ((0, -1, 0), (0, 0, -1), (1, 0, 0)),
    },
    "config1": {
        "q_deg": (30, 0, 0, -90, 0),
        "T": (
            (-1 / 2, -_S3 / 2, 0, -d2 / 2 - d3 / 2),
            (_S3 / 2, -1 / 2, 0, _S3 * (d2 + d3) / 2),
            (0, 0, 1, d1 - d4 - d5),
            (0, 0, 0, 1),
        ),
        # The hand-derived r_OE has z = d1 (erratum 4); the matrix right after it has d1 - d4 - d5.
        "hand_p": (-(d2 + d3) * 0.5, (d2 + d3) * _S3 / 2, d1),
        "hand_R": ((-0.5, -_S3 / 2, 0), (_S3 / 2, -0.5, 0), (0, 0, 1)),
    },
    "config2": {
        "q_deg": (0, 45, -90, -45, 90),
        "T": (
            (1, 0, 0, 0),
            (0, 1, 0, _S2 * d2 / 2 + _S2 * d3 / 2),
            (0, 0, 1, d1 - d4 - d5 + _S2 * d2 / 2 - _S2 * d3 / 2),
            (0, 0, 0, 1),
        ),
        "hand_p": (0, (d2 + d3) * _S2 / 2, d1 + (d2 - d3) * _S2 / 2 - d4 - d5),
        "hand_R": ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
    },
}

#: Section 3.2: the configuration each IK check starts from (deg), the position the report printed
#: for it (m), and the printed IK output "Q20" (deg). ``*_decimals`` give the printed precision
#: (None = exact/symbolic). The home and configuration-1 outputs are swapped (erratum 5).
REPORTED_IK: dict[str, dict] = {
    "home": {
        "q_deg": (0, 0, 0, -90, 0),
        "p": (0.0, d2 + d3, d1 - d4 - d5),  # printed as (0, d2 + d3, d1 - d4 - d5) = (0, 0.45, 0)
        "p_decimals": (None, None, None),
        "q_out_deg": (30.0000, 0.0000, 0, -90.0000, 0),
        "q_out_decimals": (4, 4, 0, 4, 0),
    },
    "config1": {
        "q_deg": (30, 0, 0, -90, 0),
        "p": (-0.225, 0.3897, 0.0),
        "p_decimals": (4, 4, 4),
        "q_out_deg": (0, 0.0000, 0, -90.0000, 0),
        "q_out_decimals": (0, 4, 0, 4, 0),
    },
    "config2": {
        "q_deg": (0, 45, -90, -45, 90),
        "p": (0.0, 0.3182, -0.0354),
        "p_decimals": (4, 4, 4),
        # q5 = 0, not 90: the report's IK fixes q5 = 0 by design (said so in the report).
        "q_out_deg": (0, 45, -90, -45, 0),
        "q_out_decimals": (0, 0, 0, 0, 0),
    },
}

#: Section 3.3: the tower's vertices (m).
VERTICES: dict[str, tuple[float, float, float]] = {
    "v1": (0.0, 0.25, 0.0),
    "v2": (0.0, 0.325, 0.0),
    "v3": (0.075, 0.25, 0.0),
    "v4": (0.075, 0.325, 0.0),
    "v5": (0.0, 0.25, 0.27),
    "v6": (0.0, 0.325, 0.27),
    "v7": (0.075, 0.25, 0.27),
    "v8": (0.075, 0.325, 0.27),
}

#: Section 3.3: the printed IK solutions q1..q5 (deg, 4 decimals), keyed (vertex, elbow).
REPORTED_VERTEX_IK: dict[tuple[str, str], tuple[float, ...]] = {
    ("v1", "up"): (0, -66.4218, 113.5772, -137.1564, 0),
    ("v2", "up"): (0, -50.2512, 88.2092, -127.9580, 0),
    ("v3", "up"): (-16.6992, -64.0868, 110.1055, -136.0187, 0),
    ("v4", "up"): (-12.9946, -48.3016, 84.9802, -126.6786, 0),
    ("v5", "up"): (0, 7.2925, 70.7919, -168.0844, 0),
    ("v6", "up"): (0, 17.1137, 40.5138, -147.6275, 0),
    ("v7", "up"): (-16.6992, 8.0666, -67.3407, -165.4073, 0),
    ("v8", "up"): (-12.9946, 19.3354, 35.2641, -144.5994, 0),
    ("v1", "down"): (0, 66.4218, -113.5772, -42.8436, 0),
    ("v2", "down"): (0, 50.2512, -88.2092, -52.0420, 0),
    ("v3", "down"): (-16.6992, 64.0868, -110.1055, 43.9813, 0),
    ("v4", "down"): (-12.9946, 48.3016, -84.9802, 53.3214, 0),
    ("v5", "down"): (0, 87.1127, -70.7919, -106.3208, 0),
    ("v6", "down"): (0, 62.3238, -40.5138, -111.8100, 0),
    ("v7", "down"): (-16.6992, 83.8738, -67.3407, -106.5331, 0),
    ("v8", "down"): (-12.9946, 58.6445, -35.2641, -113.3805, 0),
}
#: The report's claims about them: "All the solutions for elbow-down manifold fall within the
#: joint limitations ... The elbow-up manifold solutions are invalid due to negative values of q2."
REPORTED_VERTEX_CLAIMS = {"down_within_limits": True, "up_within_limits": False, "up_fails_on": "q2 < 0"}

#: Sections 2.5, 2.6 and Table 2: parameters the report states as numbers (SI).
#: Value, printed decimals, the value the rest of the report requires (docs/report_errata.md).
REPORTED_PARAMETERS: dict[tuple[str, str], tuple[float, int, float]] = {
    # (where, what): (printed (m), printed decimals, required (m))
    ("Table 2", "d2"): (0.15, 2, d2),
    ("Table 2", "d3"): (0.20, 2, d3),
    ("2.6.1", "sweep d2 + d3"): (0.35, 2, d2 + d3),
    ("2.6.1", "tower height"): (0.13, 2, TowerLayout().height),
    ("2.5", "tower centre x"): (0.0, 2, TowerLayout().center[0]),
    ("2.5", "tower centre y"): (0.2, 2, TowerLayout().center[1]),
}

#: Printed values that are wrong, keyed (section, case, quantity) -> erratum number (docs/report_errata.md).
KNOWN_DISCREPANCIES: dict[tuple[str, str, str], int] = {
    ("param", "Table 2", "d2"): 1,
    ("param", "Table 2", "d3"): 1,
    ("param", "2.6.1", "sweep d2 + d3"): 1,
    ("param", "2.6.1", "tower height"): 9,
    ("param", "2.5", "tower centre x"): 9,
    ("param", "2.5", "tower centre y"): 9,
    ("fk", "config1 hand", "p_z"): 4,
    # Home and configuration 1 IK outputs are swapped; from the rounded printed position the
    # singular configuration 1 also moves q2..q4 by up to 0.8 deg.
    ("ik", "home", "q1"): 5,
    ("ik", "home (printed p)", "q1"): 5,
    ("ik", "config1", "q1"): 5,
    ("ik", "config1 (printed p)", "q1"): 5,
    ("ik", "config1 (printed p)", "q2"): 5,
    ("ik", "config1 (printed p)", "q3"): 5,
    ("ik", "config1 (printed p)", "q4"): 5,
    ("vertex", "v1 down", "q3"): 6,
    ("vertex", "v1 up", "q3"): 6,
    ("vertex", "v3 down", "q4"): 6,
    ("vertex", "v4 down", "q4"): 6,
    ("vertex", "v7 up", "q3"): 6,
    ("vertex", "v5 up", "fails on q2 < 0"): 7,
    ("vertex", "v6 up", "fails on q2 < 0"): 7,
    ("vertex", "v7 up", "fails on q2 < 0"): 7,
    ("vertex", "v8 up", "fails on q2 < 0"): 7,
}

#: Printed values that are numerically right but carry an erratum -> (number, why).
ERRATA_NOTES: dict[tuple[str, str, str], tuple[int, str]] = {
    ("fk", "config2", "T[3,4]"): (10, "tool below the table"),
    ("fk", "config2 hand", "p_z"): (10, "tool below the table"),
    ("ik", "config2", "p_z"): (10, "tool below the table"),
    ("ik", "home", "within limits"): (5, "stretched-arm singularity q3 = 0, outside the limits"),
    ("ik", "config1", "within limits"): (5, "stretched-arm singularity q3 = 0, outside the limits"),
}


# ---------------------------------------------------------------------------------------------
# Computation
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Row:
    """One computed value beside the value the report printed.

    :param section: "param", "fk", "ik" or "vertex"
    :param case: which configuration / target, e.g. "config1", "v3 down"
    :param quantity: e.g. "q3", "p_z", "T[3,4]", "within limits"
    :param unit: "m", "rad", "1" (dimensionless) or "bool"
    :param computed: this module's value (SI)
    :param reported: the report's value (SI), None if the report printed nothing to compare
    :param tolerance: agreement needed to match (SI), from the printed rounding
    :param erratum: number of the erratum (docs/report_errata.md) that applies, or None
    :param note: why the erratum applies when the printed value itself is right
    """

    section: str
    case: str
    quantity: str
    unit: str
    computed: float | bool
    reported: float | bool | None
    tolerance: float
    erratum: int | None = None
    note: str = ""

    @property
    def match(self) -> bool | None:
        """Whether the report agrees (None when it printed nothing to compare)."""
        if self.reported is None:
            return None
        if self.unit == "bool":
            return bool(self.computed) == bool(self.reported)
        return abs(float(self.computed) - float(self.reported)) <= self.tolerance

    @property
    def status(self) -> str:
        """The verdict: "ok"; "erratum" (wrong, explained); "note" (right, an erratum applies);
        "unexplained" (wrong, no erratum); "not reproduced" (an expected erratum did not show)."""
        key = (self.section, self.case, self.quantity)
        if self.match is False:
            return "erratum" if key in KNOWN_DISCREPANCIES else "unexplained"
        if key in KNOWN_DISCREPANCIES:
            return "not reproduced"
        return "note" if key in ERRATA_NOTES else "ok"

    def marker(self, ascii_only: bool = False) -> str:
        """The verdict as printed: "✓", "✗ erratum 6", "⚠ erratum 10", ..."""
        tick, cross, warn = ("ok", "x", "!") if ascii_only else ("✓", "✗", "⚠")
        status = self.status
        if status == "erratum":
            return f"{cross} erratum {self.erratum}"
        if status == "unexplained":
            return f"{cross} unexplained"
        if status == "not reproduced":
            return f"? erratum {self.erratum} not reproduced"
        if status == "note":
            return f"{warn} erratum {self.erratum}"
        return tick if self.match else ""


def _row(section: str, case: str, quantity: str, unit: str, computed, reported, decimals: int | None) -> Row:
    key = (section, case, quantity)
    erratum = KNOWN_DISCREPANCIES.get(key)
    note = ""
    if key in ERRATA_NOTES:
        erratum, note = ERRATA_NOTES[key]
    tol = 0.0 if unit == "bool" else _tolerance(unit, decimals)
    if unit != "bool":
        computed = float(computed)
        reported = None if reported is None else float(reported)
    return Row(section, case, quantity, unit, computed, reported, tol, erratum, note)


def limit_failures(q: Sequence[float], spec: ArmSpec | None = None, tol: float = 1e-9) -> tuple[str, ...]:
    """The joint limits a configuration breaks, e.g. ("q2 < 0", "q3 > -15") (limits in deg).

    :param q: joint angles (rad)
    :param spec: the arm; default the report's
    """
    s = spec or SPEC
    failures = []
    for name, value, lo, hi in zip(JOINT_NAMES, q, s.q_min, s.q_max, strict=True):
        if value < lo - tol:
            failures.append(f"{name} < {math.degrees(lo):g}")
        elif value > hi + tol:
            failures.append(f"{name} > {math.degrees(hi):g}")
    return tuple(failures)


@dataclass(frozen=True)
class FKResult:
    """Forward kinematics of one of the report's configurations.

    :param name: "zero", "config1" or "config2"
    :param q: joint angles (rad)
    :param T: computed tool pose T_0E (4x4, metres)
    :param reported_T: the report's MATLAB matrix TE0_config*, lengths substituted
    :param reported_hand_p: the report's hand-derived r_OE (m)
    :param reported_hand_R: the report's hand-derived R_0E
    """

    name: str
    q: np.ndarray
    T: np.ndarray
    reported_T: np.ndarray
    reported_hand_p: np.ndarray
    reported_hand_R: np.ndarray


def fk_results() -> list[FKResult]:
    """FK of the zero configuration and configurations 1 and 2 (report section 2.4)."""
    results = []
    for name, rep in REPORTED_FK.items():
        q = np.radians(rep["q_deg"])
        results.append(
            FKResult(
                name=name,
                q=q,
                T=forward_kinematics(q, SPEC),
                reported_T=np.array(rep["T"], dtype=float),
                reported_hand_p=np.array(rep["hand_p"], dtype=float),
                reported_hand_R=np.array(rep["hand_R"], dtype=float),
            )
        )
    return results


@dataclass(frozen=True)
class IKResult:
    """The report's IK check of one configuration (section 3.2): elbow down, q5 = 0.

    :param name: "home", "config1" or "config2"
    :param q_config: the configuration the check starts from (rad)
    :param position: its exact tool position from FK (m)
    :param printed_position: the position the report printed and fed to its IK (m)
    :param q: IK of ``position`` (rad), limits not enforced
    :param q_from_printed: IK of ``printed_position`` (rad)
    :param within_limits: whether ``q`` lies within the default joint limits
    :param failures: the limits ``q`` breaks
    :param reported_q: the report's printed IK output (rad)
    """

    name: str
    q_config: np.ndarray
    position: np.ndarray
    printed_position: np.ndarray
    q: np.ndarray
    q_from_printed: np.ndarray
    within_limits: bool
    failures: tuple[str, ...]
    reported_q: np.ndarray


def ik_results() -> list[IKResult]:
    """IK (elbow down, q5 = 0) of home, configuration 1 and configuration 2 (report section 3.2).

    Home and configuration 1 are on the stretched-arm singularity q3 = 0, outside the limits, so
    the limits are reported, not enforced.
    """
    results = []
    for name, rep in REPORTED_IK.items():
        q_config = np.radians(rep["q_deg"])
        position = forward_kinematics(q_config, SPEC)[:3, 3]
        printed = np.array(rep["p"], dtype=float)
        q = inverse_kinematics(position, yaw=None, elbow="down", spec=SPEC, check_limits=False)
        q_printed = inverse_kinematics(printed, yaw=None, elbow="down", spec=SPEC, check_limits=False)
        results.append(
            IKResult(
                name=name,
                q_config=q_config,
                position=position,
                printed_position=printed,
                q=q,
                q_from_printed=q_printed,
                within_limits=bool(within_limits(q, SPEC)),
                failures=limit_failures(q),
                reported_q=np.radians(rep["q_out_deg"]),
            )
        )
    return results


@dataclass(frozen=True)
class VertexResult:
    """Top-down IK (q5 = 0) of one tower vertex on one elbow manifold (report section 3.3).

    :param vertex: "v1" .. "v8"
    :param elbow: "down" or "up"
    :param position: the vertex (m)
    :param q: the solution (rad), limits not enforced
    :param within_limits: whether it lies within the default joint limits
    :param failures: the limits it breaks, e.g. ("q2 < 0", "q3 > -15")
    :param reported_q: the report's printed solution (rad)
    """

    vertex: str
    elbow: str
    position: np.ndarray
    q: np.ndarray
    within_limits: bool
    failures: tuple[str, ...]
    reported_q: np.ndarray


def vertex_results() -> list[VertexResult]:
    """Elbow-up and elbow-down IK of the 8 tower vertices with their joint-limit feasibility."""
    results = []
    for elbow in ("up", "down"):  # the report's order
        for name, p in VERTICES.items():
            q = inverse_kinematics(np.array(p), yaw=None, elbow=elbow, spec=SPEC, check_limits=False)
            results.append(
                VertexResult(
                    vertex=name,
                    elbow=elbow,
                    position=np.array(p),
                    q=q,
                    within_limits=bool(within_limits(q, SPEC)),
                    failures=limit_failures(q),
                    reported_q=np.radians(REPORTED_VERTEX_IK[(name, elbow)]),
                )
            )
    return results


def report_rows() -> list[Row]:
    """Every comparison of the report, in the order it is printed."""
    rows: list[Row] = []
    for (where, quantity), (printed, decimals, required) in REPORTED_PARAMETERS.items():
        rows.append(_row("param", where, quantity, "m", required, printed, decimals))

    for fk in fk_results():
        for i in range(3):  # the last row (0 0 0 1) is trivially right
            for j in range(4):
                rows.append(_row("fk", fk.name, f"T[{i + 1},{j + 1}]", "m" if j == 3 else "1", fk.T[i, j],
                                 fk.reported_T[i, j], None))
        for axis, value, rep in zip("xyz", fk.T[:3, 3], fk.reported_hand_p, strict=True):
            rows.append(_row("fk", f"{fk.name} hand", f"p_{axis}", "m", value, rep, None))
        for i in range(3):
            for j in range(3):
                rows.append(_row("fk", f"{fk.name} hand", f"R[{i + 1},{j + 1}]", "1", fk.T[i, j],
                                 fk.reported_hand_R[i, j], None))

    for ik in ik_results():
        rep = REPORTED_IK[ik.name]
        for axis, value, printed, dec in zip("xyz", ik.position, ik.printed_position, rep["p_decimals"], strict=True):
            rows.append(_row("ik", ik.name, f"p_{axis}", "m", value, printed, dec))
        for case, q in ((ik.name, ik.q), (f"{ik.name} (printed p)", ik.q_from_printed)):
            for k, joint in enumerate(JOINT_NAMES):
                rows.append(_row("ik", case, joint, "rad", q[k], ik.reported_q[k], rep["q_out_decimals"][k]))
        rows.append(_row("ik", ik.name, "within limits", "bool", ik.within_limits, None, None))

    for vr in vertex_results():
        case = f"{vr.vertex} {vr.elbow}"
        for k, joint in enumerate(JOINT_NAMES):
            rows.append(_row("vertex", case, joint, "rad", vr.q[k], vr.reported_q[k], 4))
        claimed = REPORTED_VERTEX_CLAIMS[f"{vr.elbow}_within_limits"]
        rows.append(_row("vertex", case, "within limits", "bool", vr.within_limits, claimed, None))
        if vr.elbow == "up":
            fails_q2 = any(f.startswith("q2 <") for f in vr.failures)
            rows.append(_row("vertex", case, "fails on q2 < 0", "bool", fails_q2, True, None))
    return rows


# ---------------------------------------------------------------------------------------------
# Printing (degrees and metres)
# ---------------------------------------------------------------------------------------------


def _fmt(value: float, decimals: int, width: int = 0) -> str:
    """Fixed-point with no "-0.0000"."""
    text = f"{value:.{decimals}f}"
    if float(text) == 0.0:
        text = text.lstrip("-")
    return text.rjust(width)


def _printed(value_si: float, unit: str, decimals: int | None, width: int = 0) -> str:
    """A reported value as the report printed it (its decimals; symbolic values with 4)."""
    value = math.degrees(value_si) if unit == "rad" else value_si
    return _fmt(value, 4 if decimals is None else decimals, width)


def _vec(values: Sequence[float], decimals: int, degrees: bool = False) -> str:
    vals = [math.degrees(v) if degrees else v for v in values]
    return "(" + ", ".join(_fmt(v, decimals) for v in vals) + ")"


def _combined_marker(rows: Sequence[Row], ascii_only: bool) -> str:
    """One verdict for a group of rows: the worst one, naming the quantities it concerns."""
    flagged = [r for r in rows if r.status != "ok"]
    if not flagged:
        return rows[0].marker(ascii_only) if rows and rows[0].match else ""
    parts: dict[str, list[str]] = {}
    for r in flagged:
        parts.setdefault(r.marker(ascii_only), []).append(r.quantity)
    return "; ".join(f"{m} ({', '.join(qs)})" for m, qs in parts.items())


def format_report(ascii_only: bool = False) -> str:
    """The whole comparison as text."""
    rows = report_rows()
    by_key = {(r.section, r.case, r.quantity): r for r in rows}
    out: list[str] = []
    add = out.append
    line = "=" * 100

    add(line)
    add("The student kinematics report re-derived and checked against its errata (docs/report_errata.md)")
    add(f"arm: d1..d5 = {', '.join(_fmt(v, 2) for v in SPEC.lengths)} m; default limits (deg) "
        + ", ".join(f"{n} [{math.degrees(lo):g}, {math.degrees(hi):g}]"
                    for n, lo, hi in zip(JOINT_NAMES, SPEC.q_min, SPEC.q_max, strict=True)))
    add("verdict: ✓ matches within printed rounding, ✗ erratum N differs (docs/report_errata.md), "
        "⚠ erratum N right but flawed"
        if not ascii_only else
        "verdict: ok matches within printed rounding, x erratum N differs, ! erratum N right but flawed")
    add(line)

    add("\nParameters stated as numbers (sections 2.5, 2.6, Table 2)")
    add(f"  {'parameter':<26}{'required':>10}{'report':>10}  verdict")
    for r in (r for r in rows if r.section == "param"):
        add(f"  {r.case + ' ' + r.quantity:<26}{_fmt(r.computed, 4, 10)}{_printed(r.reported, r.unit, 2, 10)}  "
            f"{r.marker(ascii_only)}")
    add("  (Table 2 also prints q3, q4 in [-150, -15] deg; section 2.6.2's [-135, -15] is the default, "
        "Table 2 a variant.)")

    add("\nSection 2.4  Forward kinematics T_0E (rotation | position in m)")
    titles = {"zero": "Zero configuration", "config1": "Configuration 1", "config2": "Configuration 2"}
    for fk in fk_results():
        add(f"\n  {titles[fk.name]}: q = {_vec(fk.q, 0, True)} deg")
        add(f"    {'computed':<40}{'report TE0_' + fk.name.replace('zero', 'config0') + ' (MATLAB)':<40}")
        for i in range(4):
            comp = " ".join(_fmt(v, 6 if j == 3 else 4, 9) for j, v in enumerate(fk.T[i]))
            rep = " ".join(_fmt(v, 6 if j == 3 else 4, 9) for j, v in enumerate(fk.reported_T[i]))
            cells = [by_key[("fk", fk.name, f"T[{i + 1},{j + 1}]")] for j in range(4)] if i < 3 else []
            verdict = _combined_marker(cells, ascii_only) if cells else ""
            add(f"    [{comp} ]   [{rep} ]  {verdict}")
        hand = [by_key[("fk", f"{fk.name} hand", f"p_{a}")] for a in "xyz"]
        hand_R = [by_key[("fk", f"{fk.name} hand", f"R[{i},{j}]")] for i in (1, 2, 3) for j in (1, 2, 3)]
        add(f"    hand-derived r_OE: computed {_vec(fk.T[:3, 3], 6)}  report {_vec(fk.reported_hand_p, 6)}  "
            f"{_combined_marker(hand, ascii_only)}")
        add(f"    hand-derived R_0E: {_combined_marker(hand_R, ascii_only) or 'matches'}")
        if fk.name == "config1":
            yaw = math.degrees(frame_yaw(fk.T))
            add(f"    rotation = Rz({_fmt(yaw, 4)} deg): the tool points down, heading 90 + q1 - q5")
        if fk.name == "config2":
            add(f"    tool tip z = {_fmt(fk.T[2, 3], 6)} m: below the table top z = 0 (erratum 10); "
                "the report assumed the tool stays above the ground")

    add("\nSection 3.2  Inverse kinematics, elbow down, q5 = 0 (deg); limits not enforced")
    for ik in ik_results():
        rep = REPORTED_IK[ik.name]
        pos_rows = [by_key[("ik", ik.name, f"p_{a}")] for a in "xyz"]
        add(f"\n  {ik.name}: from q = {_vec(ik.q_config, 0, True)} deg")
        add(f"    position: FK {_vec(ik.position, 6)} m   report {_vec(ik.printed_position, 4)} m   "
            f"{_combined_marker(pos_rows, ascii_only)}")
        add(f"    {'joint':<7}{'IK(FK p)':>11}{'IK(printed p)':>15}{'report':>11}   verdict (FK p | printed p)")
        for k, joint in enumerate(JOINT_NAMES):
            a = by_key[("ik", ik.name, joint)]
            b = by_key[("ik", f"{ik.name} (printed p)", joint)]
            add(f"    {joint:<7}{_fmt(math.degrees(ik.q[k]), 4, 11)}{_fmt(math.degrees(ik.q_from_printed[k]), 4, 15)}"
                f"{_printed(a.reported, 'rad', rep['q_out_decimals'][k], 11)}   {a.marker(ascii_only):<14}| "
                f"{b.marker(ascii_only)}")
        lim = by_key[("ik", ik.name, "within limits")]
        feas = "yes" if ik.within_limits else "no: " + ", ".join(ik.failures)
        add(f"    within default limits: {feas}   {lim.marker(ascii_only) if lim.status == 'note' else ''}")
        if ik.name == "config2":
            add("    (q5 = 0 instead of the configuration's 90 deg: the report's IK fixes q5 = 0)")

    add("\nSection 3.3  IK at the tower vertices, q5 = 0 (deg); feasibility under the default limits")
    # Each angle cell is 10 wide plus one flag character ("*" where the printed value is wrong).
    head = f"  {'vertex':<7}{'position (m)':<23}{'elbow':<6}{'':<9}" + "".join(f"{j:>10} " for j in JOINT_NAMES)
    add(head + "  within limits")
    for vr in vertex_results():
        case = f"{vr.vertex} {vr.elbow}"
        qrows = [by_key[("vertex", case, j)] for j in JOINT_NAMES]
        lim = by_key[("vertex", case, "within limits")]
        feas = "yes" if vr.within_limits else "no: " + ", ".join(vr.failures)
        pos = _vec(vr.position, 3)
        add(f"  {vr.vertex:<7}{pos:<23}{vr.elbow:<6}{'computed':<9}"
            + "".join(_fmt(math.degrees(v), 4, 10) + " " for v in vr.q) + f"  {feas}")
        flags = "".join(
            _fmt(math.degrees(r.reported), 4, 10) + ("*" if r.status != "ok" else " ") for r in qrows
        )
        claim = "yes" if lim.reported else "no: q2 < 0"
        group = qrows + [lim] + ([by_key[("vertex", case, "fails on q2 < 0")]] if vr.elbow == "up" else [])
        add(f"  {'':<7}{'':<23}{'':<6}{'report':<9}{flags}  {claim:<33}{_combined_marker(group, ascii_only)}")
    add("  * printed value differs from the computed one.")
    add("  Report: 'All the solutions for elbow-down manifold fall within the joint limitations' - true for the")
    add("  computed solutions (its own printed q4 of v3, v4 would violate q4 <= -15). 'The elbow-up manifold solutions")
    add("  are invalid due to negative values of q2' - true for v1..v4 only; v5..v8 have q2 > 0 and fail on q3, q4.")
    t2 = ArmSpec.table2()
    same = all(bool(within_limits(vr.q, t2)) == vr.within_limits for vr in vertex_results())
    add("  With Table 2's limits (q3, q4 down to -150 deg) the feasibility verdicts "
        f"{'are the same' if same else 'change'}.")

    bad = [r for r in rows if r.status in ("unexplained", "not reproduced")]
    n_cmp = sum(r.match is not None for r in rows)
    n_err = sum(r.status == "erratum" for r in rows)
    add("\n" + line)
    add(f"{n_cmp} comparisons: {n_cmp - n_err - len(bad)} agree, {n_err} wrong in the report (explained by "
        f"errata {sorted({r.erratum for r in rows if r.status == 'erratum'})} of docs/report_errata.md), "
        f"{len(bad)} unexplained")
    for r in bad:
        add(f"  {r.marker(ascii_only)}: {r.section} {r.case} {r.quantity}: computed {r.computed} "
            f"vs report {r.reported}")
    return "\n".join(text.rstrip() for text in out)


def _can_encode(text: str) -> bool:
    try:
        text.encode(sys.stdout.encoding or "ascii")
    except (UnicodeEncodeError, LookupError):
        return False
    return True


def main(argv: Sequence[str] | None = None) -> int:
    """Print the comparison; with ``--plots DIR`` also write the figures there.

    :return: 0, or 1 when a discrepancy is not explained by an erratum (a bug here or in kinematics)
    """
    parser = argparse.ArgumentParser(
        prog="python -m jenga_gym.report",
        description="Re-derive the kinematics report's numbers and mark where it is wrong "
                    "(errata: docs/report_errata.md).",
    )
    parser.add_argument("--plots", metavar="DIR", type=Path, help="also write the figures as PNG into DIR")
    parser.add_argument("--ascii", action="store_true", help="ASCII markers instead of ✓ ✗ ⚠")
    args = parser.parse_args(argv)

    ascii_only = args.ascii or not _can_encode("✓✗⚠")
    print(format_report(ascii_only=ascii_only))
    if args.plots is not None:
        from jenga_gym.plots import save_figures  # matplotlib only when figures are wanted

        for path in save_figures(args.plots):
            print(f"wrote {path}")
    bad = [r for r in report_rows() if r.status in ("unexplained", "not reproduced")]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
