"""benchmarks.harness.validation: a run succeeds only on recomputed evidence."""

import math

import numpy as np
import pytest
import scipy.sparse as sp

from benchmarks.harness.families import Instance
from benchmarks.harness.settings import SETTINGS
from benchmarks.harness.validation import decision_of, validate
from closure import ContactSet
from closure.export import force_closure_program
from solvers import ConicProgram, NonNeg, Zero

MID = SETTINGS["mid"]

# x1 + x2 = 1 (Zero row), −x ≤ 0 (NonNeg rows): A = [[1, 1], [−1, 0], [0, −1]], b = (1, 0, 0)
A = sp.csc_matrix(np.array([[1.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]))
CONES = [Zero(1), NonNeg(2)]


def lp(q, b=(1.0, 0.0, 0.0)):
    return ConicProgram(np.array(q, float), A, np.array(b, float), CONES)


def instance(program, question="value"):
    return Instance("test/1/0", "test", 1, 0, question, program)


def answer(x, y, status="optimal", runtime=0.001):
    return dict(status=status, x=None if x is None else np.array(x, float),
                y=None if y is None else np.array(y, float), runtime=runtime)


# min x1 subject to the simplex: x* = (0, 1). Stationarity q + Aᵀy = 0 gives
# (1 + y0 − y1, y0 − y2) = 0, complementarity x2·y2 = 0 gives y2 = 0, so y0 = 0, y1 = 1;
# gap qᵀx + bᵀy = 0 + 0 = 0. Optimal value 0.
MIN_X1 = lp([1.0, 0.0])
MIN_X1_REF = dict(status="optimal", objective=0.0, decision="0")


def test_a_correct_answer_passes():
    v = validate(instance(MIN_X1), MIN_X1_REF, answer([0, 1], [0, 1, 0]), MID)
    assert v["success"] and v["agrees"] and v["found"]
    assert v["primal_residual"] == 0 and v["dual_residual"] == 0 and v["duality_gap"] == 0


def test_a_shifted_x_claiming_optimal_fails_on_the_primal_residual():
    # x = (0.1, 1.1): x1 + x2 = 1.2, residual 0.2 on the Zero row
    v = validate(instance(MIN_X1), MIN_X1_REF, answer([0.1, 1.1], [0, 1, 0]), MID)
    assert not v["success"] and v["found"]
    assert v["primal_residual"] == pytest.approx(0.2)
    assert "primal residual" in v["reason"]


def test_wrong_duals_fail_on_the_dual_residual():
    # y0 = 0.1: q + Aᵀy = (1 + 0.1 − 1, 0.1 − 0) = (0.1, 0.1)
    v = validate(instance(MIN_X1), MIN_X1_REF, answer([0, 1], [0.1, 1, 0]), MID)
    assert not v["success"] and v["dual_residual"] == pytest.approx(0.1)
    assert "dual residual" in v["reason"]


def test_a_feasible_but_suboptimal_pair_fails_on_the_gap():
    # x = (0.5, 0.5) is feasible, y = (0, 1, 0) dual feasible; gap = qᵀx + bᵀy = 0.5
    v = validate(instance(MIN_X1), MIN_X1_REF, answer([0.5, 0.5], [0, 1, 0]), MID)
    assert not v["success"] and v["duality_gap"] == pytest.approx(0.5)
    assert "gap" in v["reason"]


def test_missing_duals_fail():
    v = validate(instance(MIN_X1), MIN_X1_REF, answer([0, 1], None), MID)
    assert not v["success"] and v["reason"] == "no dual solution"


def test_infeasibility_needs_a_valid_farkas_certificate():
    # x1 + x2 = −1 with x ≥ 0 is infeasible; y = (1, 1, 1): Aᵀy = (1 − 1, 1 − 1) = 0,
    # bᵀy = −1 < 0, y1, y2 ≥ 0 — a certificate. y = (1, 0, 1): Aᵀy = (1, 0) ≠ 0 — not one.
    program = lp([1.0, 0.0], b=(-1.0, 0.0, 0.0))
    ref = dict(status="infeasible", objective=math.nan, decision="infeasible")
    good = validate(instance(program), ref, answer(None, [1, 1, 1], "infeasible"), MID)
    assert good["success"] and good["decision"] == "infeasible"
    bad = validate(instance(program), ref, answer(None, [1, 0, 1], "infeasible"), MID)
    assert not bad["success"] and "certificate" in bad["reason"]
    claims_optimal = validate(instance(program), ref, answer([0, 0], [1, 1, 1]), MID)
    assert not claims_optimal["success"]


def test_the_time_limit_is_part_of_success():
    v = validate(instance(MIN_X1), MIN_X1_REF, answer([0, 1], [0, 1, 0], runtime=11.0), MID)
    assert not v["success"] and "time limit" in v["reason"]


def test_a_value_question_needs_the_reference_value():
    ref = dict(MIN_X1_REF, objective=0.5, decision="0.5")
    v = validate(instance(MIN_X1), ref, answer([0, 1], [0, 1, 0]), MID)
    assert not v["success"] and not v["agrees"]


def closed_grasp_program():
    # two hard contacts, μ = 0.5, pinching a square from both sides: closed in the plane
    contacts = ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], friction=0.5)
    return force_closure_program(contacts)


