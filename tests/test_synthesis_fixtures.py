"""Tests of closure.synthesis: fixture planning on restricted regions.

Expected values, independent re-checks and notation as in tests/test_synthesis.py.
"""

import numpy as np

from closure import shapes
from closure.synthesis import exists_closure, synthesize

from synthesis_checks import assert_valid_grasp, has_parallel_edges

#: the L-shaped workpiece (CCW): edges 0 bottom y=0, 1 x=2 (y∈[0,1]), 2 y=1 (x∈[1,2]),
#: 3 x=1 (y∈[1,2]), 4 y=2 (x∈[0,1]), 5 x=0
L_SHAPE = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]


# =============================================================== fixture planning
def test_fixture_planning_four_locators_on_allowed_edges():
    # L-shape, locators allowed on edges {0, 2, 3, 5} only. CCW, so the inward normal of
    # edge e = v_{i+1} − v_i is (−e_y, e_x)/‖e‖:
    #   0 (0,0)→(2,0): +y;  2 (2,1)→(1,1): −y;  3 (1,1)→(1,2): −x;  5 (0,2)→(0,0): +x.
    # A 4-locator closure exists: bottom (a, 0) +y, foot top (b, 1) −y, inner wall
    # (1, y3) −x, left wall (0, y4) +x; W λ = 0 gives λ1 = λ2 = α, λ3 = λ4 = β and
    # α (a − b) + β (y3 − y4) = 0, solvable with α, β > 0 when a < b and y3 > y4
    # (e.g. a = .5, b = 1.5, y3 = 1.5, y4 = .5). Fewer than 4 cannot close (d_w + 1),
    # so milp gives exactly 4, every one on an allowed edge.
    L = shapes.polygon(L_SHAPE)
    allowed = [0, 2, 3, 5]
    cands, labels = L.sample_boundary(n=48, where=allowed, return_labels=True)
    assert set(labels.tolist()) == set(allowed)
    s = synthesize(cands, method="milp")
    assert_valid_grasp(s, cands)
    assert len(s) == 4 and s.optimal
    assert set(labels[s.indices].tolist()) <= set(allowed)
    # independently: each locator lies on an allowed edge, with that edge's normal
    v = np.asarray(L_SHAPE, dtype=float)
    hand_normals = {0: [0, 1], 2: [0, -1], 3: [-1, 0], 5: [1, 0]}
    for p, n in zip(s.contacts.points, s.contacts.normals):
        on = []
        for e in allowed:
            a, b = v[e], v[(e + 1) % len(v)]
            t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
            if np.linalg.norm(p - (a + t * (b - a))) < 1e-9 and 0 < t < 1:
                on.append(e)
        assert len(on) == 1, (p, on)
        assert np.allclose(n, hand_normals[on[0]])
    # greedy also plans a valid fixture on the same edges, with ≤ 6 locators
    g = synthesize(cands, method="greedy")
    assert_valid_grasp(g, cands)
    assert 4 <= len(g) <= 6 and set(labels[g.indices].tolist()) <= set(allowed)


def test_fixture_planning_on_three_edges_of_an_irregular_quadrilateral():
    # Irregular convex quadrilateral, no parallel edges; locators on edges {0, 1, 2}.
    # Three edges with pairwise non-parallel normals n0, n1, n2 that positively span
    # R² (they surround the polygon: the 3 edges are not all within a half-turn) give
    # force closure with 4 locators (two on one edge make the couple). milp: 4, on
    # the allowed edges. (Verified by existence first: a precondition, not a result.)
    quad = shapes.polygon([[0, 0], [3, 0.4], [2.4, 2.2], [0.3, 1.6]])
    assert not has_parallel_edges(quad.vertices)
    cands, labels = quad.sample_boundary(n=36, where=[0, 1, 2], return_labels=True)
    N = quad.edge_normals[[0, 1, 2]]
    # positive spanning of R² by the three normals: 0 strictly inside their hull,
    # i.e. barycentric weights of 0 all > 0 (solve [N^T; 1 1 1] w = [0; 0; 1])
    w = np.linalg.solve(np.vstack([N.T, np.ones(3)]), [0, 0, 1])
    assert (w > 0).all()
    assert exists_closure(cands).exists
    s = synthesize(cands, method="milp")
    assert_valid_grasp(s, cands)
    assert len(s) == 4
    assert set(labels[s.indices].tolist()) <= {0, 1, 2}
