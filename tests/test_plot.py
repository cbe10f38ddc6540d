"""Tests of closure.plot: figures are made, saved as PNG, cones drawn outside the object."""

import numpy as np
import pytest

pytest.importorskip("matplotlib",
                    reason="matplotlib (optional, closure-toolkit[plot]) is not installed")

from matplotlib.figure import Figure  # noqa: E402
from matplotlib.path import Path  # noqa: E402

from closure import ContactSet, plot, shapes  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
L_SHAPE = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]


def wedges(ax, outline_vertices):
    """The filled patches other than the shape's outline."""
    outline = np.asarray(outline_vertices, dtype=float)
    return [p for p in ax.patches
            if not (len(p.get_xy()) == len(outline) + 1 and np.allclose(p.get_xy()[:-1], outline))]


def test_polygon_with_candidates_and_fingers_writes_png(tmp_path):
    poly = shapes.polygon(L_SHAPE)
    candidates = poly.sample_boundary(spacing=0.1)
    fingers = candidates[[3, 25, 47, 70]].with_friction([0.5, 0.0, 0.3, 0.8])
    path = tmp_path / "grasp.png"
    fig = plot.plot_planar(poly, candidates, fingers, path=path, title="L-shape")
    assert isinstance(fig, Figure)
    data = path.read_bytes()
    assert len(data) > 1000 and data[:8] == PNG_SIGNATURE
    ax = fig.axes[0]
    assert ax.get_title() == "L-shape" and ax.get_aspect() == 1.0
    # one wedge per finger with friction; apex at the contact, the rest outside the object
    cones = wedges(ax, L_SHAPE)
    assert len(cones) == 3
    inside = Path(np.asarray(L_SHAPE, dtype=float))
    apexes = []
    for patch in cones:
        xy = patch.get_xy()
        apexes.append(xy[0])
        assert not inside.contains_points(xy[1:3]).any()
    assert np.allclose(np.sort(np.array(apexes), axis=0),
                       np.sort(fingers.points[[0, 2, 3]], axis=0))


def test_cone_edges_are_n_plus_minus_mu_t_backwards():
    sq = shapes.box([2.0, 2.0])
    finger = ContactSet([[0.0, -1.0]], [[0.0, 1.0]], friction=0.5)
    fig = plot.plot_planar(sq, fingers=finger, cone_length=0.4)
    (cone,) = wedges(fig.axes[0], sq.outline())
    xy = cone.get_xy()[:3]
    # p − L(n ± μt) with n = (0, 1), t = (−1, 0), μ = 0.5, L = 0.4
    expect = {(0.0, -1.0), (0.2, -1.4), (-0.2, -1.4)}
    assert {tuple(np.round(p, 12) + 0.0) for p in xy} == expect


def test_other_planar_shapes_and_shortcut(tmp_path):
    e = shapes.ellipse(2.0, 1.0)
    fig = plot.plot_planar(e, fingers=e.sample_boundary(n=3, friction=0.4))
    assert isinstance(fig, Figure)
    th = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    pts = np.stack([np.cos(th), np.sin(th)], 1)
    cloud = shapes.point_cloud(pts, pts)
    plot.plot_planar(cloud, candidates=cloud.sample_boundary())
    path = tmp_path / "fingers.png"
    grasp = ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], friction=0.5)
    fig = plot.plot_contacts(grasp, path=path)
    assert path.read_bytes()[:8] == PNG_SIGNATURE


def test_draws_into_given_axes():
    fig = Figure()
    ax = fig.add_subplot()
    disc = shapes.disc(1.0)
    out = plot.plot_planar(disc, candidates=disc.sample_boundary(n=20), ax=ax)
    assert out is fig and len(ax.lines) >= 1


def test_rejects_spatial_input():
    with pytest.raises(ValueError, match="shape must be a planar"):
        plot.plot_planar(shapes.sphere(1.0))
    with pytest.raises(ValueError, match="fingers must be planar"):
        plot.plot_planar(fingers=shapes.sphere(1.0).sample_boundary(n=4))
    with pytest.raises(ValueError, match="candidates must be a ContactSet"):
        plot.plot_planar(candidates=np.zeros((3, 2)))
