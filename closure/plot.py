"""Pictures of planar grasps: the shape (or a chain of bodies), candidate contacts, the fingers.

matplotlib is optional (``pip install closure-toolkit[plot]``) and imported
only when a picture is drawn. Without an ``ax`` the figure is a plain
``matplotlib.figure.Figure`` on an Agg canvas, not registered with pyplot:
it saves without a display and shows inline in Jupyter; pass
``ax=plt.subplots()[1]`` to draw in a window of your own.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .contacts import HARD, ContactSet

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .chains import Chain
    from .shapes import Shape


def _matplotlib():
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from matplotlib.patches import Polygon as PolygonPatch
    except ImportError as exc:
        raise ImportError("closure.plot needs matplotlib: pip install matplotlib "
                          "(or pip install 'closure-toolkit[plot]')") from exc
    return Figure, FigureCanvasAgg, PolygonPatch


def _planar(contacts, name):
    if contacts is None:
        return None
    if not isinstance(contacts, ContactSet):
        raise ValueError(f"{name} must be a ContactSet, got {type(contacts).__name__}")
    if contacts.dim != 2:
        raise ValueError(f"{name} must be planar (2D) contacts, got {contacts.dim}D")
    return contacts


def plot_planar(shape: Shape | None = None, candidates: ContactSet | None = None,
                fingers: ContactSet | None = None, cone_length: float | None = None,
                ax: Axes | None = None, path: str | os.PathLike | None = None,
                title: str | None = None) -> Figure:
    """Draw a planar shape, candidate contacts and fingers with their friction cones.

    Convention: a finger at p with inward normal n and friction μ is drawn
    as a marker at p with an arrow from p − L n to p (the push of the finger),
    and, when μ > 0, the filled wedge {p − s (n + α μ t) : 0 ≤ s ≤ L, |α| ≤ 1}
    (t = n turned by +90°): the cone of forces the finger can apply, drawn
    outside the object with its apex at the contact, so that every force in
    it points in through p. L = cone_length (default 0.25 · shape.size, or
    0.25 × the spread of the points without a shape).

    Parameters
    ----------
    shape : planar Shape, optional
        Polygon, disc, ellipse, rectangle (outline, centroid marked +) or a
        2D point cloud (its points).
    candidates, fingers : ContactSet, optional
        Candidates as small dots; fingers as larger markers, arrows and cones.
    cone_length : float, optional
        L above.
    ax : matplotlib Axes, optional
        Draw here; default a new Figure.
    path : str or path-like, optional
        Save the figure there (format from the extension).
    title : str, optional
        The axes' title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    Figure, FigureCanvasAgg, PolygonPatch = _matplotlib()
    candidates = _planar(candidates, "candidates")
    fingers = _planar(fingers, "fingers")
    if shape is not None and getattr(shape, "dim", None) != 2:
        raise ValueError(f"shape must be a planar shape (dim 2), got {shape!r}")
    fig, ax = _new_axes(ax, Figure, FigureCanvasAgg)
    if cone_length is None:
        if shape is not None:
            cone_length = 0.25 * shape.size
        else:
            pts = np.vstack([c.points for c in (candidates, fingers) if c is not None]
                            or [np.zeros((1, 2))])
            spread = float(np.linalg.norm(pts - pts.mean(axis=0), axis=1).max())
            cone_length = 0.25 * (spread if spread > 0 else 1.0)
    L = float(cone_length)

    if shape is not None:
        if hasattr(shape, "outline"):
            ax.add_patch(PolygonPatch(shape.outline(), closed=True, facecolor="0.92",
                                      edgecolor="0.2", linewidth=1.5, zorder=1))
        else:
            ax.plot(shape.points[:, 0], shape.points[:, 1], ".", color="0.4", markersize=3,
                    zorder=1, label="boundary points")
        ax.plot(*shape.centroid, "+", color="0.3", markersize=10, zorder=2)
    if candidates is not None and len(candidates):
        ax.plot(candidates.points[:, 0], candidates.points[:, 1], ".", color="tab:blue",
                markersize=3, zorder=3, label=f"candidates ({len(candidates)})")
    if fingers is not None and len(fingers):
        _draw_fingers(ax, fingers, L, PolygonPatch)
        ax.plot(fingers.points[:, 0], fingers.points[:, 1], "o", color="tab:red", markersize=7,
                zorder=6, label=f"fingers ({len(fingers)})")
    return _finish(fig, ax, title, path)


def _new_axes(ax, Figure, FigureCanvasAgg, figsize=(6, 6)):
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot()


