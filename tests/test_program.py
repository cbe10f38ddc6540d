"""solvers.conic: validation, classes, row bookkeeping, residuals, with_data, to_cvxpy."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import solvers
from solvers import SOC, ConicProgram, NonNeg, ProgramClass, Zero
from solvers.conic import cone_violation, dense_vector

import problems as pb


def lp(**over):
    """A valid 2-variable LP (LP_TWO's data) with some arguments replaced."""
    args = dict(q=[-1.0, -1.0], A=[[1.0, 2.0], [3.0, 1.0], [-1.0, 0.0], [0.0, -1.0]],
                b=[4.0, 6.0, 0.0, 0.0], cones=[NonNeg(4)])
    args.update(over)
    return ConicProgram(**args)


# ---------------------------------------------------------------------------
# Validation: every error a ValueError naming the argument
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("over,match", [
    (dict(q=[[-1.0, -1.0]]), r"^q must be a 1-D array"),
    (dict(q=-1.0), r"^q must be a 1-D array"),
    (dict(b=[[4.0, 6.0, 0.0, 0.0]]), r"^b must be a 1-D array"),
    (dict(A=[[1.0, 2.0], [3.0, 1.0]]), r"^A must have shape \(4, 2\), got \(2, 2\)"),
    (dict(A=np.ones((4, 3))), r"^A must have shape \(4, 2\)"),
    (dict(A="not a matrix"), r"^A must be a 2-D array or sparse matrix"),
    (dict(P=np.eye(3)), r"^P must have shape \(2, 2\), got \(3, 3\)"),
    (dict(q=[-1.0, -1.0, 0.0]), r"^A must have shape \(4, 3\)"),
], ids=["q-2d", "q-scalar", "b-2d", "A-rows", "A-cols", "A-string", "P-shape", "q-long"])
def test_wrong_shapes(over, match):
    with pytest.raises(ValueError, match=match):
        lp(**over)


@pytest.mark.parametrize("name", ["q", "b", "A", "P"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf], ids=["nan", "inf", "-inf"])
def test_non_finite(name, bad):
    data = dict(q=np.array([-1.0, -1.0]), b=np.array([4.0, 6.0, 0.0, 0.0]),
                A=np.array([[1.0, 2.0], [3.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]), P=np.eye(2))
    data[name] = data[name].copy()
    data[name].flat[0] = bad
    with pytest.raises(ValueError, match=rf"^{name} must be finite"):
        lp(**data)


def test_non_finite_in_sparse_A():
    A = sp.csc_matrix(np.array([[1.0, 2.0], [3.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]))
    A.data[2] = np.nan
    with pytest.raises(ValueError, match=r"^A must be finite"):
        lp(A=A)


@pytest.mark.parametrize("cones,match", [
    ([NonNeg(3)], r"cones must cover the 4 rows of A exactly; their dimensions add up to 3"),
    ([NonNeg(2), Zero(1), SOC(3)], r"cones must cover the 4 rows of A exactly; .* add up to 6"),
    ([], r"cones must cover the 4 rows"),
    ([NonNeg(2), "Zero(2)"], r"^cones\[1\] must be Zero, NonNeg or SOC, got str"),
    ([NonNeg(2), (2,)], r"^cones\[1\] must be Zero, NonNeg or SOC, got tuple"),
    ([NonNeg(4), None], r"^cones\[1\] must be Zero, NonNeg or SOC, got NoneType"),
    (7, r"^cones must be a list of Zero, NonNeg and SOC cones"),
    ([Zero(0), NonNeg(4)], r"^cones\[0\]\.dim must be a positive integer, got 0"),
    ([NonNeg(4), SOC(0)], r"^cones\[1\]\.dim must be a positive integer, got 0"),
    ([NonNeg(-1), NonNeg(5)], r"^cones\[0\]\.dim must be a positive integer, got -1"),
    ([NonNeg(4.0)], r"^cones\[0\]\.dim must be a positive integer, got 4\.0"),
], ids=["short", "long", "empty", "str", "tuple", "none", "not-a-list", "zero-dim",
        "zero-dim-soc", "negative", "float-dim"])
def test_bad_cones(cones, match):
    with pytest.raises(ValueError, match=match):
        lp(cones=cones)


def test_single_cone_and_numpy_dims_accepted():
    assert lp(cones=NonNeg(4)).cones == (NonNeg(4),)
    assert lp(cones=[NonNeg(np.int64(4))]).m == 4


def test_asymmetric_P():
    with pytest.raises(ValueError, match=r"^P must be symmetric: pass the full matrix"):
        lp(P=[[1.0, 1.0], [0.0, 1.0]])  # an upper triangle
    lp(P=[[1.0, 0.5], [0.5 + 1e-14, 1.0]])  # symmetric up to rounding: accepted


@pytest.mark.parametrize("integer,match", [
    (np.array([True, False, True]),
     r"^integer must be a boolean mask of length 2, got shape \(3,\)"),
    (np.array([[True, False]]), r"^integer must be a boolean mask of length 2"),
    ([0.0, 1.0], r"^integer must be a boolean mask or an array of column indices"),
    ([[0, 1]], r"^integer must be a boolean mask or an array of column indices"),
    ([0, 2], r"^integer indices must lie in \[0, 2\), got 0\.\.2"),
    ([-1], r"^integer indices must lie in \[0, 2\)"),
], ids=["mask-long", "mask-2d", "floats", "indices-2d", "index-high", "index-negative"])
def test_bad_integer(integer, match):
    with pytest.raises(ValueError, match=match):
        lp(integer=integer)


def test_integer_forms():
    assert np.array_equal(lp(integer=[1]).integer, [False, True])
    assert np.array_equal(lp(integer=np.array([True, False])).integer, [True, False])
    assert lp(integer=[False, False]).integer is None  # no integer column: an LP
    assert lp(integer=np.array([], dtype=int)).integer is None
    assert lp(integer=[False, False]).kind is ProgramClass.LP


def test_inputs_are_copied_and_stored_as_float_csc():
    q = np.array([-1, -1])  # integers, converted
    A = np.array([[1.0, 2.0], [3.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    p = lp(q=q, A=A)
    assert p.q.dtype == np.float64 and sp.isspmatrix_csc(p.A) and p.A.has_sorted_indices
    A[0, 0] = 99.0
    assert p.A[0, 0] == 1.0
    assert (p.n, p.m) == (2, 4)


def test_zero_P_means_no_P():
    p = lp(P=np.zeros((2, 2)))
    assert p.P is None and p.P_triu is None and p.kind is ProgramClass.LP


def test_empty_program_allowed():
    p = ConicProgram(q=[1.0, 0.0], A=np.zeros((0, 2)), b=[], cones=[], P=np.eye(2))
    assert p.m == 0 and p.kind is ProgramClass.QP and p.canonical_order is None
    assert p.row_kind.shape == (0,) and p.soc_blocks == ()


# ---------------------------------------------------------------------------
# Classes
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("cones,P,integer,kind", [
    ([NonNeg(4)], None, None, ProgramClass.LP),
    ([Zero(1), NonNeg(3)], None, None, ProgramClass.LP),
    ([NonNeg(4)], np.eye(2), None, ProgramClass.QP),
    ([NonNeg(1), SOC(3)], None, None, ProgramClass.SOCP),
    ([SOC(3), Zero(1)], np.eye(2), None, ProgramClass.QPSOC),
    ([NonNeg(4)], None, [0], ProgramClass.MILP),
    ([NonNeg(4)], np.eye(2), [1], ProgramClass.MIQP),
    ([SOC(4)], None, [0], ProgramClass.MISOCP),
    ([SOC(4)], np.eye(2), [0, 1], ProgramClass.MISOCP),
])
def test_kind(cones, P, integer, kind):
    assert lp(cones=cones, P=P, integer=integer).kind is kind


def test_kind_strings():
    assert [str(k) for k in ProgramClass] == ["LP", "QP", "SOCP", "QP+SOC", "MILP", "MIQP",
                                              "MISOCP"]
    assert ProgramClass("QP+SOC") is ProgramClass.QPSOC


def test_suite_kinds():
    for c in pb.ALL_CASES:
        expected = c.name.split("_")[0] if not c.name.startswith("random") else c.name.split("_")[1]
        expected = {"qpsoc": "QP+SOC"}.get(expected, expected.upper())
        assert c.kind.value == expected, c.name


# ---------------------------------------------------------------------------
# Row bookkeeping
# ---------------------------------------------------------------------------

def _mixed():
    # rows: 0-1 NonNeg, 2 Zero, 3-5 SOC, 6 Zero, 7-9 SOC, 10 NonNeg
    cones = [NonNeg(2), Zero(1), SOC(3), Zero(1), SOC(3), NonNeg(1)]
    return ConicProgram(q=np.zeros(3), A=np.ones((11, 3)), b=np.arange(11.0), cones=cones)


def test_row_kind_and_soc_blocks():
    p = _mixed()
    assert p.row_kind.tolist() == [1, 1, 0, 2, 2, 2, 0, 2, 2, 2, 1]
    assert p.soc_blocks == ((3, 3), (7, 3))


def test_canonical_order():
    p = _mixed()
    # Zero rows (2, 6), then NonNeg (0, 1, 10), then the SOC blocks in order, each whole.
    assert p.canonical_order.tolist() == [2, 6, 0, 1, 10, 3, 4, 5, 7, 8, 9]
    assert np.all(np.diff(p.row_kind[p.canonical_order]) >= 0)


@pytest.mark.parametrize("cones", [[NonNeg(4)], [Zero(1), NonNeg(3)], [Zero(2), NonNeg(1), SOC(1)],
                                   [NonNeg(1), SOC(3)]])
def test_canonical_order_none_when_canonical(cones):
    assert lp(cones=cones).canonical_order is None


def test_canonical_order_of_suite_cases():
    assert pb.LP_SIMPLEX.program.canonical_order is None
    assert pb.LP_SIMPLEX_NONNEG_FIRST.program.canonical_order.tolist() == [3, 0, 1, 2]
    assert pb.SOCP_ZERO_LAST.program.canonical_order.tolist() == [3, 0, 1, 2]


def test_P_triu():
    P = np.array([[2.0, 1.0], [1.0, 3.0]])
    p = lp(P=P)
    assert np.array_equal(p.P.toarray(), P)
    assert np.array_equal(p.P_triu.toarray(), np.triu(P))
    assert sp.isspmatrix_csc(p.P_triu)


def test_repr():
    text = repr(_mixed())
    assert "(SOCP," in text and "n=3" in text and "m=11" in text and "SOC×2(6 rows)" in text


# ---------------------------------------------------------------------------
# Residuals
# ---------------------------------------------------------------------------

def test_residuals_at_known_optima():
    for c in pb.ALL_CASES:
        if c.x is not None and c.y is not None:
            r = c.program.residuals(c.x, c.y)
            assert max(r.values()) < 1e-12, (c.name, r)


def test_residuals_hand_computed():
    p = pb.LP_TWO.program
    # x = (4, 4): s = b - Ax = (4 - 12, 6 - 16, 4, 4) = (-8, -10, 4, 4): violation 10.
    assert p.residuals([4.0, 4.0]) == {"primal": 10.0}
    # y = 0 at x = 0: dual residual ‖q‖∞ = 1, gap |0 + 0| = 0.
    r = p.residuals([0.0, 0.0], [0.0, 0.0, 0.0, 0.0])
    assert r == {"primal": 0.0, "dual": 1.0, "gap": 0.0}
    # y = (0.4, 0.2, 0, -0.5) at the optimum: stationarity holds except on x2's row,
    # q + Aᵀy = (-1 + 0.4 + 0.6, -1 + 0.8 + 0.2 + 0.5) = (0, 0.5); y4 < 0 violates K*
    # by 0.5; gap |-2.8 + 1.6 + 1.2| = 0.
    r = p.residuals([1.6, 1.2], [0.4, 0.2, 0.0, -0.5])
    assert r["dual"] == pytest.approx(0.5) and r["gap"] == pytest.approx(0.0, abs=1e-15)


def test_residuals_cones():
    # Zero row must be 0 in the primal, free in the dual; SOC (1, 3, 4): ‖(3, 4)‖ - 1 = 4.
    p = ConicProgram(q=[0.0], A=np.zeros((4, 1)), b=[2.0, 1.0, 3.0, 4.0], cones=[Zero(1), SOC(3)])
    assert p.residuals([0.0])["primal"] == pytest.approx(4.0)
    p = ConicProgram(q=[0.0], A=np.zeros((4, 1)), b=[-2.0, 5.0, 3.0, 4.0], cones=[Zero(1), SOC(3)])
    assert p.residuals([0.0])["primal"] == pytest.approx(2.0)
    r = p.residuals([0.0], [-7.0, 5.0, 3.0, 4.0])  # y on Zero free; (5, 3, 4) on the boundary
    assert r["dual"] == pytest.approx(0.0)
    assert r["gap"] == pytest.approx(abs(14.0 + 25.0 + 9.0 + 16.0))


def test_cone_violation():
    cones = [Zero(1), NonNeg(2), SOC(3)]
    assert cone_violation(np.array([0.0, 1.0, 0.0, 5.0, 3.0, 4.0]), cones) == 0.0
    assert cone_violation(np.array([0.5, 1.0, 0.0, 5.0, 3.0, 4.0]), cones) == 0.5
    assert cone_violation(np.array([0.5, 1.0, 0.0, 5.0, 3.0, 4.0]), cones, zero_is_free=True) == 0.0
    assert cone_violation(np.array([0.0, -2.0, 0.0, 5.0, 3.0, 4.0]), cones) == 2.0
    assert cone_violation(np.array([0.0, 0.0, 0.0, 4.0, 3.0, 4.0]), cones) == pytest.approx(1.0)


# ---------------------------------------------------------------------------
# with_data
# ---------------------------------------------------------------------------

def test_with_data_same_pattern():
    p = pb.LP_TWO.program
    A2 = p.A.toarray() * 2.0
    new = p.with_data(q=[1.0, 2.0], b=[1.0, 2.0, 3.0, 4.0], A=A2)
    assert np.array_equal(new.A.toarray(), A2) and np.array_equal(new.q, [1.0, 2.0])
    assert new.cones == p.cones and new.kind is p.kind
    assert np.array_equal(p.A.toarray()[0], [1.0, 2.0])  # the original is untouched
    assert np.array_equal(p.q, [-1.0, -1.0])
    by_values = p.with_data(A=np.arange(1.0, p.A.nnz + 1))  # CSC nonzeros, in order
    assert np.array_equal(by_values.A.data, np.arange(1.0, p.A.nnz + 1))
    assert np.array_equal(by_values.A.indices, p.A.indices)
    sparse = p.with_data(A=sp.csr_matrix(A2))
    assert np.array_equal(sparse.A.toarray(), A2)


def test_with_data_subset_of_pattern():
    # a zero where the pattern has an entry stays inside the pattern
    p = pb.LP_TWO.program
    A2 = p.A.toarray()
    A2[1, 0] = 0.0
    new = p.with_data(A=A2)
    assert new.A.nnz == p.A.nnz and np.array_equal(new.A.toarray(), A2)


def test_with_data_errors():
    p = pb.LP_TWO.program
    A2 = p.A.toarray()
    A2[2, 1] = 5.0  # outside the pattern
    with pytest.raises(ValueError, match=r"^A must keep the sparsity pattern"):
        p.with_data(A=A2)
    with pytest.raises(ValueError, match=r"^A must have length 6"):
        p.with_data(A=np.ones(5))
    with pytest.raises(ValueError, match=r"^A must have shape \(4, 2\)"):
        p.with_data(A=np.ones((3, 2)))
    with pytest.raises(ValueError, match=r"^q must have length 2"):
        p.with_data(q=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"^b must be finite"):
        p.with_data(b=[1.0, np.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"^P cannot be given to a program that has no quadratic"):
        p.with_data(P=np.eye(2))
    qp = pb.QP_SINGULAR.program  # P has one nonzero, (0, 0)
    with pytest.raises(ValueError, match=r"^P must keep the sparsity pattern"):
        qp.with_data(P=np.eye(2))
    assert qp.with_data(P=[[3.0, 0.0], [0.0, 0.0]]).P[0, 0] == 3.0


def test_malformed_data_raise_input_error_a_value_error():
    # the neutral program's own checks raise solvers.InputError, which is a ValueError
    # (and which the registry and prepared solvers pass on unwrapped)
    with pytest.raises(solvers.InputError, match=r"^q must be a 1-D array"):
        lp(q=[[-1.0, -1.0]])
    with pytest.raises(solvers.InputError, match=r"^q must have length 2"):
        pb.LP_TWO.program.with_data(q=[1.0, 2.0, 3.0])
    assert issubclass(solvers.InputError, ValueError)


def test_non_numeric_new_data_name_the_argument():
    p = pb.LP_TWO.program
    with pytest.raises(ValueError, match=r"^q must be a 1-D array of numbers"):
        p.with_data(q=["x", "y"])
    with pytest.raises(ValueError, match=r"^A must be a matrix or the vector of its nonzeros"):
        p.with_data(A=[[1.0, 2.0], [3.0]])  # ragged


def test_dense_vector():
    v = np.array([1.0, 2.0])
    assert dense_vector(v, "v", 2) is v  # a float64 vector is taken as it is
    np.testing.assert_array_equal(dense_vector([1, 2], "v"), [1.0, 2.0])
    for bad, match in (([[1.0]], r"^v must be a 1-D array, got shape"),
                       ([1.0], r"^v must have length 2, got 1"),
                       ([np.inf, 1.0], r"^v must be finite"),
                       (["a", "b"], r"^v must be a 1-D array of numbers")):
        with pytest.raises(solvers.InputError, match=match):
            dense_vector(bad, "v", 2)


def test_from_trusted_builds_the_same_program_without_copies():
    for c in (pb.LP_TWO, pb.QP_SIMPLEX, pb.SOCP_TWO_BLOCKS, pb.MILP_KNAPSACK):
        p = c.program
        t = ConicProgram.from_trusted(p.q, p.A, p.b, list(p.cones), p.P, p.integer)
        assert t.q is p.q and t.A is p.A and t.b is p.b and t.P is p.P
        assert t.cones == p.cones and isinstance(t.cones, tuple)
        assert t.kind is p.kind and (t.n, t.m) == (p.n, p.m)
        assert np.array_equal(t.row_kind, p.row_kind)
        assert solvers.solve(t).objective == pytest.approx(c.objective, rel=1e-6, abs=1e-6)


def test_program_module_is_a_deprecated_alias(monkeypatch):
    import importlib
    import sys

    import solvers.conic as conic

    monkeypatch.delitem(sys.modules, "solvers.program", raising=False)
    with pytest.warns(DeprecationWarning, match=r"solvers\.conic"):
        old = importlib.import_module("solvers.program")
    for name in ("ConicProgram", "Zero", "NonNeg", "SOC", "ProgramClass", "cone_violation",
                 "same_pattern", "dense_vector"):
        assert getattr(old, name) is getattr(conic, name), name


# ---------------------------------------------------------------------------
# to_cvxpy
# ---------------------------------------------------------------------------

cp = pytest.importorskip("cvxpy")


def _export(program):
    try:
        return program.to_cvxpy()
    except ImportError as exc:  # solvers.cvxpy_ not written yet
        pytest.skip(f"to_cvxpy unavailable: {exc}")


@pytest.mark.parametrize("c", [pb.LP_TWO, pb.LP_SIMPLEX_NONNEG_FIRST, pb.QP_SIMPLEX,
                               pb.SOCP_ZERO_LAST, pb.SOCP_TWO_BLOCKS, pb.QPSOC_BALL,
                               pb.RANDOM_CASES[0], pb.RANDOM_CASES[-1]], ids=lambda c: c.name)
def test_to_cvxpy_optimum(c):
    problem, x = _export(c.program)
    assert x.shape == (c.program.n,)
    assert len(problem.constraints) == len(c.program.cones)
    problem.solve(solver=cp.CLARABEL)
    assert problem.status == cp.OPTIMAL
    assert problem.value == pytest.approx(c.objective, rel=1e-6, abs=1e-6)
    if c.x is not None:
        np.testing.assert_allclose(x.value, c.x, atol=1e-3 * max(1.0, np.abs(c.x).max()))


def test_to_cvxpy_milp():
    problem, x = _export(pb.MILP_KNAPSACK.program)
    assert problem.is_mixed_integer()
    problem.solve(solver=cp.HIGHS)
    assert problem.value == pytest.approx(-22.0)
    np.testing.assert_allclose(x.value, [1, 0, 0, 1, 1], atol=1e-6)


def test_to_cvxpy_own_constraint():
    # LP_TWO with x1 <= 1 added: x2 <= (4 - x1)/2 binds for x1 <= 1.6 (it is below
    # 6 - 3x1 there), so the cost is -x1 - (4 - x1)/2 = -2 - x1/2, least at x1 = 1:
    # optimum -2.5 at (1, 1.5) instead of -2.8.
    problem, x = _export(pb.LP_TWO.program)
    extended = cp.Problem(problem.objective, problem.constraints + [x[0] <= 1])
    extended.solve(solver=cp.CLARABEL)
    assert extended.value == pytest.approx(-2.5, abs=1e-7)
    np.testing.assert_allclose(x.value, [1.0, 1.5], atol=1e-6)
    problem.solve(solver=cp.CLARABEL)  # the exported problem itself is unchanged
    assert problem.value == pytest.approx(-2.8, abs=1e-7)


def test_to_cvxpy_infeasible():
    problem, _ = _export(pb.SOCP_INFEASIBLE.program)
    problem.solve(solver=cp.CLARABEL)
    assert problem.status == cp.INFEASIBLE


def test_solvers_package_exports():
    for name in ("ConicProgram", "Zero", "NonNeg", "SOC", "ProgramClass", "Solution", "Status",
                 "SolverError", "InputError", "solve", "prepare", "available_backends",
                 "backends_for", "default_backend", "get_backend", "fallback_order", "is_direct",
                 "accepts", "backend_modules", "Backend", "PreparedSolver", "PreparedPool"):
        assert hasattr(solvers, name), name
    assert sorted(solvers.__all__) == sorted(set(solvers.__all__))
    assert all(hasattr(solvers, name) for name in solvers.__all__)


def test_complex_and_ragged_data_are_refused_naming_the_argument():
    # numpy would drop the imaginary part (a warning) or fail deep inside
    with pytest.raises(ValueError, match="A must be a 2-D array or sparse matrix of real numbers"):
        ConicProgram([1.0, 1.0], np.eye(2) * 1j, [0.0, 0.0], [NonNeg(2)])
    with pytest.raises(ValueError, match="q must be a 1-D array of real numbers"):
        ConicProgram([1j, 1.0], np.eye(2), [0.0, 0.0], [NonNeg(2)])
    with pytest.raises(ValueError, match="A must be a 2-D array or sparse matrix of real"):
        ConicProgram([1.0, 1.0], [[0.0], [0.0, 0.0]], [0.0, 0.0], [NonNeg(2)])
