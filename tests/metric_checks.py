"""Shared helpers of the metric tests: random sphere grasps and the hand computations.

Wrenches are rebuilt here from the raw points and normals with np.cross and hulls
with scipy's ConvexHull called directly, never by the code under test; the one
library call is `ContactSet.tangent_frame`, the convention that places the m
polyhedral edges (tests/closure_checks.py says why).
"""

import numpy as np
from scipy.spatial import ConvexHull

from closure import ContactSet
from closure import metrics as M


def sphere_grasp(seed, k=4, mu=0.5):
    """k hard contacts on the unit sphere pushing inward (as benchmarks.common)."""
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(k, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return ContactSet(p, -p, friction=mu)


def closed_sphere_grasps(n, k=4, mu=0.5):
    """The first n seeds whose grasp is closed with 8 edges (Q1 > 0.02)."""
    out, seed = [], 0
    while len(out) < n:
        cs = sphere_grasp(seed, k, mu)
        if M.epsilon(cs).value > 0.02:
            out.append(cs)
        seed += 1
    return out


def hand_reference(cs):
    """c = mean of the points, ρ = largest distance to it (docs/conventions.md)."""
    c = cs.points.mean(axis=0)
    rho = float(np.linalg.norm(cs.points - c, axis=1).max())
    return c, rho


def hand_edge_wrenches(cs, m, c, rho):
    """Per contact, the (m or 2 or 1, d_w) wrenches of its cone edges, built by hand.

    Edge j of a hard 3D contact: n + μ(cos 2πj/m u + sin 2πj/m v); planar:
    n ± μ t, t = n rotated by +90°; frictionless: n. Wrench (f, (p − c) × f / ρ).
    """
    out = []
    frame = cs.tangent_frame()
    for i in range(len(cs)):
        p, n, mu = cs.points[i], cs.normals[i], cs.friction[i]
        if mu == 0:
            F = n[None, :]
        elif cs.dim == 2:
            t = np.array([-n[1], n[0]])
            F = np.array([n + mu * t, n - mu * t])
        else:
            th = 2 * np.pi * np.arange(m) / m
            u, v = frame[i]
            F = n + mu * (np.cos(th)[:, None] * u + np.sin(th)[:, None] * v)
        if cs.dim == 2:
            r = p - c
            tau = (r[0] * F[:, 1] - r[1] * F[:, 0])[:, None]
        else:
            tau = np.cross(p - c, F)
        out.append(np.hstack([F, tau / rho]))
    return out


def hand_q(points):
    """Inradius about 0 of conv(points ∪ {0}) from scipy's facets: min(−b) if all > 0."""
    P = np.vstack([np.zeros(points.shape[1]), points])
    h = ConvexHull(P)
    beta = -h.equations[:, -1]
    return (float(beta.min()) if beta.min() > 1e-12 else 0.0), h


def cross_polytope(d_w, dim, rho):
    """±e_i in the scaled coordinates (f, τ/ρ), i.e. ±ρ e_i on the torque rows physically."""
    T = np.vstack([np.eye(d_w), -np.eye(d_w)])
    T[:, dim:] *= rho
    return T