def _draw_fingers(ax, fingers, L, PolygonPatch, color="tab:red"):
    """Friction wedges {p − s (n ± μt)} (μ > 0) and inward normal arrows from p − L n to p
    (`color`: one colour or one per finger)."""
    p, n = fingers.points, fingers.normals
    t = fingers.tangent_frame()
    mu = np.where(fingers.model_codes == HARD, fingers.friction, 0.0)[:, None]
    for k in np.flatnonzero(mu[:, 0] > 0):
        wedge = np.array([p[k], p[k] - L * (n[k] + mu[k] * t[k]), p[k] - L * (n[k] - mu[k] * t[k])])
        ax.add_patch(PolygonPatch(wedge, closed=True, facecolor="tab:orange", alpha=0.35,
                                  edgecolor="tab:orange", zorder=4))
    tail = p - L * n
    ax.quiver(tail[:, 0], tail[:, 1], L * n[:, 0], L * n[:, 1], angles="xy", scale_units="xy",
              scale=1, color=color, width=0.006, zorder=5)


def _finish(fig, ax, title, path, legend=None):
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.1)
    if title:
        ax.set_title(title)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="small", **(legend or {"loc": "upper right"}))
    if path is not None:
        fig.savefig(path, dpi=120, bbox_inches="tight")
    return fig


def plot_chain(chain: Chain, candidates: ContactSet | None = None, body: ArrayLike | None = None,
               fingers: ContactSet | None = None, finger_body: ArrayLike | None = None,
               ax: Axes | None = None, path: str | os.PathLike | None = None,
               title: str | None = None) -> Figure:
    """Draw a planar chain: its bodies, joints, candidates and chosen contacts.

    Body b is drawn in colour C<b> (matplotlib's cycle): its outline
    (polygons, ellipses, discs) or its points (point clouds), the joints as
    open circles, the candidates as dots in their body's colour (`body`: the
    body index of each, e.g. from ``chain.sample_boundary()``; grey without
    it), and the fingers as in `plot_planar` — inward normal arrows and,
    when μ > 0, friction wedges — with markers in their body's colour
    (`finger_body`, e.g. ``body[synthesis.indices]``).
    Arrows are 0.25 × the mean body size long (0.25 × the spread of the
    joints and contacts without bodies). ``ax``, ``path`` and ``title`` as
    for `plot_planar`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .chains import Chain, body_indices

    Figure, FigureCanvasAgg, PolygonPatch = _matplotlib()
    from matplotlib.colors import to_rgba

    if not isinstance(chain, Chain):
        raise ValueError(f"chain must be a Chain, got {type(chain).__name__}")
    candidates = _planar(candidates, "candidates")
    fingers = _planar(fingers, "fingers")
    n = chain.n_bodies
    color = [f"C{b % 10}" for b in range(n)]

    def colours(contacts, owner):  # grey when the bodies are not given
        if owner is None:
            return ["0.5"] * len(contacts)
        return [color[b] for b in body_indices(owner, len(contacts), n)]

    cand_colour = None if candidates is None else colours(candidates, body)
    finger_colour = None if fingers is None else colours(fingers, finger_body)
    fig, ax = _new_axes(ax, Figure, FigureCanvasAgg, figsize=(9, 5))
    if chain.bodies is not None:
        L = 0.25 * float(np.mean([s.size for s in chain.bodies]))
        for b, shape in enumerate(chain.bodies):
            outline = getattr(shape, "outline", None)
            if outline is not None:
                ax.add_patch(PolygonPatch(outline(), closed=True, facecolor=to_rgba(color[b], 0.15),
                                          edgecolor=color[b], linewidth=1.5, zorder=1,
                                          label=f"body {b}"))
            else:
                ax.plot(shape.points[:, 0], shape.points[:, 1], ".", color=color[b],
                        markersize=2, alpha=0.5, zorder=1, label=f"body {b} (points)")
    else:
        pts = np.vstack([chain.joints] + [c.points for c in (candidates, fingers) if c is not None])
        spread = float(np.linalg.norm(pts - pts.mean(axis=0), axis=1).max())
        L = 0.25 * (spread if spread > 0 else 1.0)
    ax.plot(chain.joints[:, 0], chain.joints[:, 1], "o", markersize=9, markerfacecolor="white",
            markeredgecolor="black", markeredgewidth=1.5, zorder=7, label="joints")
    if candidates is not None and len(candidates):
        ax.scatter(candidates.points[:, 0], candidates.points[:, 1], s=6,
                   c=cand_colour, zorder=3)
    if fingers is not None and len(fingers):
        _draw_fingers(ax, fingers, L, PolygonPatch, color="tab:red")
        ax.scatter(fingers.points[:, 0], fingers.points[:, 1], s=60, zorder=6,
                   c=finger_colour, edgecolors="tab:red", linewidths=1.5,
                   label=f"contacts ({len(fingers)})")
    return _finish(fig, ax, title, path, legend={"loc": "upper center", "ncols": n + 2,
                                                  "bbox_to_anchor": (0.5, -0.08)})


def plot_contacts(contacts: ContactSet, **kwargs: object) -> Figure:
    """Draw contacts as fingers (with cones): ``plot_planar(fingers=contacts, **kwargs)``."""
    return plot_planar(fingers=contacts, **kwargs)
