"""Tests of closure.chains: planar serial chains of rigid bodies joined by hinges.

Every expected value is derived in the comment beside it or computed here
independently of closure.chains: generalized forces from a forward-kinematics
model written in this file and differentiated by finite differences, closure
of d + 1 generators from their null vector in numpy.

Notation. A chain of n bodies has q = (x, y, θ, φ_0, …, φ_(n−2)) ∈ R^(n+2): the
base pose (a translation and a rotation about the chain's center c), then the
joint angles (φ_k turns everything beyond joint k about the moved hinge point).
A force f at a point p of body b has the generalized force Jᵀf, J = ∂p/∂q; its
rows are (f_x, f_y, (p − c) × f, (p − J_0) × f, …) with zeros in the joint rows
k ≥ b, and closure.chains divides the torque rows by the torque scale ρ
(`chain.scale`), which changes no sign and no rank. r × f = r_x f_y − r_y f_x.
"""

import os
import sys

import numpy as np
import pytest

from closure import (Chain, ContactSet, chain_equilibrium, chain_force_closure, chain_synthesize,
                     force_closure, shapes, synthesize)

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
EXAMPLES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "examples")


# =============================================================== independent helpers
def rot(a):
    return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])


def forward_kinematics(q, point, b, joints, center):
    """World position of `point` of body b at configuration q (reference: q = 0).

    The base pose turns everything by θ about c and shifts it by (x, y); then,
    for k = 0 … b − 1, joint k turns everything beyond it (the point and the
    later hinges) by φ_k about hinge k where it now is.
    """
    x, y, theta = q[:3]
    phi = q[3:]
    R = rot(theta)
    p = center + R @ (np.asarray(point, float) - center) + [x, y]
    hinges = [center + R @ (J - center) + [x, y] for J in joints]
    for k in range(b):
        Rk = rot(phi[k])
        pivot = hinges[k]
        p = pivot + Rk @ (p - pivot)
        hinges = hinges[:k + 1] + [pivot + Rk @ (h - pivot) for h in hinges[k + 1:]]
    return p


def numeric_jacobian(point, b, joints, center, h=1e-6):
    """(2, n + 2) Jacobian ∂p/∂q at q = 0 by central differences (error O(h²))."""
    d = len(joints) + 3
    J = np.zeros((2, d))
    for i in range(d):
        e = np.zeros(d)
        e[i] = h
        J[:, i] = (forward_kinematics(e, point, b, joints, center)
                   - forward_kinematics(-e, point, b, joints, center)) / (2 * h)
    return J


def numeric_generalized_forces(chain, points, forces, body):
    """Jᵀf per contact, torque rows divided by chain.scale (the module's convention)."""
    cols = []
    for p, f, b in zip(points, forces, body):
        g = numeric_jacobian(p, int(b), chain.joints, chain.center).T @ f
        g[2:] /= chain.scale
        cols.append(g)
    return np.array(cols).T


def positively_spans_with_d_plus_1(W):
    """d + 1 vectors positively span R^d ⇔ rank d and the (1-dim) null vector has one strict sign.

    (Rank d: the null space is a line ℝv. If v > 0, −w_j = Σ_(i≠j) (v_i/v_j) w_i, so every
    −w_j, hence every vector, is a positive combination. Conversely a positive combination
    Σλw = −w_0 gives a null vector λ + e_0 > 0.) Returns (spans, v normalised to Σv = 1).
    """
    d, m = W.shape
    assert m == d + 1
    if np.linalg.matrix_rank(W, tol=1e-9) < d:
        return False, None
    v = np.linalg.svd(W)[2][-1]
    v = v / v.sum()
    return bool(v.min() > 1e-9), v


def rectangles(n, w=2.0, h=1.0):
    """n rectangles [k w, (k+1) w] × [0, h] end to end; hinge k at the shared edge midpoint."""
    bodies = [shapes.polygon([[k * w, 0], [(k + 1) * w, 0], [(k + 1) * w, h], [k * w, h]])
              for k in range(n)]
    joints = [[(k + 1) * w, h / 2] for k in range(n - 1)]
    return joints, bodies


