"""Figures of the arm and its workspace (the report's MATLAB tools redone with matplotlib).

* :func:`plot_workspace` - reachable workspace from the top (frame {0}, x-y) and in
  cross-section (frame {1}: horizontal reach rho vs height), with the top-down-tool subset and
  the tower (``robot_simplews_plot.m``);
* :func:`plot_arm_3d` / :func:`plot_vertex_arms` - the arm drawn from its DH frames
  (``robot_3dplot.m``, the report's figures 13-20);
* :func:`save_figures` - every figure as PNG into a folder (used by ``python -m jenga_gym.report
  --plots DIR``).

(The learning curves of training runs are ``agents.plots``.)

Figures are built on :class:`matplotlib.figure.Figure` directly and rendered by the Agg
backend, so nothing needs a screen and pyplot's global state is never touched.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the "3d" projection)
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from PIL import Image

from jenga_gym.kinematics import ArmSpec, chain_frames, forward_kinematics, inverse_kinematics
from jenga_gym.tower import TowerLayout

__all__ = [
    "workspace_samples",
    "plot_workspace",
    "plot_arm_3d",
    "plot_vertex_arms",
    "arm_view_limits",
    "tower_vertices",
    "save_figures",
]

_FULL_COLOR = "0.78"  # light grey: every reachable tool position
_TOPDOWN_COLOR = "tab:blue"  # the subset reachable with the tool pointing down
_TOWER_COLOR = "tab:pink"  # the report draws the tower pink


def _grid(lo: float, hi: float, n: int) -> np.ndarray:
    return np.linspace(lo, hi, n)


def _deg_text(q: Sequence[float], decimals: int = 1) -> str:
    """Joint angles as "(a, b, ...)" in degrees, without "-0.0"."""
    parts = []
    for v in q:
        text = f"{math.degrees(v):.{decimals}f}"
        parts.append(text.lstrip("-") if float(text) == 0.0 else text)
    return "(" + ", ".join(parts) + ")"


def workspace_samples(spec: ArmSpec | None = None, n: int = 61, n_q1: int = 721) -> dict[str, np.ndarray]:
    """Tool-tip positions sampled over the joint limits with :func:`forward_kinematics`.

    rho and z depend on q2..q4 only (q5 turns the tool about its own axis, q1 the whole plane), so
    the cross-section samples q2, q3, q4 on an n^3 grid with q1 = q5 = 0; the top view turns those
    reaches by n_q1 values of q1. The top-down subset has q4 = -90 deg - q2 - q3, kept where q4 is
    within its limits.

    :param spec: the arm; default ``ArmSpec()``
    :param n: grid points per joint for q2, q3, q4 (the top-down subset uses 4n for q2, q3)
    :param n_q1: grid points for q1 in the top view
    :return: dict with "full_rho", "full_z", "topdown_rho", "topdown_z" (cross-section) and
        "full_xy", "topdown_xy" (top view, shape (m, 2)), all metres
    """
    s = spec or ArmSpec()
    lo, hi = np.asarray(s.q_min), np.asarray(s.q_max)

    def plane(q2, q3, q4) -> tuple[np.ndarray, np.ndarray]:
        q = np.zeros(np.shape(q2) + (5,))
        q[..., 1], q[..., 2], q[..., 3] = q2, q3, q4
        p = forward_kinematics(q.reshape(-1, 5), s)[:, :3, 3]
        # With q1 = 0 frame {1}'s x axis is frame {0}'s y axis: the reach rho is p_y.
        return p[:, 1], p[:, 2]

    q2, q3, q4 = np.meshgrid(_grid(lo[1], hi[1], n), _grid(lo[2], hi[2], n), _grid(lo[3], hi[3], n), indexing="ij")
    full_rho, full_z = plane(q2, q3, q4)

    q2, q3 = np.meshgrid(_grid(lo[1], hi[1], 4 * n), _grid(lo[2], hi[2], 4 * n), indexing="ij")
    q4 = -0.5 * np.pi - q2 - q3
    keep = (q4 >= lo[3] - 1e-12) & (q4 <= hi[3] + 1e-12)
    td_rho, td_z = plane(q2[keep], q3[keep], q4[keep])

    # Top view: x = -rho sin q1, y = rho cos q1. Only the set of reaches matters, so thin it to
    # 1 mm first.
    q1 = _grid(lo[0], hi[0], n_q1)

    def top(rho: np.ndarray) -> np.ndarray:
        r = np.unique(np.round(rho, 3))
        return np.stack([(-np.outer(np.sin(q1), r)).ravel(), np.outer(np.cos(q1), r).ravel()], axis=1)

    return {
        "full_rho": full_rho,
        "full_z": full_z,
        "topdown_rho": td_rho,
        "topdown_z": td_z,
        "full_xy": top(full_rho),
        "topdown_xy": top(td_rho),
    }


def _shift_or(mask: np.ndarray, op) -> np.ndarray:
    """3 x 3 binary dilation (op=np.logical_or) or erosion (op=np.logical_and), edges padded False."""
    pad = np.pad(mask, 1, constant_values=False)
    out = pad[1:-1, 1:-1].copy()
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            out = op(out, pad[1 + di : pad.shape[0] - 1 + di, 1 + dj : pad.shape[1] - 1 + dj])
    return out


def _occupancy(u: np.ndarray, v: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cells of a ``cell``-sized grid hit by the samples, closed once (fills sampling gaps without
    growing the region). :return: cell-centre coordinates U, V and the boolean mask (V rows)."""
    u_edges = np.arange(u.min() - 3 * cell, u.max() + 3 * cell, cell)
    v_edges = np.arange(v.min() - 3 * cell, v.max() + 3 * cell, cell)
    hits, _, _ = np.histogram2d(v, u, bins=(v_edges, u_edges))
    mask = _shift_or(_shift_or(hits > 0, np.logical_or), np.logical_and)
    U, V = np.meshgrid(0.5 * (u_edges[1:] + u_edges[:-1]), 0.5 * (v_edges[1:] + v_edges[:-1]))
    return U, V, mask


