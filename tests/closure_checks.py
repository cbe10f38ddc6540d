"""Independent numpy checks and random grasps for the closure tests.

Nothing here calls the code under test to decide anything: wrenches are
rebuilt from the raw points and normals, cones are sampled from their
definitions in docs/conventions.md, and certificates are re-checked from first
principles. (The only library call is `ContactSet.tangent_frame`, used to
rebuild the m inscribed edges of a polyhedral cone, whose orientation is a
convention of the library; the frame itself is tested in test_contacts.py.)
"""

from __future__ import annotations

import numpy as np

CERT_TOL = 1e-6


# --------------------------------------------------------------------------- wrenches
def cross2(r, f):
    """z-component of the planar cross product r × f, row-wise."""
    r, f = np.atleast_2d(r), np.atleast_2d(f)
    return r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0]


def wrench_of(p, f, c, rho, moment=0.0, axis=None):
    """(f, ((p − c) × f + moment·axis) / ρ) for one force, built by hand."""
    p, f, c = (np.asarray(a, dtype=float) for a in (p, f, c))
    if p.shape[0] == 2:
        return np.array([f[0], f[1], cross2(p - c, f)[0] / rho])
    tau = np.cross(p - c, f)
    if axis is not None:
        tau = tau + moment * np.asarray(axis, dtype=float)
    return np.concatenate([f, tau / rho])


def own_frame(n):
    """A right-handed orthonormal (u, v) ⊥ n of our own (Gram-Schmidt on a random-free axis)."""
    n = np.asarray(n, dtype=float)
    n = n / np.linalg.norm(n)
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.6 else np.array([0.0, 1.0, 0.0])
    u = a - (a @ n) * n
    u /= np.linalg.norm(u)
    return u, np.cross(n, u)


def sampled_generators(contacts, i, cone, samples=360):
    """(forces, moments) of generators of contact i's cone, from docs/conventions.md's definitions.

    Exact cones are sampled densely (`samples` rays on the boundary); polyhedral
    cones give exactly their m inscribed edges (in the library's tangent frame).
    """
    n = contacts.normals[i]
    mu = float(contacts.friction[i])
    gamma = float(contacts.torsion[i])
    model = str(contacts.models[i])
    d = contacts.dim
    if model == "frictionless" or (mu == 0 and not (model == "soft" and gamma > 0)):
        return n[None, :], np.zeros(1)
    if d == 2:
        t = np.array([-n[1], n[0]])
        return np.array([n + mu * t, n - mu * t]), np.zeros(2)
    if cone == "exact":
        u, v = own_frame(n)
        if model == "hard":
            th = 2 * np.pi * np.arange(samples) / samples
            F = n[None, :] + mu * (np.cos(th)[:, None] * u + np.sin(th)[:, None] * v)
            return F, np.zeros(samples)
        # soft, elliptic: (a, b, d) on the unit sphere: force n + μ(a u + b v), moment γ d
        rng = np.random.default_rng(12345)
        s = rng.normal(size=(samples * 4, 3))
        s /= np.linalg.norm(s, axis=1, keepdims=True)
        F = n[None, :] + mu * (s[:, :1] * u + s[:, 1:2] * v)
        return F, gamma * s[:, 2]
    m = int(cone)
    uv = contacts.tangent_frame()[i]
    th = 2 * np.pi * np.arange(m) / m
    E = n[None, :] + mu * (np.cos(th)[:, None] * uv[0] + np.sin(th)[:, None] * uv[1])
    if model == "soft":
        return np.repeat(E, 2, axis=0), np.tile([gamma, -gamma], m)
    return E, np.zeros(m)


def generator_wrenches(contacts, cone, center, scale, samples=360):
    """(d_w, N) wrenches of all (sampled) generators, built by hand."""
    cols = []
    for i in range(len(contacts)):
        F, M = sampled_generators(contacts, i, cone, samples)
        for f, mom in zip(F, M):
            cols.append(wrench_of(contacts.points[i], f, center, scale, mom, contacts.normals[i]))
    return np.array(cols).T