def rectangle_cloud(x0, x1, h=1.0, step=0.125):
    """The rectangle [x0, x1] × [0, h] as a point cloud: points every `step` along each edge
    (corners left out: no unique normal there) with OUTWARD normals, as the paper gives it.

    Symmetric about the rectangle's centre, so the cloud's centroid (the mean of the
    points) is the centre ((x0 + x1)/2, h/2).
    """
    pts, out = [], []
    xs = np.arange(x0 + step, x1 - step / 2, step)
    ys = np.arange(step, h - step / 2, step)
    pts += [[x, 0.0] for x in xs]
    out += [[0.0, -1.0]] * len(xs)
    pts += [[x1, y] for y in ys]
    out += [[1.0, 0.0]] * len(ys)
    pts += [[x, h] for x in xs[::-1]]
    out += [[0.0, 1.0]] * len(xs)
    pts += [[x0, y] for y in ys[::-1]]
    out += [[-1.0, 0.0]] * len(ys)
    return shapes.point_cloud(np.array(pts), np.array(out))


def cloud_chain(n):
    """n rectangle clouds [2k, 2k + 2] × [0, 1], hinges at (2k + 2, 1/2)."""
    return Chain([[2.0 * (k + 1), 0.5] for k in range(n - 1)],
                 [rectangle_cloud(2.0 * k, 2.0 * k + 2.0) for k in range(n)])


def contacts_on_clouds(chain, points, body):
    """Contacts at given cloud points, with the clouds' inward normals (the points must be
    points of the clouds: the grasp is built on the data the paper has)."""
    normals = []
    for p, b in zip(points, body):
        cloud = chain.bodies[b]
        i = np.flatnonzero(np.linalg.norm(cloud.points - p, axis=1) < 1e-12)
        assert i.size == 1, f"{p} is not a point of body {b}"
        normals.append(cloud.normals[i[0]])
    return ContactSet(points, normals)


# =============================================================== generalized forces
@pytest.mark.parametrize("n", [2, 3, 4, 5])
def test_generalized_forces_match_numerical_jacobian(n):
    rng = np.random.default_rng(100 + n)
    for trial in range(4):
        joints = rng.uniform(-3, 3, size=(n - 1, 2))
        # the default reference (mean of the joints, their largest distance from it) and a
        # user-given one: both must be Jᵀf with the torque rows divided by chain.scale
        chain = (Chain(joints) if trial % 2 == 0 else
                 Chain(joints, center=rng.uniform(-1, 1, 2), scale=rng.uniform(0.5, 3)))
        k = 7
        points = rng.uniform(-4, 4, size=(k, 2))
        forces = rng.normal(size=(k, 2)) * rng.uniform(0.5, 3, size=(k, 1))
        body = rng.integers(0, n, size=k)
        body[:n] = np.arange(n)                       # every body carries a contact
        expected = numeric_generalized_forces(chain, points, forces, body)
        # frictionless contacts along f: one column per contact, the unit normal f/|f|,
        # so the generalized force of f is |f| times the column
        contacts = ContactSet(points, forces)
        G, owner = chain.generalized_forces(contacts, body)
        assert G.shape == (n + 2, k) and owner.tolist() == list(range(k))
        np.testing.assert_allclose(G * np.linalg.norm(forces, axis=1), expected, atol=1e-7)
        # joint rows beyond a contact's body are zero (f moves nothing there)
        for j in range(k):
            assert not G[3 + body[j]:, j].any()


def test_frictional_columns_are_the_generalized_forces_of_the_cone_edges():
    rng = np.random.default_rng(7)
    chain = Chain(rng.uniform(-2, 2, size=(3, 2)))
    points = rng.uniform(-3, 3, size=(5, 2))
    normals = rng.normal(size=(5, 2))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    mu = np.array([0.2, 0.5, 0.0, 1.0, 0.3])
    body = np.array([0, 1, 2, 3, 3])
    G, owner = chain.generalized_forces(ContactSet(points, normals, friction=mu), body)
    for i in range(5):
        # the planar cone is generated by n ± μ t, t = n turned by 90° (one column when μ = 0)
        t = np.array([-normals[i, 1], normals[i, 0]])
        edges = {tuple(np.round(normals[i] + s * mu[i] * t, 9)) for s in (1, -1)}
        expected = numeric_generalized_forces(chain, [points[i]] * len(edges),
                                              [np.array(e) for e in edges], [body[i]] * len(edges))
        got = G[:, owner == i]
        assert got.shape == expected.shape
        for col in expected.T:                        # the same columns, in any order
            assert np.abs(got - col[:, None]).max(axis=0).min() < 1e-7


