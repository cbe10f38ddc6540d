"""Validation independent of the solver's status: residuals, certificates, decisions.

A run succeeds when, recomputed in numpy from its x and y,

- primal residual  dist(b − A x, K)               ≤ ε   (MILP: and integrality),
- dual residual    ‖P x + q + Aᵀ y‖∞, dist(y, K*)  ≤ ε,
- duality gap      |xᵀ P x + qᵀ x + bᵀ y|          ≤ ε,

(the optimality conditions in Clarabel's convention, `ConicProgram.residuals`)
or, when the reference program is infeasible, y is a Farkas certificate
(Aᵀ y ≈ 0, bᵀ y < 0, y ∈ K*, `solvers.backend.farkas_certificate` at ε);
its decision equals the reference decision (for closure: margin s* > τ
and rank W = d_w, `wrench_rank_full`); its status does not contradict
the reference (optimal for an infeasible program or the reverse: a user
reading the status would be misled); and it ran within the time limit. MILPs have no duals:
the optimal value must equal the reference's.
Whatever status the backend claims is recorded beside, never trusted.
"""

from __future__ import annotations

import math

import numpy as np

from solvers import Status
from solvers.backend import farkas_certificate

CLAIMS = (Status.OPTIMAL.value, Status.INFEASIBLE.value, Status.UNBOUNDED.value)


def objective(program, x):
    value = float(program.q @ x)
    if program.P is not None:
        value += 0.5 * float(x @ (program.P @ x))
    return value


def wrench_rank_full(program):
    """Whether the W of a margin program (its first d_w rows and N columns) has rank d_w.

    The margin program alone cannot see a rank-deficient W (an internal
    force of a grasp that leaves some wrench free has s* > 0), so the
    closure decision is s* > τ and this, decided by numpy's SVD with the
    closure API's relative tolerance 1e-9.
    """
    d_w = program.cones[0].dim - 1
    W = program.A[:d_w, :program.n - 1].toarray()
    sigma = np.linalg.svd(W, compute_uv=False)
    return sigma.size == d_w and bool(sigma[-1] > 1e-9 * max(1.0, sigma[0]))


def decision_of(question, program, x, infeasible, decision_tol, full_rank=True):
    """The answer to the instance's question that a solution gives."""
    if infeasible:
        return {"closure": "not closed", "equilibrium": "infeasible",
                "milp": "infeasible", "value": "infeasible"}[question]
    if x is None:
        return ""
    value = objective(program, x)
    if question == "closure":
        return "closed" if -value > decision_tol and full_rank else "not closed"
    if question == "equilibrium":
        return "feasible"
    if question == "milp":
        return f"{int(round(value))} fingers"
    return f"{value:.6g}"


def _values_agree(value, reference, eps):
    return abs(value - reference) <= 10.0 * eps * max(1.0, abs(reference))


def validate(instance, reference, result, settings):
    """The verdict on one backend's result for one instance.

    Parameters
    ----------
    instance : Instance
    reference : dict
        ``status`` ("optimal" or "infeasible"), ``objective``, ``decision``.
    result : dict
        From the worker: ``status``, ``x``, ``y``, ``runtime`` (and more).
    settings : Settings

    Returns
    -------
    dict with found, primal_residual, dual_residual, duality_gap, decision,
    agrees, success, reason.
    """
    program, eps = instance.program, settings.eps
    status = result.get("status", "")
    out = dict(found=status in CLAIMS, primal_residual=math.nan, dual_residual=math.nan,
               duality_gap=math.nan, decision="", agrees=False, success=False, reason="")
    x, y = result.get("x"), result.get("y")
    milp = program.kind.value == "MILP"
    if reference["status"] == "infeasible":
        certified = not milp and farkas_certificate(program, y, eps) is not None
        if milp:
            certified = status == Status.INFEASIBLE.value
        out["decision"] = decision_of(instance.question, program, None, certified, 0.0)
        if not certified:
            out["reason"] = "no valid infeasibility certificate"
    elif x is None or len(x) != program.n or not np.isfinite(x).all():
        out["reason"] = "no primal solution"
    else:
        x = np.asarray(x, dtype=float)
        res = program.residuals(x, None if milp or y is None else np.asarray(y, dtype=float))
        primal = res["primal"]
        if milp:
            xi = x[program.integer]
            primal = max(primal, float(np.max(np.abs(xi - np.round(xi)), initial=0.0)))
        out["primal_residual"] = primal
        out["dual_residual"] = res.get("dual", math.nan)
        out["duality_gap"] = res.get("gap", math.nan)
        out["decision"] = decision_of(instance.question, program, x, False, settings.decision_tol,
                                      instance.full_rank)
        if not primal <= eps:
            out["reason"] = f"primal residual {primal:.1e} > {eps:g}"
        elif milp:
            if not _values_agree(objective(program, x), reference["objective"], 1e-7):
                out["reason"] = "not the optimal value"
        elif y is None:
            out["reason"] = "no dual solution"
        elif not out["dual_residual"] <= eps:
            out["reason"] = f"dual residual {out['dual_residual']:.1e} > {eps:g}"
        elif not out["duality_gap"] <= eps:
            out["reason"] = f"duality gap {out['duality_gap']:.1e} > {eps:g}"
    if instance.question == "value" and x is not None and reference["status"] == "optimal" \
            and out["decision"]:
        out["agrees"] = _values_agree(objective(program, np.asarray(x, dtype=float)),
                                      reference["objective"], eps)
    else:
        out["agrees"] = out["decision"] == reference["decision"]
    if not out["reason"] and not out["agrees"]:
        out["reason"] = f"decision {out['decision']!r} ≠ reference {reference['decision']!r}"
    if not out["reason"]:
        said = status.split("_")[0]
        if (said == "optimal" and reference["status"] == "infeasible") or \
                (said == "infeasible" and reference["status"] == "optimal"):
            out["reason"] = f"status {status!r} contradicts the reference"
    runtime = result.get("runtime", math.inf)
    if not out["reason"] and not runtime <= settings.time_limit:
        out["reason"] = f"over the time limit ({runtime:.1f} s)"
    out["success"] = not out["reason"]
    return out