def sort_columns(W, decimals=9):
    """Columns in lexicographic order, to compare matrices up to column order."""
    W = np.round(np.asarray(W, dtype=float), decimals) + 0.0
    order = np.lexsort(W[::-1])
    return W[:, order]


# ------------------------------------------------------------------------ certificates
def assert_closed_certificate(result, contacts, atol=1e-6):
    """The internal forces of a "closed" answer balance and sit strictly inside every cone."""
    assert result.closed
    assert result.certificate is not None
    assert result.certificate.kind == "internal_force"
    F = np.asarray(result.forces)
    k, d = len(contacts), contacts.dim
    assert F.shape == (k, d)
    tors = np.zeros(k) if result.torsion is None else np.asarray(result.torsion)
    p, n, c = contacts.points, contacts.normals, np.asarray(result.center)
    # Σ fᵢ ≈ 0 and Σ (pᵢ − c) × fᵢ (+ τᵢ nᵢ) ≈ 0, recomputed here
    assert np.allclose(F.sum(axis=0), 0.0, atol=atol), F.sum(axis=0)
    if d == 2:
        torque = cross2(p - c, F).sum()
    else:
        torque = np.cross(p - c, F).sum(axis=0) + (tors[:, None] * n).sum(axis=0)
    assert np.allclose(torque, 0.0, atol=atol), torque
    # Normalisation (Ferrari-Canny): normal forces add up to 1
    cn = np.einsum("ij,ij->i", F, n)
    assert abs(cn.sum() - 1.0) < 1e-6
    for i, model in enumerate(contacts.models):
        t = F[i] - cn[i] * n[i]
        mu, gamma = contacts.friction[i], contacts.torsion[i]
        assert cn[i] > 1e-9, f"contact {i} pushes with {cn[i]}"
        if model == "frictionless" or (mu == 0 and model != "soft"):
            assert np.linalg.norm(t) < 1e-7 and abs(tors[i]) < 1e-12
        elif model == "hard":
            assert np.linalg.norm(t) < mu * cn[i], (i, t, mu, cn[i])
            assert abs(tors[i]) < 1e-12
        else:  # soft: elliptic (exact) or box (polyhedral); both strict
            if result.cone == "exact":
                a = np.linalg.norm(t) / mu if mu > 0 else 0.0
                b = abs(tors[i]) / gamma if gamma > 0 else 0.0
                assert np.hypot(a, b) < cn[i]
            else:
                assert np.linalg.norm(t) < mu * cn[i] or mu == 0
                assert abs(tors[i]) < gamma * cn[i] or gamma == 0


def assert_unresisted_certificate(result, contacts, cone=None, tol=CERT_TOL):
    """u is a unit wrench with uᵀw ≥ −tol for every (sampled) cone generator wrench."""
    assert not result.closed
    cert = result.certificate
    assert cert is not None and cert.kind == "unresisted_wrench"
    u = np.asarray(cert.wrench)
    assert u.shape == (contacts.wrench_dim,)
    assert abs(np.linalg.norm(u) - 1.0) < 1e-9
    cone = result.cone if cone is None else cone
    G = generator_wrenches(contacts, cone, result.center, result.scale)
    worst = float((u @ G).min())
    assert worst >= -tol, f"u violates a dual cone by {-worst}"
    return u


# ------------------------------------------------------------------------- random grasps
def random_rotation(rng, d):
    """A uniformly random proper rotation (det +1) of R^d."""
    Q, R = np.linalg.qr(rng.normal(size=(d, d)))
    Q = Q * np.sign(np.diag(R))
    if np.linalg.det(Q) < 0:
        Q[:, 0] = -Q[:, 0]
    return Q


def random_grasp(rng, d, k, friction=0.0, spread=0.8):
    """k contacts on a unit circle/sphere, normals inward tilted by up to ~spread rad."""
    P = rng.normal(size=(k, d))
    P /= np.linalg.norm(P, axis=1, keepdims=True)
    P *= rng.uniform(0.6, 1.4, size=(k, 1))
    N = -P / np.linalg.norm(P, axis=1, keepdims=True) + spread * rng.normal(size=(k, d))
    return P, N


