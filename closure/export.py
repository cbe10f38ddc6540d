"""The programs behind the API's questions, for other solvers and for benchmarks.

Each function returns the `solvers.ConicProgram` that the function it names
poses (``program.to_cvxpy()`` exports it further). The analysis functions
may answer some grasps without a program (rank-deficient W, a basis of
exactly d_w + 1 generators); these functions return the program anyway.
"""

from __future__ import annotations

import numpy as np

from solvers import ConicProgram

from .analysis import _setup
from .chains import Chain, _ChainSystem, _reduced
from .cones import check_cone
from .programs import equilibrium_program, margin_program
from .synthesis import _BodySystem, check_synthesis_arguments, milp_program


def force_closure_program(contacts, cone="exact", center=None, scale=None) -> ConicProgram:
    """The margin program of `closure.force_closure` (and of `exists_closure`).

    maximise s subject to W x = 0, Σ normal forces = 1, x − s·e ∈ K, as
    min −s over (x, s); the grasp is closed ⇔ s* > tol (and rank W = d_w).
    """
    _, basis, W, _, _ = _setup(contacts, cone, center, scale)
    return margin_program(W, basis)


def equilibrium_program_for(contacts, wrench, cone="exact", objective="feasible", center=None,
                            scale=None) -> ConicProgram:
    """The program of `closure.equilibrium`: W x + w = 0, x ∈ K, with its objective.

    The torque rows of `wrench` (physical units) are divided by ρ as there.
    """
    _, basis, W, _, rho = _setup(contacts, cone, center, scale)
    d_w = W.shape[0]
    w = np.asarray(wrench, dtype=float)
    if w.shape != (d_w,) or not np.isfinite(w).all():
        raise ValueError(f"wrench must be a finite array of shape ({d_w},), got {np.shape(wrench)}")
    w = w.copy()
    w[contacts.dim:] /= rho
    return equilibrium_program(W, basis, w, objective, len(contacts))


def synthesis_program(candidates, cone="exact", margin=1e-2, max_fingers=None) -> ConicProgram:
    """The MILP of `synthesize(method="milp")`: its optimum is the fewest fingers."""
    margin, _ = check_synthesis_arguments(candidates, "milp", margin, max_fingers, None, None)
    return milp_program(_BodySystem(candidates, check_cone(cone), None), margin, max_fingers)[0]


def chain_closure_program(chain, contacts, body) -> ConicProgram:
    """The margin program of `chain_force_closure`, over the generalized forces."""
    if not isinstance(chain, Chain):
        raise ValueError(f"chain must be a Chain, got {type(chain).__name__}")
    G, basis = chain._matrix(contacts, body)
    return margin_program(_reduced(chain, G), basis)


def chain_synthesis_program(chain, candidates, body, margin=1e-2, max_fingers=None):
    """The MILP of `chain_synthesize(method="milp")`."""
    margin, _ = check_synthesis_arguments(candidates, "milp", margin, max_fingers, None, None)
    return milp_program(_ChainSystem(chain, candidates, body, None), margin, max_fingers)[0]
