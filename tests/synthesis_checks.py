"""Helpers of the synthesis tests, written independently of closure.synthesis."""

import itertools

import numpy as np
from scipy.spatial import ConvexHull

from closure import ContactSet, force_closure, shapes
from closure.synthesis import Synthesis

from closure_checks import assert_closed_certificate, generator_wrenches


def has_parallel_edges(vertices, sin_tol=0.05):
    """True when two edges of the polygon are (nearly) parallel: |sin ∠(e_i, e_j)| < sin_tol."""
    v = np.asarray(vertices, dtype=float)
    e = np.roll(v, -1, axis=0) - v
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    cross = np.abs(e[:, None, 0] * e[None, :, 1] - e[:, None, 1] * e[None, :, 0])
    np.fill_diagonal(cross, 1.0)
    return bool(cross.min() < sin_tol)


def convex_polygon_vertices(points):
    """CCW hull vertices of planar points (scipy's ConvexHull orders 2D vertices CCW)."""
    hull = ConvexHull(np.asarray(points, dtype=float))
    return hull.points[hull.vertices]


def random_convex_polygon(rng, m=8, min_edge=0.15):
    """A random convex polygon (hull of m normal points) without parallel or tiny edges."""
    while True:
        v = convex_polygon_vertices(rng.normal(size=(m, 2)))
        e = np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1)
        if not has_parallel_edges(v) and e.min() > min_edge:
            return shapes.polygon(v)


def random_polytope_candidates(rng, m=12, per_face=3):
    """Frictionless candidates inside the facets of the hull of m random 3D points.

    Each facet (a triangle, scipy's ``equations`` a·x + b ≤ 0 inside with a the
    outward unit normal) gets `per_face` interior points at fixed barycentric
    coordinates; the inward normal is −a.
    """
    P = rng.normal(size=(m, 3))
    hull = ConvexHull(P)
    bary = np.array([[0.6, 0.2, 0.2], [0.2, 0.6, 0.2], [0.2, 0.2, 0.6]])[:per_face]
    points, normals = [], []
    for tri, eq in zip(hull.simplices, hull.equations):
        for b in bary:
            points.append(b @ P[tri])
            normals.append(-eq[:3])
    return ContactSet(points, normals, center=P[hull.vertices].mean(axis=0))


def irredundant(contacts, cone="exact"):
    """True when removing any single contact breaks force closure (checked one by one)."""
    k = len(contacts)
    return all(not force_closure(contacts[[j for j in range(k) if j != i]], cone=cone).closed
               for i in range(k))


def assert_valid_grasp(s, candidates, cone="exact"):
    """The Synthesis is a closing grasp re-checked from scratch."""
    assert isinstance(s, Synthesis)
    assert s.found and s.result.closed
    idx = np.asarray(s.indices)
    assert idx.ndim == 1 and idx.size == len(s) and idx.size > 0
    assert np.unique(idx).size == idx.size                      # no finger twice
    assert idx.min() >= 0 and idx.max() < len(candidates)
    # contacts are candidates[indices], point for point
    assert np.array_equal(s.contacts.points, candidates.points[idx])
    assert np.array_equal(s.contacts.normals, candidates.normals[idx])
    # independent re-check: a fresh force_closure on the chosen candidates ...
    assert force_closure(candidates[idx], cone=cone).closed
    # ... and the returned certificate checked against wrenches rebuilt by hand
    assert_closed_certificate(s.result, s.contacts)


def own_wrenches(contacts, center, scale):
    """(d_w, N) generator wrenches built by hand (closure_checks), exact planar cones."""
    return generator_wrenches(contacts, "exact", center, scale)


def brute_force_minimum(candidates, center, scale):
    """Smallest closing subset size by enumeration, smallest size first.

    Returns (m, bound, subset) where bound is the largest, over the closing subsets
    of size m, of σ_min(W_S)·s*/(1 + s*) — a robustness margin ε for which the
    MILP can use S (see test_milp_equals_brute_force_minimum for the derivation).
    """
    k = len(candidates)
    for m in range(1, k + 1):
        best = None
        for S in itertools.combinations(range(k), m):
            sub = candidates[list(S)]
            r = force_closure(sub)
            if not r.closed:
                continue
            sigma = np.linalg.svd(own_wrenches(sub, center, scale), compute_uv=False)[-1]
            bound = sigma * r.margin / (1.0 + r.margin)
            if best is None or bound > best[0]:
                best = (bound, S)
        if best is not None:
            return m, best[0], best[1]
    return None, 0.0, ()


#: 16 evenly spread candidates on a 2 × 1 rectangle (its closure minimum is 4 fingers)
CANDS = shapes.box([2.0, 1.0]).sample_boundary(n=16)
