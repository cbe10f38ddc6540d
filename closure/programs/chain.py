"""The programs of planar chains: margin and equilibrium over generalized forces.

A chain's questions are the rigid body's programs with the (n + 2, N)
generalized-force matrix in place of W (docs/conventions.md, "Planar
chains"): closure is `margin_program` on the rows that unbounded actuators
leave, equilibrium is `equilibrium_program` with one free torque column per
actuated joint.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from solvers import ConicProgram

from ..cones import ConeBasis
from .equilibrium import equilibrium_program
from .margin import margin_program


def chain_margin_program(G: np.ndarray, basis: ConeBasis,
                         free_rows: ArrayLike = ()) -> ConicProgram:
    """The margin program over the rows of G that are not in ``free_rows``.

    Rows of joints with an unbounded actuator are dropped (the actuator takes
    any torque there); every other joint row is a joint-torque equation
    (docs/conventions.md, "Planar chains").
    """
    keep = np.setdiff1d(np.arange(G.shape[0]), np.asarray(free_rows, dtype=int))
    return margin_program(G[keep], basis)


def actuator_columns(dim: int, actuated: np.ndarray) -> sp.csc_matrix:
    """E (dim, a): column j is the unit generalized force of the j-th actuated joint.

    Joint k's row is 3 + k (after the base's x, y, θ).
    """
    act = np.flatnonzero(actuated)
    return sp.csc_matrix((np.ones(act.size), (3 + act, np.arange(act.size))),
                         shape=(dim, act.size))


def chain_equilibrium_program(G: np.ndarray, basis: ConeBasis, load: np.ndarray,
                              actuated: np.ndarray, torque_bounds: np.ndarray,
                              objective: str = "feasible", owner_count: int | None = None
                              ) -> ConicProgram:
    """Σ G λ + E τ + g = 0 with λ in the cones and |τ_j| ≤ T_j on the actuated joints.

    ``load`` g and ``torque_bounds`` T (one per actuated joint, inf when
    unbounded) in the scaled units of G (torques divided by ρ). Variables
    (λ, τ, t) as in `equilibrium_program`; docs/conventions.md, "Planar chains".
    """
    return equilibrium_program(G, basis, load, objective, owner_count,
                               actuators=actuator_columns(G.shape[0], actuated),
                               torque_bounds=torque_bounds)


__all__ = ["chain_margin_program", "chain_equilibrium_program", "actuator_columns"]