# =============================================================== counts of the literature
@pytest.mark.parametrize("n", [2, 3, 4, 5])
def test_never_closed_with_n_plus_2_or_fewer_frictionless_contacts(n):
    # n + 2 (or fewer) vectors cannot positively span R^(n+2): positive spanning needs linear
    # spanning, so they would be a basis w_1 … w_(n+2); but then −w_1 = Σ a_i w_i with a ≥ 0
    # gives (1 + a_1) w_1 + Σ_(i>1) a_i w_i = 0 with a nonzero coefficient, contradicting
    # independence. So no chain of n bodies is closed by n + 2 frictionless contacts.
    rng = np.random.default_rng(n)
    for trial in range(20):
        chain = Chain(rng.uniform(-2, 2, size=(n - 1, 2)))
        k = int(rng.integers(1, n + 3))               # 1 … n + 2 contacts
        points = rng.uniform(-3, 3, size=(k, 2))
        normals = rng.normal(size=(k, 2))
        body = rng.integers(0, n, size=k)
        result = chain_force_closure(chain, ContactSet(points, normals), body)
        assert not result.closed
        assert result.wrench_dim == n + 2
        # its certificate u: every contact's generalized force g_i has g_iᵀu ≥ 0
        G, _ = chain.generalized_forces(ContactSet(points, normals), body)
        u = result.certificate.wrench
        assert np.linalg.norm(u) > 0.5 and (G.T @ u >= -1e-6).all()


@pytest.mark.parametrize("n", [2, 3, 4, 5])
def test_milp_closes_a_chain_of_rectangles_with_exactly_n_plus_3_contacts(n):
    joints, bodies = rectangles(n)
    chain = Chain(joints, bodies)
    candidates, body = chain.sample_boundary(n=16)
    assert set(body.tolist()) == set(range(n))
    plan = chain_synthesize(chain, candidates, body, method="milp")
    # at least n + 3 (test above); the minimum is n + 3, proven by the solver
    assert plan.found and plan.optimal and len(plan) == n + 3
    # independent check: n + 3 generalized forces from the numerical Jacobian positively
    # span R^(n+2) (a strictly one-signed null vector)
    chosen = candidates[plan.indices]
    W = numeric_generalized_forces(chain, chosen.points, chosen.normals, body[plan.indices])
    spans, _ = positively_spans_with_d_plus_1(W)
    assert spans
    # minimal: without any one of its contacts the chain is not closed (count argument)
    for j in range(len(plan)):
        rest = np.delete(plan.indices, j)
        assert not chain_force_closure(chain, candidates[rest], body[rest]).closed


def test_a_chain_with_all_joints_actuated_and_unbounded_is_one_rigid_body():
    # unbounded actuators take any joint torque: the joint rows drop out, the chain behaves as
    # one rigid body with wrenches in R^3, and 3 + 1 = 4 frictionless contacts suffice
    joints, bodies = rectangles(3)
    rigid = Chain(joints, bodies, actuated=[True, True])
    assert rigid.free_rows.tolist() == [3, 4]
    candidates, body = rigid.sample_boundary(n=16)
    plan = chain_synthesize(rigid, candidates, body, method="milp")
    assert plan.found and plan.optimal and len(plan) == 4
    assert plan.result.wrench_dim == 3
    # the same 4 contacts close the union of the rectangles as one rigid body ...
    assert force_closure(candidates[plan.indices], center=rigid.center, scale=rigid.scale).closed
    # ... whose own minimum is also 4 (d_w + 1 = 4 in the plane)
    assert len(synthesize(candidates, method="milp")) == 4
    # with passive joints the same 4 contacts do not close it (4 < n + 3 = 6)
    passive = Chain(joints, bodies)
    assert not chain_force_closure(passive, candidates[plan.indices], body[plan.indices]).closed


