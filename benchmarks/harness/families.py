"""Problem families as code: named, seeded instances built by the closure API.

Every instance is the program a `closure` function poses (`closure.export`),
on random grasps, candidate sets, loads or chains drawn from a seeded
generator, so a run can be repeated bit for bit. Instances of one family
and size share their sparsity pattern: the next seed is the re-solve data.

Families (size = contacts, candidates or bodies):

==========================  =========  =============================================
family                      class      question
==========================  =========  =============================================
fc_planar_frictionless      LP         force closure, planar, frictionless
fc_planar_hard              LP         force closure, planar, hard μ = 0.4
fc_spatial_frictionless     LP         force closure, spatial, frictionless
fc_spatial_m4 / m8 / m16    LP         force closure, spatial hard μ = 0.5, m edges
fc_spatial_exact            SOCP       force closure, spatial hard μ = 0.5, exact
fc_spatial_soft             SOCP       force closure, soft fingers μ = 0.5, torsion
eq_max_normal               LP         equilibrium, least largest normal force, m = 8
eq_sum_squares              QP         equilibrium, least Σ‖f‖², m = 8
eq_sum_squares_exact        QP+SOC     equilibrium, least Σ‖f‖², exact cones
existence_planar            LP         fingers everywhere on a convex 12-gon
existence_spatial           LP         fingers everywhere on a box, μ = 0.3, m = 8
synthesis_milp              MILP       fewest frictionless fingers on a 12-gon
chain_closure               LP         force closure of n rectangles in a chain
metric_task_gauge           LP         task resistance gauge: min Σ normal, W x = v
metric_task_polar           LP         its dual, as task_resistance poses it: max v·u, Wᵀu ≤ 1
==========================  =========  =============================================
"""

from __future__ import annotations

import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.spatial import ConvexHull

from closure import Chain, ContactSet, shapes
from closure.export import (
    chain_closure_program,
    equilibrium_program_for,
    force_closure_program,
    synthesis_program,
)
from solvers import ConicProgram

QUESTIONS = ("closure", "equilibrium", "milp", "value")


@dataclass
class Instance:
    """One benchmark problem.

    Attributes
    ----------
    name : str
        ``family/size/seed``, the key of its CSV rows.
    question : str
        How a solution becomes a decision: "closure" (margin program:
        closed ⇔ s* > τ), "equilibrium" (feasible or not), "milp" (the
        optimal number of fingers), "value" (the optimal value).
    program : ConicProgram
    reference : callable, optional
        The closure API's own decision (with its re-checked certificate),
        compared with the reference solve's.
    """

    name: str
    family: str
    size: int
    seed: int
    question: str
    program: ConicProgram
    reference: Callable[[], str] | None = field(default=None, repr=False)

    @cached_property
    def full_rank(self):
        """For a closure question, whether its W has full rank (else True)."""
        from .validation import wrench_rank_full

        return self.question != "closure" or wrench_rank_full(self.program)


@dataclass(frozen=True)
class Family:
    name: str
    kind: str
    question: str
    sizes: tuple
    quick_sizes: tuple
    seeds: int
    build: Callable = field(repr=False)

    def instances(self, quick=False, sizes=None):
        """Every (size, seed) instance, smallest size first."""
        chosen = sizes if sizes is not None else (self.quick_sizes if quick else self.sizes)
        seeds = 2 if quick else self.seeds
        for size in chosen:
            for seed in range(seeds):
                program, reference = self.build(size, seed)
                yield Instance(f"{self.name}/{size}/{seed}", self.name, int(size), seed,
                               self.question, program, reference)


def _rng(family, size, seed):
    return np.random.default_rng([zlib.crc32(family.encode()), size, seed])


def _sphere_grasp(rng, k, friction=0.5, model="auto", torsion=0.0, dim=3):
    """k contacts on the unit sphere (circle), normals inward tilted by up to 30°."""
    p = rng.normal(size=(k, dim))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    n = -p + 0.5 * rng.uniform(-1, 1, size=(k, dim)) * np.tan(np.pi / 6)
    return ContactSet(p, n, friction=friction, model=model, torsion=torsion)