def _fill(ax: Axes, u: np.ndarray, v: np.ndarray, color, cell: float, alpha: float = 1.0) -> None:
    """Draw the region the samples (u, v) cover as a filled contour."""
    U, V, mask = _occupancy(u, v, cell)
    # A 3 x 3 box average before contouring at 0.5 rounds the cell staircase off the boundary.
    pad = np.pad(mask.astype(float), 1)
    rows, cols = pad.shape
    smooth = sum(pad[1 + i : rows - 1 + i, 1 + j : cols - 1 + j] for i in (-1, 0, 1) for j in (-1, 0, 1)) / 9
    ax.contourf(U, V, smooth, levels=[0.5, 1.5], colors=[color], alpha=alpha)


def _topdown_reach(w: dict[str, np.ndarray], z: float, band: float = 0.003) -> tuple[float, float]:
    """Smallest and largest reach of the top-down tool at height z (from the samples) (m)."""
    rho = w["topdown_rho"][np.abs(w["topdown_z"] - z) <= band]
    return float(rho.min()), float(rho.max())


def _footprint_radii(layout: TowerLayout) -> tuple[float, float]:
    """Smallest and largest horizontal distance of the tower footprint from the base axis (m)."""
    x0, x1, y0, y1 = layout.footprint()
    # Nearest point of the rectangle to the origin (clamped), farthest is a corner.
    near = math.hypot(min(max(0.0, x0), x1), min(max(0.0, y0), y1))
    far = max(math.hypot(x, y) for x in (x0, x1) for y in (y0, y1))
    return near, far