def test_bounded_actuators_do_not_change_closure():
    # K + B = R^d with K a closed convex cone and B bounded forces K = R^d (else some u ≠ 0
    # has uᵀk ≥ 0 on K and uᵀ(K + B) is bounded below), so finite torque limits leave the
    # closure answer that of passive joints
    joints, bodies = rectangles(3)
    candidates, body = Chain(joints, bodies).sample_boundary(n=12)
    rng = np.random.default_rng(3)
    for k in (4, 6, 9, 12):
        idx = rng.choice(len(candidates), size=k, replace=False)
        passive = chain_force_closure(Chain(joints, bodies), candidates[idx], body[idx])
        limited = chain_force_closure(Chain(joints, bodies, actuated=[True, True],
                                            torque_limits=[2.0, 5.0]), candidates[idx], body[idx])
        assert limited.closed == passive.closed and limited.wrench_dim == 5


# =============================================================== the paper's setting
#: two rectangle clouds [0, 2] × [0, 1] and [2, 4] × [0, 1], hinge (2, 1/2); c = the mean of
#: the clouds' centroids (1, 1/2) and (3, 1/2) = (2, 1/2), which is also the hinge.
#: Closing grasp: A (2.5, 0) up and B (3, 1) down on body 1; C (0, 1/4) and D (0, 3/4) pushing
#: +x on body 0; E (4, 3/4) pushing −x on body 1. Unscaled generalized forces
#: (f_x, f_y, (p − c) × f, (p − J_0) × f), with c = J_0:
#:   A: r = (1/2, −1/2), f = (0, 1):  (0,  1,  1/2,  1/2)
#:   B: r = (1, 1/2),    f = (0, −1): (0, −1, −1,   −1)
#:   C: r = (−2, −1/4),  f = (1, 0):  (1,  0,  1/4,  0)    (body 0: no joint row)
#:   D: r = (−2, 1/4),   f = (1, 0):  (1,  0, −1/4,  0)
#:   E: r = (2, 1/4),    f = (−1, 0): (−1, 0,  1/4,  1/4)
#: λ = (1, 1, 1, 1, 2) balances them: f_x 1 + 1 − 2, f_y 1 − 1, base 1/2 − 1 + 1/4 − 1/4 + 1/2,
#: joint 1/2 − 1 + 1/2, all 0; the 4 × 5 matrix has rank 4, so λ spans its null space and,
#: being positive, the five positively span R^4: closed, margin min λ/Σλ = 1/6.
TWO_CLOSED = ([[2.5, 0.0], [3.0, 1.0], [0.0, 0.25], [0.0, 0.75], [4.0, 0.75]], [1, 1, 0, 0, 1])
#: Not closed: B moved to (1, 1) on body 0. Body 1 keeps A (joint torque +1/2) and E (+1/4):
#: the joint row of every generalized force is ≥ 0, so no combination has a negative joint
#: torque, and u = e_joint is an unresisted direction (g_iᵀu ≥ 0 for all i).
TWO_OPEN = ([[2.5, 0.0], [1.0, 1.0], [0.0, 0.25], [0.0, 0.75], [4.0, 0.75]], [1, 0, 0, 0, 1])
#: three clouds [0,2], [2,4], [4,6] × [0,1], hinges (2, 1/2), (4, 1/2), c = (3, 1/2).
#: A (1.5, 0) up on 0; B (2.5, 1), C (3.5, 1) down on 1; D (4.5, 0) up on 2; E (0, 1/4) +x
#: on 0; F (6, 1/4) −x on 2. Unscaled (f_x, f_y, base about c, joint 0 about (2, 1/2),
#: joint 1 about (4, 1/2)):
#:   A: (0,  1, −3/2,  0,    0)        B: (0, −1,  1/2, −1/2, 0)
#:   C: (0, −1, −1/2, −3/2,  0)        D: (0,  1,  3/2,  5/2, 1/2)
#:   E: (1,  0,  1/4,  0,    0)        F: (−1, 0, −1/4, −1/4, −1/4)
#: λ = (1, 1, 1, 1, 2, 2): f_x 2 − 2; f_y 1 − 1 − 1 + 1; base −3/2 + 1/2 − 1/2 + 3/2 + 1/2 − 1/2;
#: joint 0 −1/2 − 3/2 + 5/2 − 1/2; joint 1 1/2 − 1/2: all 0, rank 5: closed, margin 2/16 = 1/8.
THREE_CLOSED = ([[1.5, 0.0], [2.5, 1.0], [3.5, 1.0], [4.5, 0.0], [0.0, 0.25], [6.0, 0.25]],
                [0, 1, 1, 2, 0, 2])
