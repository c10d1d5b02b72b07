"""modalkin.plot: matplotlib figures of arms, for papers and notebooks.

    import modalkin as mk
    from modalkin import plot
    arm = mk.prototype_arm()
    ax = plot.backbone(arm, q)                  # the arm as a tube, one colour per section
    plot.backbone(arm, Q, ax=ax, alpha=0.3)     # many configurations (M, n) at once
    plot.frames(arm.pose(q), ax=ax)             # a frame's axes: x red, y green, z blue
    plot.workspace(arm, ax=ax)                  # the tip's reachable cloud
    plot.solve_path(arm, Q, targets=P, ax=ax)   # a solve's (or a tracking run's) tip path and shapes
    ax.figure.savefig("arm.png")

Every function draws into `ax` (a 3D Axes; None: a new figure's) and returns it, with the axes' scale
equal in x, y and z so that a bend looks like one. Lengths in metres, as everywhere in modalkin.
"""

import numpy as np
import numpy.typing as npt

from .tube import tube_vertices

__all__ = ["SECTION_COLORS", "axes", "backbone", "drawn_fraction", "equal_aspect", "frames", "solve_path",
           "workspace"]

SECTION_COLORS = ("#e8792c", "#3e8cc8", "#5fb46e", "#aa6ebe")  # the viewer's, cycled over the sections


def axes(ax=None, *, figsize=(6.0, 6.0)):
    """ax itself, or a new figure's 3D Axes with the axes labelled in metres."""
    if ax is not None:
        if getattr(ax, "name", "") != "3d":
            raise TypeError("ax: a 3D Axes (fig.add_subplot(projection='3d')), got a 2D one")
        return ax
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=figsize)
    ax = fig.add_subplot(projection="3d")
    ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
    return ax


