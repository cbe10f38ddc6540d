"""Built-in textbook grasps, used by `closure demo`, the docs and the tests.

Each function returns a ContactSet; the docstring says whether it closes
and why.
"""

from __future__ import annotations

import warnings

import numpy as np

from .contacts import ContactSet


def antipodal_square(friction: float = 0.5) -> ContactSet:
    """Two fingers at the middles of opposite sides of the square [-1, 1]².

    Closed for μ > 0: the two cones n ± μt overlap along the line joining
    the points; not closed for μ = 0 (no tangential force, rank 1).
    """
    return ContactSet([[-1.0, 0.0], [1.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]], friction=friction)


def rectangle_four(closing: bool = True) -> ContactSet:
    """Four frictionless fingers on the rectangle [-2, 2] × [-1, 1].

    closing=True: the side pushers are offset in opposite directions, so the
    side normals make torques of one sign and the top and bottom ones of the
    other: the four normals sum to zero with equal weights and span R³, a
    form closure. closing=False: all
    four normal lines pass through (0.5, 0.5), so a torque about that point
    is unresisted.
    """
    normals = [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]]
    if closing:
        points = [[-2.0, 0.5], [2.0, -0.5], [0.5, -1.0], [-0.5, 1.0]]
    else:
        points = [[-2.0, 0.5], [2.0, 0.5], [0.5, -1.0], [0.5, 1.0]]
    return ContactSet(points, normals)


def triangle_three() -> ContactSet:
    """Three frictionless fingers at the edge midpoints of a triangle: never closed.

    Three generators cannot positively span R³ (that needs d_w + 1 = 4).
    """
    v = np.array([[0.0, 0.0], [4.0, 0.0], [1.0, 3.0]])
    mids = (v + np.roll(v, -1, axis=0)) / 2
    edges = np.roll(v, -1, axis=0) - v
    inward = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
    return ContactSet(mids, inward)


def cube_seven() -> ContactSet:
    """Seven frictionless contacts on the cube [-1, 1]³ that close it (margin 1/8).

    x pair: (−1, 0, −½) and (1, −½, −½); y pair: (½, −1, −½) and (0, 1, 0);
    z: two on the bottom, (−½, −½, −1) and (½, 0, −1), one on the top at
    its centre. The null vector of the 6 × 7 wrench matrix is all positive,
    (weights 1/8 except the top contact's 1/4), so the seven normals
    positively span R⁶.
    """
    points = [
        [-1.0, 0.0, -0.5], [1.0, -0.5, -0.5],
        [0.5, -1.0, -0.5], [0.0, 1.0, 0.0],
        [-0.5, -0.5, -1.0], [0.5, 0.0, -1.0], [0.0, 0.0, 1.0],
    ]
    normals = [
        [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0], [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0],
    ]
    return ContactSet(points, normals)


def cube_six() -> ContactSet:
    """Six frictionless contacts at the face centres of a cube: never closed.

    Six generators cannot positively span R⁶; here all normals also pass
    through the centre, so no torque at all can be resisted.
    """
    eye = np.eye(3)
    points = np.concatenate([-eye, eye])
    return ContactSet(points, -points)


def sphere_three(friction: float = 0.5) -> ContactSet:
    """Three hard contacts on the unit sphere's equator, 120° apart: closed for μ > 0."""
    angles = 2.0 * np.pi * np.arange(3) / 3
    points = np.stack([np.cos(angles), np.sin(angles), np.zeros(3)], axis=1)
    return ContactSet(points, -points, friction=friction)


def box_two(model: str = "soft", friction: float = 0.5, torsion: float = 0.1) -> ContactSet:
    """Two contacts at the centres of opposite faces of a box, along x.

    Hard contacts cannot resist a torque about the x axis joining them (their
    forces all cut that axis); soft fingers can, through torsion: closed.
    ``torsion`` applies to soft contacts only.
    """
    points = [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]
    normals = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]
    return ContactSet(points, normals, friction=friction, model=model,
                      torsion=torsion if model == "soft" else 0.0)


def disc_normals(count: int = 6, radius: float = 1.0) -> ContactSet:
    """`count` frictionless normal contacts on a disc: never closed (no torque)."""
    angles = 2.0 * np.pi * np.arange(count) / count
    points = radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    return ContactSet(points, -points)


def disc(count: int = 6, radius: float = 1.0) -> ContactSet:
    """Deprecated name of `disc_normals` (a ContactSet; the shape is `closure.shapes.disc`)."""
    warnings.warn("closure.examples.disc is deprecated: use closure.examples.disc_normals "
                  "(closure.shapes.disc is the disc shape)", DeprecationWarning, stacklevel=2)
    return disc_normals(count, radius)


def catalog() -> list[tuple[str, ContactSet, str | int]]:
    """(name, ContactSet, cone) of the grasps `closure demo` analyses."""
    return [
        ("square, 2 antipodal, mu=0.5", antipodal_square(0.5), "exact"),
        ("square, 2 antipodal, mu=0", antipodal_square(0.0), "exact"),
        ("rectangle, 4 frictionless", rectangle_four(True), "exact"),
        ("rectangle, 4 misplaced", rectangle_four(False), "exact"),
        ("triangle, 3 frictionless", triangle_three(), "exact"),
        ("disc, 6 frictionless", disc_normals(6), "exact"),
        ("cube, 7 frictionless", cube_seven(), "exact"),
        ("cube, 6 frictionless", cube_six(), "exact"),
        ("sphere, 3 hard mu=0.5 (SOCP)", sphere_three(0.5), "exact"),
        ("sphere, 3 hard mu=0.5 (8 edges)", sphere_three(0.5), 8),
        ("box, 2 hard mu=0.5", box_two("hard"), "exact"),
        ("box, 2 soft mu=0.5 gamma=0.1", box_two("soft"), "exact"),
    ]