def _closure_family(dim, friction, cone, model="auto", torsion=0.0):
    def build(size, seed, family):
        contacts = _sphere_grasp(_rng(family, size, seed), size, friction, model, torsion, dim)

        def reference():
            from closure import force_closure
            return "closed" if force_closure(contacts, cone=cone).closed else "not closed"

        return force_closure_program(contacts, cone), reference
    return build


def _equilibrium_family(cone, objective):
    def build(size, seed, family):
        rng = _rng(family, size, seed)
        contacts = _sphere_grasp(rng, size, 0.5)
        wrench = np.concatenate([rng.normal(size=3), 0.3 * rng.normal(size=3)])

        def reference():
            from closure import equilibrium
            res = equilibrium(contacts, wrench, cone=cone, objective=objective)
            return "feasible" if res.feasible else "infeasible"

        return equilibrium_program_for(contacts, wrench, cone, objective), reference
    return build


def _polygon(seed):
    rng = np.random.default_rng([1203, seed])
    p = rng.normal(size=(12, 2))
    return shapes.polygon(p[ConvexHull(p).vertices])


def _existence_planar(size, seed, family):
    candidates = _polygon(seed).sample_boundary(n=size, seed=seed)

    def reference():
        from closure import exists_closure
        return "closed" if exists_closure(candidates).exists else "not closed"

    return force_closure_program(candidates, "exact"), reference


def _existence_spatial(size, seed, family):
    candidates = shapes.box([2.0, 1.5, 1.0]).sample_boundary(n=size, friction=0.3, seed=seed)

    def reference():
        from closure import exists_closure
        return "closed" if exists_closure(candidates, cone=8).exists else "not closed"

    return force_closure_program(candidates, 8), reference


def _synthesis_milp(size, seed, family):
    candidates = _polygon(seed).sample_boundary(n=size, seed=seed)

    def reference():
        from closure import synthesize
        res = synthesize(candidates, method="milp")
        return f"{len(res)} fingers" if res.found else "infeasible"

    return synthesis_program(candidates), reference


def rectangle_chain(n, w=2.0, h=1.0):
    """n rectangles w × h end to end, hinged at the shared edge midpoints."""
    bodies = [shapes.polygon([[k * w, 0], [(k + 1) * w, 0], [(k + 1) * w, h], [k * w, h]])
              for k in range(n)]
    return Chain([[(k + 1) * w, h / 2] for k in range(n - 1)], bodies)


def _chain_closure(size, seed, family):
    chain = rectangle_chain(size)
    candidates, body = chain.sample_boundary(n=16)
    rng = _rng(family, size, seed)
    idx = np.sort(rng.choice(len(candidates), 3 * size + 6, replace=False))
    contacts, owner = candidates[idx], body[idx]

    def reference():
        from closure import chain_force_closure
        closed = chain_force_closure(chain, contacts, owner).closed
        return "closed" if closed else "not closed"

    return chain_closure_program(chain, contacts, owner), reference


def _task_gauge(size, seed, family):
    """min Σ normal forces s.t. W x = v, x ∈ K (8 edges): 1/t of `task_resistance`."""
    from closure.cones import cone_basis
    from closure.programs import gauge_program
    from closure.wrenches import basis_wrenches
    from closure.wrenches import reference as torque_reference

    rng = _rng(family, size, seed)
    contacts = _sphere_grasp(rng, size, 0.5)
    basis = cone_basis(contacts, 8)
    c, rho = torque_reference(contacts)
    W = basis_wrenches(contacts, basis, c, rho)
    program = gauge_program(W, basis)
    v = rng.normal(size=6)
    b = program.b.copy()
    b[:6] = v / np.linalg.norm(v)
    return program.with_data(b=b), None