#: Not closed: F moved up to (6, 3/4): its joint-1 torque is (2, 1/4) × (−1, 0) = +1/4, D's is
#: +1/2 and no other contact is beyond joint 1, so nothing can give a negative joint-1 torque.
THREE_OPEN = ([[1.5, 0.0], [2.5, 1.0], [3.5, 1.0], [4.5, 0.0], [0.0, 0.25], [6.0, 0.75]],
              [0, 1, 1, 2, 0, 2])


@pytest.mark.parametrize("n, closed, open_, margin", [(2, TWO_CLOSED, TWO_OPEN, 1 / 6),
                                                      (3, THREE_CLOSED, THREE_OPEN, 1 / 8)])
def test_point_cloud_chains_analysed(n, closed, open_, margin):
    chain = cloud_chain(n)
    np.testing.assert_allclose(chain.center, [n, 0.5])
    grasp = contacts_on_clouds(chain, *closed)
    result = chain_force_closure(chain, grasp, closed[1])
    assert result.closed and result.wrench_dim == n + 2
    assert result.margin == pytest.approx(margin, abs=1e-6)
    W = numeric_generalized_forces(chain, grasp.points, grasp.normals, closed[1])
    spans, v = positively_spans_with_d_plus_1(W)
    assert spans
    derived = [1, 1, 1, 1, 2] if n == 2 else [1, 1, 1, 1, 2, 2]      # the λ of the comments
    np.testing.assert_allclose(v, np.array(derived) / sum(derived), atol=1e-9)

    bad = contacts_on_clouds(chain, *open_)
    result = chain_force_closure(chain, bad, open_[1])
    assert not result.closed
    G, _ = chain.generalized_forces(bad, open_[1])
    last_joint = np.zeros(n + 2)
    last_joint[-1] = 1.0
    assert (G.T @ last_joint >= 0).all()              # the derived unresisted direction
    assert (G.T @ result.certificate.wrench >= -1e-6).all()


@pytest.mark.parametrize("n", [2, 3])
def test_point_cloud_chains_synthesised_and_plotted(n, tmp_path):
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    from closure.plot import plot_chain

    chain = cloud_chain(n)
    candidates, body = chain.sample_boundary()
    # every cloud point, less those on a shared edge (inside the other body) and at a hinge:
    # 44 points per rectangle (15 + 7 + 15 + 7), the shared edge's 7 dropped on both sides
    assert len(candidates) == 44 * n - 2 * 7 * (n - 1)
    assert chain_force_closure(chain, candidates, body).closed          # fingers everywhere
    plan = chain_synthesize(chain, candidates, body, method="milp")
    assert plan.found and plan.optimal and len(plan) == n + 3           # 5 and 6
    W = numeric_generalized_forces(chain, plan.contacts.points, plan.contacts.normals,
                                   body[plan.indices])
    assert positively_spans_with_d_plus_1(W)[0]
    greedy = chain_synthesize(chain, candidates, body, method="greedy")
    assert greedy.found and n + 3 <= len(greedy) <= 2 * (n + 2)         # Steinitz: ≤ 2d

    path = tmp_path / f"chain{n}.png"
    fig = plot_chain(chain, candidates, body, plan.contacts, body[plan.indices], path=path,
                     title=f"{n} clouds")
    assert isinstance(fig, Figure)
    data = path.read_bytes()
    assert len(data) > 1000 and data[:8] == PNG_SIGNATURE
    ax = fig.axes[0]
    assert ax.get_title() == f"{n} clouds"
    # the joints as one line of n − 1 markers, one arrow per contact
    (joint_line,) = [ln for ln in ax.lines if ln.get_label() == "joints"]
    np.testing.assert_allclose(np.column_stack(joint_line.get_data()), chain.joints)
    (arrows,) = [c for c in ax.collections if type(c).__name__ == "Quiver"]
    assert arrows.N == n + 3