def plot_workspace(
    spec: ArmSpec | None = None,
    layout: TowerLayout | None = None,
    fig: Figure | None = None,
    n: int = 61,
) -> Figure:
    """The reachable workspace: top view (frame {0}, x-y) and cross-section (frame {1}, rho-z).

    Grey: every tool-tip position within the joint limits; blue: those reachable with the tool
    pointing straight down (q2 + q3 + q4 = -90 deg). The tower is the pink rectangle; the dashed
    arcs in the top view bound the top-down reach at the table (z = 0) and at the tower's top.

    :param spec: the arm; default ``ArmSpec()``
    :param layout: the tower drawn in; default ``TowerLayout()``
    :param fig: figure to draw into (two axes are added); a new 12 x 6 in figure by default
    :param n: grid points per joint (see :func:`workspace_samples`)
    :return: the figure
    """
    s = spec or ArmSpec()
    tower = layout or TowerLayout()
    fig = fig or Figure(figsize=(12, 6))
    ax_top, ax_side = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.25, 1]})
    w = workspace_samples(s, n=n)
    cell = 0.004  # occupancy grid (m)

    # Top view, frame {0}.
    _fill(ax_top, *w["full_xy"].T, color=_FULL_COLOR, cell=cell)
    _fill(ax_top, *w["topdown_xy"].T, color=_TOPDOWN_COLOR, cell=cell, alpha=0.6)
    q1 = np.linspace(s.q_min[0], s.q_max[0], 181)
    for z, style in ((0.0, "--"), (tower.height, ":")):
        for r in _topdown_reach(w, z):
            ax_top.plot(-r * np.sin(q1), r * np.cos(q1), "k", ls=style, lw=1)
    x0, x1, y0, y1 = tower.footprint()
    ax_top.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor=_TOWER_COLOR, edgecolor="k", lw=1, zorder=3))
    ax_top.plot(0, 0, "k+", ms=10, mew=2, zorder=4)
    ax_top.set(xlabel="x0 (m)", ylabel="y0 (m)", title="Top view, frame {0}")
    ax_top.set_aspect("equal")
    ax_top.grid(True, lw=0.3)

    # Cross-section, frame {1}: x1 is the horizontal reach rho; heights are above the table
    # (frame {1}'s origin, joint 2, sits at z = d1).
    _fill(ax_side, w["full_rho"], w["full_z"], color=_FULL_COLOR, cell=cell)
    _fill(ax_side, w["topdown_rho"], w["topdown_z"], color=_TOPDOWN_COLOR, cell=cell, alpha=0.6)
    r_near, r_far = _footprint_radii(tower)
    ax_side.add_patch(Rectangle((r_near, 0.0), r_far - r_near, tower.height, facecolor=_TOWER_COLOR, edgecolor="k",
                                lw=1, zorder=3))
    ax_side.axhline(0.0, color="saddlebrown", lw=2, zorder=2)
    for z, style in ((0.0, "--"), (tower.height, ":")):
        ax_side.plot(_topdown_reach(w, z), (z, z), "k", ls=style, lw=1.5, zorder=4)
    ax_side.plot(0, s.d1, "k+", ms=10, mew=2, zorder=4)
    ax_side.set(xlabel="rho = x1 (m), horizontal reach", ylabel="z (m) above the table",
                title="Cross-section, frame {1} (joint 2 at z = d1)")
    ax_side.set_aspect("equal")
    ax_side.grid(True, lw=0.3)

    handles = [
        Patch(color=_FULL_COLOR, label="reachable, any tool orientation"),
        Patch(color=_TOPDOWN_COLOR, alpha=0.6, label="reachable with the tool pointing down"),
        Patch(facecolor=_TOWER_COLOR, edgecolor="k", label="tower (top: footprint; side: radial extent x height)"),
        Line2D([], [], color="saddlebrown", lw=2, label="table z = 0"),
        Line2D([], [], color="k", ls="--", lw=1, label="top-down reach at z = 0"),
        Line2D([], [], color="k", ls=":", lw=1, label=f"top-down reach at the tower top z = {tower.height:g} m"),
        Line2D([], [], color="k", marker="+", ms=10, mew=2, ls="", label="base axis / joint 2"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=9, frameon=False)
    lim = np.degrees(np.array([s.q_min, s.q_max]))
    ranges = ", ".join(f"q{i + 1} {lim[0, i]:g}..{lim[1, i]:g}" for i in range(4))
    fig.suptitle(f"Reachable workspace: {ranges} deg; d1..d5 = {', '.join(f'{d:g}' for d in s.lengths)} m")
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return fig


def _box_faces(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float) -> list[list[tuple]]:
    """The six faces of an axis-aligned box as vertex lists."""
    c = [(x, y, z) for z in (z0, z1) for y in (y0, y1) for x in (x0, x1)]
    idx = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [[c[i] for i in face] for face in idx]


def tower_vertices(layout: TowerLayout | None = None) -> dict[str, np.ndarray]:
    """The report's 8 tower vertices v1..v8 from the layout's footprint and height (m)."""
    tower = layout or TowerLayout()
    x0, x1, y0, y1 = tower.footprint()
    points = [(x, y, z) for z in (0.0, tower.height) for x in (x0, x1) for y in (y0, y1)]
    return {f"v{i + 1}": np.array(p) for i, p in enumerate(points)}


_TABLE_HALF = 0.05  # table drawn this far beyond the arm and tower (m)


def arm_view_limits(
    configurations: Sequence[Sequence[float]], spec: ArmSpec | None = None, layout: TowerLayout | None = None,
    margin: float = 0.05,
    min_span: float = 0.3,
) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float]]:
    """Axis limits (x, y, z) that hold the base, the tower and the arm at every configuration (m).

    :param configurations: joint angles (rad), one row per configuration
    :param spec: the arm; default ``ArmSpec()``
    :param layout: the tower; default ``TowerLayout()``
    :param margin: space around everything (m)
    :param min_span: each axis spans at least this much (m), so that no view box is a sliver
    """
    s = spec or ArmSpec()
    tower = layout or TowerLayout()
    x0, x1, y0, y1 = tower.footprint()
    points = [np.array([[0, 0, 0], [x0, y0, 0], [x1, y1, tower.height]], dtype=float)]
    points += [chain_frames(np.asarray(q, dtype=float), s)[:, :3, 3] for q in configurations]
    pts = np.concatenate(points)
    lo, hi = pts.min(axis=0) - margin, pts.max(axis=0) + margin
    lo[2] = min(lo[2], 0.0)
    grow = np.maximum(min_span - (hi - lo), 0.0) / 2
    lo, hi = lo - grow, hi + grow
    return tuple((float(a), float(b)) for a, b in zip(lo, hi, strict=True))  # type: ignore[return-value]