# ------------------------------------------------------------ hand-built textbook grasps
def cube_seven_closing():
    """Seven frictionless contacts closing the cube [-1, 1]³ (derivation in test_analysis.py).

    Wrenches (c = 0): torque p × n with p × e_x = (0, pz, −py), p × e_y = (−pz, 0, px),
    p × e_z = (py, −px, 0):
      1 p=(−1, .5, .5)  n=+x  w=( 1, 0, 0,  0, .5, −.5)
      2 p=( 1,−.5, .5)  n=−x  w=(−1, 0, 0,  0,−.5, −.5)
      3 p=(.5, −1, .5)  n=+y  w=( 0, 1, 0,−.5,  0,  .5)
      4 p=(−.5, 1,−.5)  n=−y  w=( 0,−1, 0,−.5,  0,  .5)
      5 p=(.5, .5, −1)  n=+z  w=( 0, 0, 1, .5,−.5,   0)
      6 p=(−.5,.5, −1)  n=+z  w=( 0, 0, 1, .5, .5,   0)
      7 p=( 0,  0,  1)  n=−z  w=( 0, 0,−1,  0,  0,   0)
    W λ = 0: fx λ1 = λ2, fy λ3 = λ4, fz λ5 + λ6 = λ7, τx −λ3 − λ4 + λ5 + λ6 = 0,
    τy λ1 − λ2 − λ5 + λ6 = 0 ⇒ λ5 = λ6, τz −λ1 − λ2 + λ3 + λ4 = 0 ⇒ λ1 = λ3.
    So the null space is spanned by (1, 1, 1, 1, 1, 1, 2) > 0 alone: rank 6, closed.
    """
    from closure import ContactSet

    points = [[-1, .5, .5], [1, -.5, .5], [.5, -1, .5], [-.5, 1, -.5],
              [.5, .5, -1], [-.5, .5, -1], [0, 0, 1]]
    normals = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, 1], [0, 0, -1]]
    return ContactSet(points, normals)


def cube_seven_misplaced():
    """Seven frictionless contacts on the cube that do NOT close it (rank 6, margin 0).

    Wrenches (c = 0):
      1 p=(−1, .5, .5)  n=+x  w=( 1, 0, 0,  0, .5, −.5)
      2 p=( 1,−.5,−.5)  n=−x  w=(−1, 0, 0,  0, .5, −.5)
      3 p=(.5, −1,−.5)  n=+y  w=( 0, 1, 0, .5,  0,  .5)
      4 p=(−.5, 1, .5)  n=−y  w=( 0,−1, 0, .5,  0,  .5)
      5 p=(.5, .5, −1)  n=+z  w=( 0, 0, 1, .5,−.5,   0)
      6 p=(−.5,−.5,−1)  n=+z  w=( 0, 0, 1,−.5, .5,   0)
      7 p=( 0,  0,  1)  n=−z  w=( 0, 0,−1,  0,  0,   0)
    W λ = 0: λ1 = λ2, λ3 = λ4, λ5 + λ6 = λ7; τz: −λ1 − λ2 + λ3 + λ4 = 0 ⇒ λ1 = λ3;
    τy: λ1 + λ2 − λ5 + λ6 = 0 and τx: λ3 + λ4 + λ5 − λ6 = 0 add to 4λ1 = 0.
    Null space: (0, 0, 0, 0, 1, 1, 2): one vector, not strictly positive ⇒ not
    closed, margin 0 (the only internal force gives the x and y pairs zero weight).
    """
    from closure import ContactSet

    points = [[-1, .5, .5], [1, -.5, -.5], [.5, -1, -.5], [-.5, 1, .5],
              [.5, .5, -1], [-.5, -.5, -1], [0, 0, 1]]
    normals = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, 1], [0, 0, -1]]
    return ContactSet(points, normals)


def make_grasp(seed, d, k, mu, model="auto", spread=0.5):
    """`random_grasp` as a ContactSet (soft fingers with torsion 0.05 when asked)."""
    from closure import ContactSet

    rng = np.random.default_rng(seed)
    P, N = random_grasp(rng, d, k, spread=spread)
    if model == "soft":
        return ContactSet(P, N, friction=mu, model="soft", torsion=0.05)
    return ContactSet(P, N, friction=mu)