def test_plot_chain_polygons_with_friction_and_without_bodies(tmp_path):
    pytest.importorskip("matplotlib")
    from closure.plot import plot_chain

    joints, bodies = rectangles(3)
    chain = Chain(joints, bodies)
    candidates, body = chain.sample_boundary(n=10, friction=0.4)
    fingers = candidates[[0, 5, 11, 20]]
    fig = plot_chain(chain, candidates, body, fingers, body[[0, 5, 11, 20]],
                     path=tmp_path / "poly.png")
    ax = fig.axes[0]
    # 3 outlines in their own colours + 4 friction wedges (μ = 0.4 > 0 at every finger)
    outlines = [p for p in ax.patches if len(p.get_xy()) == 5]        # closed 4-gons
    wedges = [p for p in ax.patches if len(p.get_xy()) == 4]          # closed triangles
    assert len(outlines) == 3 and len(wedges) == 4
    assert len({tuple(p.get_edgecolor()) for p in outlines}) == 3
    assert (tmp_path / "poly.png").read_bytes()[:8] == PNG_SIGNATURE
    # a chain without shapes: joints and contacts only
    bare = Chain(joints)
    plot_chain(bare, fingers=fingers, path=tmp_path / "bare.png")
    assert (tmp_path / "bare.png").read_bytes()[:8] == PNG_SIGNATURE
    with pytest.raises(ValueError, match="chain must be a Chain"):
        plot_chain(bodies)
    with pytest.raises(ValueError, match="body"):
        plot_chain(chain, candidates, np.full(len(candidates), 7))


def test_example_runs(tmp_path):
    pytest.importorskip("matplotlib")
    sys.path.insert(0, EXAMPLES)
    try:
        import chain_grasp
    finally:
        sys.path.remove(EXAMPLES)
    assert chain_grasp.main(["--out-dir", str(tmp_path), "--spacing", "0.1"]) == 0
    for n in (2, 3):
        assert (tmp_path / f"chain{n}.png").read_bytes()[:8] == PNG_SIGNATURE


# =============================================================== equilibrium
#: two rectangles [0, 2] × [0, 1] (weight w0 at (1, 1/2)) and [2, 4] × [0, 1] (weight w1 at
#: (3, 1/2)), hinge J = (2, 1/2) = c. Gravity's generalized force: Σ Jᵀ(0, −w) =
#: (0, −(w0 + w1), −w0 (1 − 2) − w1 (3 − 2), −w1 (3 − 2)) = (0, −w0 − w1, w0 − w1, −w1).
#: A frictionless support at (x, 0) pushing up with λ contributes (0, λ, λ (x − 2), and
#: λ (x − 2) in the joint row when on body 1).
def two_slabs(**kwargs):
    joints, bodies = rectangles(2)
    return Chain(joints, bodies, **kwargs)


def gravity(w0, w1):
    return np.array([0.0, -(w0 + w1), w0 - w1, -w1])


def test_equilibrium_on_a_table():
    # supports at x = 1/2, 3/2 (body 0) and 5/2, 7/2 (body 1), w0 = w1 = 1: g = (0, −2, 0, −1).
    # Equations: Σλ = 2; −3/2 λa − 1/2 λb + 1/2 λc + 3/2 λd = 0; 1/2 λc + 3/2 λd = 1.
    # λ = 1/2 each solves them; as Σλ = 2 over 4 supports, max λ ≥ 1/2, so 1/2 is the least
    # largest normal force and the only minimiser (all four equal to 1/2).
    chain = two_slabs()
    np.testing.assert_allclose(chain.center, [2.0, 0.5])
    table = ContactSet([[0.5, 0], [1.5, 0], [2.5, 0], [3.5, 0]], [[0, 1]] * 4)
    body = [0, 0, 1, 1]
    assert chain_equilibrium(chain, table, body, gravity(1, 1)).feasible
    best = chain_equilibrium(chain, table, body, gravity(1, 1), objective="max_normal")
    assert best.feasible and best.max_normal == pytest.approx(0.5, abs=1e-6)
    np.testing.assert_allclose(best.forces, [[0, 0.5]] * 4, atol=1e-6)
    # the returned forces balance the load in the physical generalized coordinates
    G = numeric_generalized_forces(chain, table.points, best.forces, body)
    G[2:] *= chain.scale
    np.testing.assert_allclose(G.sum(axis=1) + gravity(1, 1), 0, atol=1e-6)