def plot_arm_3d(
    q: Sequence[float],
    spec: ArmSpec | None = None,
    layout: TowerLayout | None = None,
    ax: Axes | None = None,
    title: str | None = None,
    target: Sequence[float] | None = None,
    limits: tuple[tuple[float, float], tuple[float, float], tuple[float, float]] | None = None,
    axis_length: float = 0.06,
    show_legend: bool = True,
    elev: float = 20.0,
    azim: float | None = None,
) -> Axes:
    """The arm at configuration ``q`` drawn from its DH frames, with the tower as a box.

    Links are thick lines between successive frame origins (the grey base column runs from the
    table to joint 2 at z = d1), joints are black dots at frames {1}..{5}, and the tool frame {E}
    gets its x (red), y (green), z (blue) axes as arrows. With the tool pointing down z_E is
    +z_0 (erratum 2, docs/report_errata.md): the approach direction is -z_E.

    :param q: joint angles (rad)
    :param spec: the arm; default ``ArmSpec()``
    :param layout: the tower; default ``TowerLayout()``
    :param ax: a 3-D axes to draw into; a new figure is made otherwise
    :param title: axes title; default the joint angles in degrees
    :param target: a point to mark (m), e.g. the IK target
    :param limits: ((xmin, xmax), (ymin, ymax), (zmin, zmax)) (m); default :func:`arm_view_limits`
    :param axis_length: length of the tool-frame arrows (m)
    :param show_legend: draw the legend on the axes
    :param elev: camera elevation (deg)
    :param azim: camera azimuth (deg); default -55 deg, mirrored to -125 deg when q1 > 0
    :return: the 3-D axes (its ``.figure`` is the figure)
    """
    s = spec or ArmSpec()
    tower = layout or TowerLayout()
    q = np.asarray(q, dtype=float)
    if ax is None:
        ax = Figure(figsize=(6.4, 6)).add_subplot(projection="3d")
    xlim, ylim, zlim = limits or arm_view_limits([q], s, tower)

    # Painter's order instead of matplotlib's per-artist depth sort (which often puts the
    # translucent tower over the arm): table, then tower, then the arm on top.
    ax.computed_zorder = False
    ax.add_collection3d(
        Poly3DCollection([[(xlim[0], ylim[0], 0), (xlim[1], ylim[0], 0), (xlim[1], ylim[1], 0), (xlim[0], ylim[1], 0)]],
                         facecolor="burlywood", edgecolor="none", alpha=0.25, zorder=0)
    )
    x0, x1, y0, y1 = tower.footprint()
    ax.add_collection3d(
        Poly3DCollection(_box_faces(x0, x1, y0, y1, 0.0, tower.height), facecolor=_TOWER_COLOR, edgecolor="k",
                         linewidths=0.5, alpha=0.2, zorder=1)
    )

    frames = chain_frames(q, s)
    origins = frames[:, :3, 3]
    ax.plot(*np.array([[0, 0, 0], origins[1]]).T, color="0.4", lw=9, solid_capstyle="butt", zorder=2)
    ax.plot(*origins[1:].T, color="tab:orange", lw=5, solid_capstyle="round", zorder=3)
    ax.scatter(*origins[1:6].T, color="k", s=28, depthshade=False, zorder=4)
    tip, R = origins[-1], frames[-1, :3, :3]
    for k, color in enumerate(("r", "g", "b")):
        ax.quiver(*tip, *(axis_length * R[:, k]), color=color, lw=1.5, arrow_length_ratio=0.3, zorder=5)
    if target is not None:
        ax.scatter(*np.asarray(target, dtype=float), color="m", marker="x", s=70, linewidths=2, depthshade=False,
                   zorder=6)
    if tip[2] < -1e-9:
        # 3-D axes do not hide what is under the translucent table: say it.
        ax.plot([tip[0]] * 2, [tip[1]] * 2, [0.0, tip[2]], color="r", lw=2, zorder=6)
        ax.text(tip[0], tip[1], tip[2] - 0.03, f"tool tip z = {tip[2]:.4f} m, below the table", color="r",
                fontsize=8, ha="center", va="top", zorder=7)

    ax.set(xlim=xlim, ylim=ylim, zlim=zlim)
    ax.set_xlabel("x (m)", fontsize=8, labelpad=-2)
    ax.set_ylabel("y (m)", fontsize=8, labelpad=-2)
    ax.set_zlabel("z (m)", fontsize=8, labelpad=-2)
    ax.set_box_aspect((np.ptp(xlim), np.ptp(ylim), np.ptp(zlim)))  # metres equal on all axes
    if azim is None:
        # Look from the side the arm swings to (q1 > 0 swings it to -x), so that neither an end-on
        # view of the arm nor the tower hides it.
        azim = -125.0 if q[0] > 0 else -55.0
    ax.view_init(elev=elev, azim=azim)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax.tick_params(labelsize=7, pad=0)
    ax.set_title(title if title is not None else f"q = {_deg_text(q)} deg", fontsize=9)
    if show_legend:
        ax.legend(handles=_arm_legend_handles(target is not None), loc="upper left", fontsize=7)
    return ax