def equal_aspect(ax, points: npt.ArrayLike | None = None):
    """One metre the same length along x, y and z, over `points` (k, 3) and what ax already shows."""
    limits = np.array([ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()])
    if points is not None:
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        if len(p) and not getattr(ax, "_modalkin_limits_set", False):
            limits = np.stack([p.min(axis=0), p.max(axis=0)], axis=1)
        elif len(p):
            limits = np.stack([np.minimum(limits[:, 0], p.min(axis=0)), np.maximum(limits[:, 1], p.max(axis=0))], 1)
    centre, half = limits.mean(axis=1), max((limits[:, 1] - limits[:, 0]).max() / 2, 1e-3)
    ax.set_xlim3d(centre[0] - half, centre[0] + half)
    ax.set_ylim3d(centre[1] - half, centre[1] + half)
    ax.set_zlim3d(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax._modalkin_limits_set = True  # later calls widen these limits rather than replace them
    return ax


def drawn_fraction(ax) -> float:
    """The share of the Axes' pixels that its drawings (surfaces, lines, points, arrows) change: 0 for
    a panel with nothing drawn, whatever its panes, grid and labels look like."""
    fig = ax.figure
    fig.canvas.draw()  # the layout settles here; it is then held, so that both renders share one crop
    x0, y0, x1, y1 = ax.get_window_extent().extents.astype(int)
    engine = fig.get_layout_engine()

    def render():
        fig.canvas.draw()
        image = np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(int)
        return image[image.shape[0] - y1:image.shape[0] - y0, x0:x1]

    artists = [a for a in list(ax.collections) + list(ax.lines) + list(ax.patches) if a.get_visible()]
    try:
        if engine is not None:
            fig.set_layout_engine("none")
        drawn = render()
        for a in artists:
            a.set_visible(False)
        empty = render()
    finally:
        for a in artists:
            a.set_visible(True)
        if engine is not None:
            fig.set_layout_engine(engine)
    return float((np.abs(drawn - empty).sum(axis=2) > 30).mean())


def _joints(arm, q, name="q"):
    Q = np.asarray(q, dtype=float)
    if Q.ndim == 1:
        Q = Q[None, :]
    if Q.ndim != 2 or Q.shape[1] != arm.num_joints:
        raise ValueError(f"{name}: expected shape ({arm.num_joints},) or (M, {arm.num_joints}), got {np.shape(q)}")
    return Q


def _tube_radius(arm) -> float:
    """The sections' radius where the kind has one (extensors, tendons), else 6 % of the first length."""
    section = arm.sections[0]
    if hasattr(section, "radius"):
        return float(section.radius)
    length = getattr(section, "length", None) or getattr(section, "max_length", 0.15)
    return 0.06 * float(length)


def backbone(arm, q: npt.ArrayLike, *, ax=None, radius: float | None = None, colors=SECTION_COLORS,
             alpha: float | None = None, points_per_section: int = 24, sides: int = 16, tip_frame: bool = False):
    """The arm at q (n,) as a tube of `radius` (m; None: the sections' own), one colour per section;
    q (M, n) draws M configurations (alpha 1, or 0.35 for several unless given). tip_frame: the tip's
    axes too."""
    if points_per_section < 2 or sides < 3:
        raise ValueError("points_per_section >= 2 and sides >= 3")
    ax = axes(ax)
    Q = _joints(arm, q)
    N = arm.num_sections
    count = points_per_section * N + 1
    all_frames = arm.backbone(Q, count).reshape(len(Q), count, 4, 4)  # raises for an invalid q
    r = _tube_radius(arm) if radius is None else float(radius)
    shade = alpha if alpha is not None else (1.0 if len(Q) == 1 else 0.35)
    for F in all_frames:
        for k in range(N):
            part = F[k * points_per_section:(k + 1) * points_per_section + 1]
            rings = tube_vertices(part, r, sides).reshape(len(part), sides, 3).astype(float)
            rings = np.concatenate([rings, rings[:, :1]], axis=1)  # the seam closed
            ax.plot_surface(rings[..., 0], rings[..., 1], rings[..., 2], color=colors[k % len(colors)],
                            alpha=shade, linewidth=0, antialiased=False, shade=True)
    if tip_frame:
        frames(all_frames[:, -1], ax=ax, length=3 * r)
    return equal_aspect(ax, all_frames[:, :, :3, 3])


def frames(T: npt.ArrayLike, *, ax=None, length: float = 0.03, linewidth: float = 2.0):
    """A frame's axes (4, 4), or k frames' (k, 4, 4): x red, y green, z blue, `length` m long."""
    ax = axes(ax)
    T = np.asarray(T, dtype=float)
    T = T[None] if T.ndim == 2 else T
    if T.ndim != 3 or T.shape[1:] != (4, 4):
        raise ValueError(f"T: expected (4, 4) or (k, 4, 4), got {T.shape}")
    origin = T[:, :3, 3]
    for axis, colour in enumerate(("#d62728", "#2ca02c", "#1f77b4")):
        d = T[:, :3, axis] * length
        ax.quiver(origin[:, 0], origin[:, 1], origin[:, 2], d[:, 0], d[:, 1], d[:, 2], color=colour,
                  linewidth=linewidth, arrow_length_ratio=0.15)
    return equal_aspect(ax, np.concatenate([origin, origin + T[:, :3, 2] * length]))


def workspace(arm, *, ax=None, samples: int = 5000, xi: float | None = None, seed: int = 0, color="0.55",
              size: float = 1.0, threads: int = 0):
    """Where the point at xi (None: the tip) reaches: `samples` random feasible configurations (uniform
    in the limits' box, projected onto the feasible set), drawn as a cloud. Returns ax."""
    if samples < 1:
        raise ValueError(f"samples = {samples}: expected 1 or more")
    ax = axes(ax)
    rng = np.random.default_rng(seed)
    lower, upper = arm.lower_limits, arm.upper_limits
    Q = arm.project_to_limits(lower + rng.uniform(size=(samples, arm.num_joints)) * (upper - lower))
    p = arm.pose(Q, xi, threads=threads)[:, :3, 3]
    ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=size, c=color, alpha=0.4, linewidths=0, rasterized=True)
    return equal_aspect(ax, p)


def solve_path(arm, Q: npt.ArrayLike, *, targets: npt.ArrayLike | None = None, ax=None, shapes: int = 6,
               xi: float | None = None, color="#c0392b"):
    """A solve's path, or a tracking run's: the point at xi (None: the tip) over configurations Q (M, n)
    as a line, the arm at `shapes` of them (first and last included) in grey, and the targets (M, 3) or
    any (k, 3) as black points."""
    ax = axes(ax)
    Q = _joints(arm, Q, "Q")
    p = arm.pose(Q, xi)[:, :3, 3]
    picked = np.unique(np.linspace(0, len(Q) - 1, max(min(shapes, len(Q)), 1)).round().astype(int))
    for i in picked:
        line = arm.backbone(Q[i], 8 * arm.num_sections + 1)[:, :3, 3]
        ax.plot(line[:, 0], line[:, 1], line[:, 2], color="0.6", lw=2)
    ax.plot(p[:, 0], p[:, 1], p[:, 2], color=color, lw=2, label="tip" if xi is None else f"xi = {xi:g}")
    shown = [p]
    if targets is not None:
        t = np.asarray(targets, dtype=float).reshape(-1, 3)
        ax.plot(t[:, 0], t[:, 1], t[:, 2], "k.", ms=4, label="target")
        shown.append(t)
    return equal_aspect(ax, np.concatenate(shown))