def test_equilibrium_of_a_cantilever_passive_vs_actuated():
    # only body 0 is supported (x = 1/2, 3/2), w0 = 4, w1 = 1: g = (0, −5, 3, −1).
    # Joint row: no contact beyond the hinge, so 0 + τ − 1 = 0: the joint must carry τ = 1
    # (w1 times its lever 3 − 2). Base: λa + λb = 5, −3/2 λa − 1/2 λb + 3 = 0 ⇒ λa = 1/2,
    # λb = 9/2 (both ≥ 0: the base can carry the overhanging body since w0 ≥ 3 w1).
    supports = ContactSet([[0.5, 0], [1.5, 0]], [[0, 1]] * 2)
    g = gravity(4, 1)
    passive = chain_equilibrium(two_slabs(), supports, [0, 0], g)
    assert not passive.feasible
    # certificate: g_iᵀu ≥ 0 for every support and uᵀg > 0 (then uᵀ(Σλg_i + g) > 0 for all λ ≥ 0)
    u = passive.certificate.wrench
    G = numeric_generalized_forces(two_slabs(), supports.points, supports.normals, [0, 0])
    G[2:] *= two_slabs().scale
    assert (G.T @ u >= -1e-6).all() and u @ g > 1e-6

    for limit in (1.5, np.inf):
        ok = chain_equilibrium(two_slabs(actuated=[True], torque_limits=limit), supports,
                               [0, 0], g)
        assert ok.feasible
        np.testing.assert_allclose(ok.forces, [[0, 0.5], [0, 4.5]], atol=1e-6)
        # the actuator torque τ = 1, documented as solution.x[N:N + a] · ρ (N = 2 generators)
        assert ok.solution.x[2] * two_slabs().scale == pytest.approx(1.0, abs=1e-6)

    weak = two_slabs(actuated=[True], torque_limits=0.5)          # 0.5 < 1 needed
    short = chain_equilibrium(weak, supports, [0, 0], g)
    assert not short.feasible
    # with a bounded actuator the Farkas condition is uᵀg > T |u_joint|: then for every λ ≥ 0
    # and |τ| ≤ T, uᵀ(Σλg_i + τ e_joint + g) ≥ 0 − T|u_joint| + uᵀg > 0
    u = short.certificate.wrench
    assert (G.T @ u >= -1e-6).all() and u @ g > 0.5 * abs(u[3]) + 1e-9


# =============================================================== bad input
def test_bad_input_raises_value_errors_naming_the_argument():
    joints, bodies = rectangles(2)
    chain = Chain(joints, bodies)
    grasp = contacts_on_clouds(cloud_chain(2), *TWO_CLOSED)
    with pytest.raises(ValueError, match="body indices must lie in"):
        chain_force_closure(chain, grasp, [1, 1, 0, 0, 2])          # body 2 of a 2-body chain
    with pytest.raises(ValueError, match="body indices must lie in"):
        chain.generalized_forces(grasp, [0, 0, 0, 0, -1])
    with pytest.raises(ValueError, match="body must be"):
        chain_force_closure(chain, grasp, [0, 1])                   # 2 indices for 5 contacts
    with pytest.raises(ValueError, match="joint 0"):
        Chain([[10.0, 10.0]], bodies)                               # far from both bodies
    with pytest.raises(ValueError, match="joint 0 .* bodies 0 and 1"):
        Chain([[0.0, 0.5]], bodies)                                 # on body 0, 2 from body 1
    with pytest.raises(ValueError, match="joints"):
        Chain(np.zeros((0, 2)))                                     # one body, no joint
    with pytest.raises(ValueError, match="joints"):
        Chain([])
    with pytest.raises(ValueError, match="bodies must hold one shape per body"):
        Chain(joints, bodies[:1])
    with pytest.raises(ValueError, match="load"):
        chain_equilibrium(chain, grasp, TWO_CLOSED[1], [0.0, -1.0, 0.0])   # 3 rows, not 4
    with pytest.raises(ValueError, match="method"):
        chain_synthesize(chain, grasp, TWO_CLOSED[1], method="simplex")
    with pytest.raises(ValueError, match="objective"):
        chain_equilibrium(chain, grasp, TWO_CLOSED[1], np.zeros(4), objective="min")
    with pytest.raises(ValueError, match="actuated"):
        Chain(joints, bodies, actuated=[True, False])
    with pytest.raises(ValueError, match="torque_limits"):
        Chain(joints, bodies, actuated=[True], torque_limits=-1.0)
    with pytest.raises(ValueError, match="chain must be a Chain"):
        chain_force_closure(bodies, grasp, TWO_CLOSED[1])


