"""Pictures of planar grasps: the shape, its candidate contacts, the chosen fingers.

matplotlib is optional (``pip install closure-toolkit[plot]``) and imported
only when a picture is drawn. Without an ``ax`` the figure is a plain
``matplotlib.figure.Figure`` on an Agg canvas, not registered with pyplot:
it saves without a display and shows inline in Jupyter; pass
``ax=plt.subplots()[1]`` to draw in a window of your own.
"""

from __future__ import annotations

import numpy as np

from .contacts import HARD, ContactSet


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


def plot_planar(shape=None, candidates=None, fingers=None, cone_length=None, ax=None, path=None,
                title=None):
    """Draw a planar shape, candidate contacts and fingers with their friction cones.

    Convention: a finger at p with inward normal n and friction μ is drawn
    as a marker at p with an arrow from p − L n to p (the push of the finger),
    and, when μ > 0, the filled wedge {p − s (n + α μ t) : 0 ≤ s ≤ 1·L, |α| ≤ 1}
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
    ax : matplotlib Axes, optional
        Draw here; default a new Figure.
    path : str or path-like, optional
        Save the figure there (format from the extension).

    Returns
    -------
    matplotlib.figure.Figure
    """
    Figure, FigureCanvasAgg, PolygonPatch = _matplotlib()
    candidates = _planar(candidates, "candidates")
    fingers = _planar(fingers, "fingers")
    if shape is not None and getattr(shape, "dim", None) != 2:
        raise ValueError(f"shape must be a planar shape (dim 2), got {shape!r}")
    if ax is None:
        fig = Figure(figsize=(6, 6))
        FigureCanvasAgg(fig)
        ax = fig.add_subplot()
    else:
        fig = ax.figure
    if cone_length is None:
        if shape is not None:
            cone_length = 0.25 * shape.size
        else:
            pts = np.vstack([c.points for c in (candidates, fingers) if c is not None] or [np.zeros((1, 2))])
            spread = float(np.linalg.norm(pts - pts.mean(axis=0), axis=1).max())
            cone_length = 0.25 * (spread if spread > 0 else 1.0)
    L = float(cone_length)

    if shape is not None:
        if hasattr(shape, "outline"):
            ax.add_patch(PolygonPatch(shape.outline(), closed=True, facecolor="0.92", edgecolor="0.2",
                                      linewidth=1.5, zorder=1))
        else:
            ax.plot(shape.points[:, 0], shape.points[:, 1], ".", color="0.4", markersize=3, zorder=1,
                    label="boundary points")
        ax.plot(*shape.centroid, "+", color="0.3", markersize=10, zorder=2)
    if candidates is not None and len(candidates):
        ax.plot(candidates.points[:, 0], candidates.points[:, 1], ".", color="tab:blue", markersize=3,
                zorder=3, label=f"candidates ({len(candidates)})")
    if fingers is not None and len(fingers):
        p, n = fingers.points, fingers.normals
        t = fingers.tangent_frame()
        mu = np.where(fingers.model == HARD, fingers.friction, 0.0)[:, None]
        for k in np.flatnonzero(mu[:, 0] > 0):
            wedge = np.array([p[k], p[k] - L * (n[k] + mu[k] * t[k]), p[k] - L * (n[k] - mu[k] * t[k])])
            ax.add_patch(PolygonPatch(wedge, closed=True, facecolor="tab:orange", alpha=0.35,
                                      edgecolor="tab:orange", zorder=4))
        tail = p - L * n
        ax.quiver(tail[:, 0], tail[:, 1], L * n[:, 0], L * n[:, 1], angles="xy", scale_units="xy",
                  scale=1, color="tab:red", width=0.006, zorder=5)
        ax.plot(p[:, 0], p[:, 1], "o", color="tab:red", markersize=7, zorder=6,
                label=f"fingers ({len(fingers)})")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.1)
    if title:
        ax.set_title(title)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize="small")
    if path is not None:
        fig.savefig(path, dpi=120, bbox_inches="tight")
    return fig


def plot_contacts(contacts, **kwargs):
    """Draw contacts as fingers (with cones): ``plot_planar(fingers=contacts, **kwargs)``."""
    return plot_planar(fingers=contacts, **kwargs)