def _task_polar(size, seed, family):
    """max v·u s.t. Wᵀu ≤ 1 (8 edges): γ(v), the program `task_resistance` solves per vertex.

    The grasp is redrawn until it is closed: otherwise the program may be
    unbounded, which the validation has no certificate check for (rays).
    """
    from closure import force_closure
    from closure.cones import cone_basis
    from closure.programs import polar_program
    from closure.wrenches import basis_wrenches
    from closure.wrenches import reference as torque_reference

    rng = _rng(family, size, seed)
    contacts = _sphere_grasp(rng, size, 0.5)
    while not force_closure(contacts, 8).closed:
        contacts = _sphere_grasp(rng, size, 0.5)
    basis = cone_basis(contacts, 8)
    c, rho = torque_reference(contacts)
    v = rng.normal(size=6)
    program = polar_program(basis_wrenches(contacts, basis, c, rho), basis)
    return program.with_data(q=-v / np.linalg.norm(v)), None


def _family(name, kind, question, sizes, quick_sizes, seeds, build):
    return Family(name, kind, question, tuple(sizes), tuple(quick_sizes), seeds,
                  lambda size, seed: build(size, seed, name))


FAMILIES = {f.name: f for f in [
    _family("fc_planar_frictionless", "LP", "closure", [4, 16, 64, 256, 1024], [4, 64], 3,
            _closure_family(2, 0.0, "exact")),
    _family("fc_planar_hard", "LP", "closure", [3, 16, 64, 256, 1024], [3, 64], 3,
            _closure_family(2, 0.4, "exact")),
    _family("fc_spatial_frictionless", "LP", "closure", [7, 16, 64, 256], [7, 64], 3,
            _closure_family(3, 0.0, "exact")),
    _family("fc_spatial_m4", "LP", "closure", [4, 16, 64, 256], [4, 64], 3,
            _closure_family(3, 0.5, 4)),
    _family("fc_spatial_m8", "LP", "closure", [4, 16, 64, 256], [4, 64], 3,
            _closure_family(3, 0.5, 8)),
    _family("fc_spatial_m16", "LP", "closure", [4, 16, 64, 256], [4, 64], 3,
            _closure_family(3, 0.5, 16)),
    _family("fc_spatial_exact", "SOCP", "closure", [4, 16, 64, 256, 1024], [4, 64], 3,
            _closure_family(3, 0.5, "exact")),
    _family("fc_spatial_soft", "SOCP", "closure", [2, 8, 32, 128, 512], [2, 32], 3,
            _closure_family(3, 0.5, "exact", model="soft", torsion=0.2)),
    _family("eq_max_normal", "LP", "equilibrium", [4, 16, 64, 256], [4, 64], 3,
            _equilibrium_family(8, "max_normal")),
    _family("eq_sum_squares", "QP", "equilibrium", [4, 16, 64, 256], [4, 64], 3,
            _equilibrium_family(8, "sum_squares")),
    _family("eq_sum_squares_exact", "QP+SOC", "equilibrium", [4, 16, 64, 256], [4, 64], 3,
            _equilibrium_family("exact", "sum_squares")),
    _family("existence_planar", "LP", "closure", [1000, 5000, 20000, 50000], [1000], 2,
            _existence_planar),
    _family("existence_spatial", "LP", "closure", [100, 500, 1000, 2500, 5000], [100], 2,
            _existence_spatial),
    _family("synthesis_milp", "MILP", "milp", [25, 50, 100, 200], [25], 2, _synthesis_milp),
    _family("chain_closure", "LP", "closure", [2, 3, 4, 6, 8, 10], [2, 4], 3, _chain_closure),
    _family("metric_task_gauge", "LP", "value", [4, 16, 64, 256], [4, 64], 3, _task_gauge),
    _family("metric_task_polar", "LP", "value", [4, 16, 64, 256], [4, 64], 3, _task_polar),
]}