def test_joints_inside_an_overlap_or_on_a_shared_edge_are_accepted():
    # overlapping bodies with the hinge inside both (distance 0 to each)
    a = shapes.polygon([[0, 0], [2.2, 0], [2.2, 1], [0, 1]])
    b = shapes.polygon([[1.8, 0], [4, 0], [4, 1], [1.8, 1]])
    assert Chain([[2.0, 0.5]], [a, b]).n_bodies == 2
    joints, bodies = rectangles(3)
    assert Chain(joints, bodies).dim == 5


def test_joint_on_a_coarse_point_cloud_boundary_is_accepted():
    # the hinge (2, 1/2) is the midpoint of the edge the two clouds share, i.e. ON both bodies'
    # boundaries. With points every 0.2 (30 per rectangle) the shared edge carries y = 0.2,
    # 0.4, 0.6, 0.8, so the hinge is 0.1 from the nearest point of either cloud — more than
    # 5% of a body's size √(1 + 1/4) ≈ 1.118 (0.056), the tolerance Chain applies to the
    # distance to the nearest point. A valid hinge must not depend on the sampling density.
    coarse = [rectangle_cloud(0.0, 2.0, step=0.2), rectangle_cloud(2.0, 4.0, step=0.2)]
    assert Chain([[2.0, 0.5]], coarse).n_bodies == 2


def test_sample_boundary_skips_cloud_points_inside_another_body():
    # overlapping clouds A = [0, 2.05] × [0, 1] and B = [1.95, 4] × [0, 1], hinge (2, 1/2): 0.05
    # from A's point (2.05, 1/2) and B's (1.95, 1/2), within 5% of either size (≈ 1.14). A's
    # right-edge points (2.05, y), 0 < y < 1, lie strictly inside B (and B's left-edge points
    # inside A): a finger cannot touch them, and sample_boundary promises to skip "points
    # inside (or within clearance·size of) another body". Polygons of the same rectangles do.
    chain = Chain([[2.0, 0.5]], [rectangle_cloud(0.0, 2.05), rectangle_cloud(1.95, 4.0)])
    candidates, body = chain.sample_boundary()
    x, y = candidates.points.T
    strictly_between = (y > 1e-9) & (y < 1 - 1e-9)
    inside_other = ((body == 0) & (x > 1.95 + 1e-9) | (body == 1) & (x < 2.05 - 1e-9))
    assert not (strictly_between & inside_other).any(), candidates.points[
        strictly_between & inside_other].tolist()


@pytest.mark.parametrize("kwargs, name", [
    (dict(method="milp", margin=0.0), "margin"),          # synthesize: margin >= 1e-4
    (dict(method="milp", margin=-1.0), "margin"),
    (dict(method="milp", margin="x"), "margin"),
    (dict(method="milp", max_fingers=0), "max_fingers"),  # a positive integer
    (dict(method="milp", time_limit=-1.0), "time_limit"),  # seconds > 0
    (dict(method="greedy", max_fingers=5), "max_fingers"),  # milp only
])
def test_synthesis_arguments_are_validated_like_synthesize(kwargs, name):
    # synthesize rejects each of these with a ValueError naming the argument
    joints, bodies = rectangles(2)
    chain = Chain(joints, bodies)
    candidates, body = chain.sample_boundary(n=12)
    with pytest.raises(ValueError, match=name):
        synthesize(candidates, **kwargs)
    with pytest.raises(ValueError, match=name):
        chain_synthesize(chain, candidates, body, **kwargs)


def test_closure_tolerance_is_validated_like_force_closure():
    chain = cloud_chain(2)
    grasp = contacts_on_clouds(chain, *TWO_CLOSED)
    with pytest.raises(ValueError, match="tol"):
        force_closure(grasp, tol=-1.0)
    with pytest.raises(ValueError, match="tol"):
        chain_force_closure(chain, grasp, TWO_CLOSED[1], tol=-1.0)