def _arm_legend_handles(with_target: bool) -> list:
    handles = [
        Line2D([], [], color="0.4", lw=6, label="base column"),
        Line2D([], [], color="tab:orange", lw=4, label="links"),
        Line2D([], [], color="k", marker="o", ls="", label="joints 1-5"),
        Line2D([], [], color="r", lw=1.5, label="tool x_E"),
        Line2D([], [], color="g", lw=1.5, label="tool y_E"),
        Line2D([], [], color="b", lw=1.5, label="tool z_E"),
        Patch(facecolor=_TOWER_COLOR, edgecolor="k", alpha=0.5, label="tower"),
    ]
    if with_target:
        handles.append(Line2D([], [], color="m", marker="x", mew=2, ls="", label="IK target"))
    return handles


def plot_vertex_arms(
    spec: ArmSpec | None = None,
    layout: TowerLayout | None = None,
    elbow: str = "down",
    fig: Figure | None = None,
) -> Figure:
    """A 2 x 4 grid of the arm at each tower vertex's top-down IK (q5 = 0), like the report's
    figures 13-20.

    :param spec: the arm; default ``ArmSpec()``
    :param layout: the tower; default ``TowerLayout()``
    :param elbow: IK manifold, "down" (the feasible one) or "up"
    :param fig: figure to draw into; a new 14 x 8.4 in figure by default
    :return: the figure
    """
    s = spec or ArmSpec()
    fig = fig or Figure(figsize=(14, 8.4))
    vertices = tower_vertices(layout)
    solutions = {name: inverse_kinematics(p, yaw=None, elbow=elbow, spec=s, check_limits=False)
                 for name, p in vertices.items()}
    limits = arm_view_limits(list(solutions.values()), s, layout, margin=0.03)
    for i, (name, p) in enumerate(vertices.items()):
        ax = fig.add_subplot(2, 4, i + 1, projection="3d")
        q = solutions[name]
        title = f"{name} = ({p[0]:g}, {p[1]:g}, {p[2]:g}) m\nq = {_deg_text(q)} deg"
        # One camera for all eight, so the panels compare directly.
        plot_arm_3d(q, s, layout, ax=ax, title=title, target=p, limits=limits, show_legend=False, azim=-55.0)
    fig.legend(handles=_arm_legend_handles(True), loc="lower center", ncol=8, fontsize=9, frameon=False)
    fig.suptitle(f"Elbow-{elbow} IK at the tower vertices v1..v8 (tool pointing down, q5 = 0)")
    fig.subplots_adjust(left=0.0, right=0.98, bottom=0.06, top=0.9, wspace=0.05, hspace=0.2)
    return fig


