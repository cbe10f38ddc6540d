"""The programs behind the API's questions, for other solvers and for benchmarks.

Each function returns the `solvers.ConicProgram` that the function it names
poses (``program.to_cvxpy()`` exports it further). The analysis functions
may answer some grasps without a program (rank-deficient W, a basis of
exactly d_w + 1 generators); these functions return the program anyway.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from solvers import ConicProgram

from .analysis import setup
from .chains import Chain, ChainCandidates
from .cones import check_cone
from .contacts import ContactSet
from .programs import chain_margin_program, equilibrium_program, margin_program
from .synthesis import BodyCandidates, candidates_milp, check_synthesis_arguments
from .validation import real_array


def force_closure_program(contacts: ContactSet, cone: str | int = "exact",
                          center: ArrayLike | None = None,
                          scale: float | None = None) -> ConicProgram:
    """The margin program of `closure.force_closure` (and of `exists_closure`).

    maximise s subject to W x = 0, Σ normal forces = 1, x − s·e ∈ K, as
    min −s over (x, s); the grasp is closed ⇔ s* > tol (and rank W = d_w).
    docs/conventions.md, "Force closure".
    """
    _, g = setup(contacts, cone, center, scale)
    return margin_program(g.W, g.basis)


def equilibrium_program_for(contacts: ContactSet, wrench: ArrayLike,
                            cone: str | int = "exact", objective: str = "feasible",
                            center: ArrayLike | None = None,
                            scale: float | None = None) -> ConicProgram:
    """The program of `closure.equilibrium`: W x + w = 0, x ∈ K, with its objective.

    The torque rows of `wrench` (physical units) are divided by ρ as there
    (docs/conventions.md, "Equilibrium").
    """
    _, g = setup(contacts, cone, center, scale)
    basis, W, rho = g.basis, g.W, g.scale
    d_w = W.shape[0]
    w = real_array(wrench, "wrench", f"an array of shape ({d_w},)")
    if w.shape != (d_w,) or not np.isfinite(w).all():
        raise ValueError(f"wrench must be a finite array of shape ({d_w},), got {np.shape(wrench)}")
    w = w.copy()
    w[contacts.dim:] /= rho
    return equilibrium_program(W, basis, w, objective, len(contacts))


def synthesis_program(candidates: ContactSet, cone: str | int = "exact", margin: float = 1e-2,
                      max_fingers: int | None = None) -> ConicProgram:
    """The MILP of `synthesize(method="milp")`: its optimum is the fewest fingers.

    docs/conventions.md, "Existence and synthesis".
    """
    margin, _ = check_synthesis_arguments(candidates, "milp", margin, max_fingers, None, None)
    return candidates_milp(BodyCandidates(candidates, check_cone(cone), None), margin,
                           max_fingers)[0]


def chain_closure_program(chain: Chain, contacts: ContactSet, body: ArrayLike) -> ConicProgram:
    """The margin program of `chain_force_closure`, over the generalized forces.

    ``body``: the body index of each contact (one int for all). The rows of
    unbounded actuated joints are dropped; docs/conventions.md, "Planar chains".
    """
    if not isinstance(chain, Chain):
        raise ValueError(f"chain must be a Chain, got {type(chain).__name__}")
    G, basis = chain.generalized_basis(contacts, body)
    return chain_margin_program(G, basis, chain.free_rows)


def chain_synthesis_program(chain: Chain, candidates: ContactSet, body: ArrayLike,
                            margin: float = 1e-2,
                            max_fingers: int | None = None) -> ConicProgram:
    """The MILP of `chain_synthesize(method="milp")`: its optimum is the fewest contacts.

    Over the chain's generalized forces; docs/conventions.md, "Planar chains".
    """
    margin, _ = check_synthesis_arguments(candidates, "milp", margin, max_fingers, None, None)
    return candidates_milp(ChainCandidates(chain, candidates, body, None), margin,
                           max_fingers)[0]


__all__ = ["force_closure_program", "equilibrium_program_for", "synthesis_program",
           "chain_closure_program", "chain_synthesis_program"]
