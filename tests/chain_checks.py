"""Helpers of the chain tests: forward kinematics, finite differences, point-cloud chains."""

import numpy as np

from closure import Chain, ContactSet, shapes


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