def save_figures(directory: str | Path, spec: ArmSpec | None = None, layout: TowerLayout | None = None,
                 dpi: int = 100) -> list[Path]:
    """Write every figure as PNG into ``directory`` (created if needed).

    Files: workspace.png, arm_zero.png, arm_home.png, arm_config1.png, arm_config2.png,
    arm_vertices.png.

    :param directory: output folder
    :param spec: the arm; default ``ArmSpec()``
    :param layout: the tower; default ``TowerLayout()``
    :param dpi: resolution
    :return: the files written
    """
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    deg = np.radians
    configs = {
        "arm_zero": (deg((0, 0, 0, 0, 0)), "Zero configuration q = 0"),
        "arm_home": (deg((0, 0, 0, -90, 0)), "Home q = (0, 0, 0, -90, 0) deg: stretched, q3 = 0 outside limits"),
        "arm_config1": (deg((30, 0, 0, -90, 0)), "Configuration 1 q = (30, 0, 0, -90, 0) deg"),
        "arm_config2": (deg((0, 45, -90, -45, 90)), "Configuration 2 q = (0, 45, -90, -45, 90) deg: tool below table"),
    }
    figures: dict[str, Figure] = {"workspace": plot_workspace(spec, layout)}
    for name, (q, title) in configs.items():
        figures[name] = plot_arm_3d(q, spec, layout, title=title).figure
    figures["arm_vertices"] = plot_vertex_arms(spec, layout)

    written = []
    for name, fig in figures.items():
        path = out / f"{name}.png"
        _save_png(fig, path, dpi)
        written.append(path)
    return written


def _save_png(fig: Figure, path: Path, dpi: int) -> None:
    """Save as a 256-colour palette PNG: a third of the size of full colour, no visible loss here."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    buffer.seek(0)
    with Image.open(buffer) as image:
        image.convert("RGB").quantize(colors=256, method=Image.Quantize.FASTOCTREE).save(path, optimize=True)