def test_the_closure_decision_must_match_the_reference():
    import solvers

    program = closed_grasp_program()
    sol = solvers.solve(program, "clarabel")
    inst = instance(program, "closure")
    good = dict(status="optimal", objective=sol.objective, decision="closed")
    ok = validate(inst, good, answer(sol.x, sol.y), MID)
    assert ok["success"] and ok["decision"] == "closed"
    wrong = validate(inst, dict(good, decision="not closed"), answer(sol.x, sol.y), MID)
    assert not wrong["success"] and "decision" in wrong["reason"]


def test_closure_decision_uses_the_margin_threshold():
    program = closed_grasp_program()
    x = np.zeros(program.n)
    x[-1] = 1e-4          # the margin s is the last variable; objective −s
    assert decision_of("closure", program, x, False, 1e-7) == "closed"
    assert decision_of("closure", program, x, False, 1e-3) == "not closed"
    assert decision_of("closure", program, None, True, 1e-7) == "not closed"


def test_a_milp_answer_must_be_integral_and_optimal():
    # min z, 0.5 ≤ z ≤ 1, z integer: z* = 1 (rows −z ≤ −0.5 and z ≤ 1)
    program = ConicProgram(np.array([1.0]), sp.csc_matrix(np.array([[-1.0], [1.0]])),
                           np.array([-0.5, 1.0]), [NonNeg(2)], integer=[0])
    inst = instance(program, "milp")
    ref = dict(status="optimal", objective=1.0, decision="1 fingers")
    assert validate(inst, ref, answer([1.0], None), MID)["success"]
    half = validate(inst, ref, answer([0.5], None), MID)
    assert not half["success"] and half["primal_residual"] == pytest.approx(0.5)


def test_a_rank_deficient_grasp_is_not_closed_whatever_its_margin():
    # two frictionless fingers pinching a planar object: the internal force (½, ½) gives
    # margin s* = ½ > 0, but W has rank 1 < 3 (nothing resists a sideways push)
    import solvers

    program = force_closure_program(ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]]))
    inst = instance(program, "closure")
    assert inst.full_rank is False
    sol = solvers.solve(program, "clarabel")
    assert -sol.objective == pytest.approx(0.5, abs=1e-7)
    ref = dict(status="optimal", objective=sol.objective, decision="not closed")
    v = validate(inst, ref, answer(sol.x, sol.y), MID)
    assert v["decision"] == "not closed" and v["success"]
    assert instance(closed_grasp_program(), "closure").full_rank is True
