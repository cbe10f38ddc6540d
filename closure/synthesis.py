"""Existence and synthesis of closure grasps: fingers everywhere, then as few as possible.

- `exists_closure`: force closure of all candidates together (Mishra,
  Schwartz and Sharir's "fingers everywhere"): a closure grasp exists on the
  candidate set iff their cones positively span the wrench space.
- `synthesize`: a closing subset of the candidates,
  ``greedy`` (GRASP: delete redundant fingers while one exists), ``sparse``
  (reweighted group-L1, Candès, Wakin and Boyd 2008, then pruning) or
  ``milp`` (the exact minimum; docs/conventions.md, "Existence and
  synthesis"). Every answer is re-checked with
  `force_closure` before it is returned.

The reduction LPs, the sparse LP and the MILP use polyhedral cones (the
planar cone is exact; in space, inscribed m-edge cones, so a subset closed
for them is closed for the exact cones too); their formulas are in
`closure.programs.synthesis`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

import solvers

from .analysis import check_tol, force_closure
from .cones import ConeBasis, check_cone, cone_basis
from .contacts import FRICTIONLESS, SOFT, ContactSet
from .errors import SynthesisError
from .programs import milp_program, simplex_vertices, sparse_program, support_program
from .results import ClosureResult, Existence, Synthesis
from .solving import check_solver
from .validation import real_number
from .wrenches import basis_wrenches, reference

if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Sequence

    from .chains import ChainCandidates
    from .shapes import Shape

#: edges of the inscribed cone that the LP/MILP steps use for exact 3D cones
SPATIAL_EDGES = 8
#: smallest MILP margin ε: below it the targets ε·v_k come within the MILP
#: solvers' feasibility tolerance (~1e-6) of λ = 0, which then passes as feasible
MIN_MARGIN = 1e-4
#: the methods of `synthesize` and `chain_synthesize`
METHODS = ("greedy", "sparse", "milp")


def _candidates(shape_or_candidates, n, spacing, friction, model, torsion, seed, where):
    if isinstance(shape_or_candidates, ContactSet):
        given = {name: value for name, value in (
            ("n", n), ("spacing", spacing), ("seed", seed), ("where", where)) if value is not None}
        given.update({name: value for name, value, default in (
            ("friction", friction, 0.0), ("model", model, "auto"), ("torsion", torsion, 0.0))
            if not (isinstance(value, str) and value == default
                    or not isinstance(value, str) and np.ndim(value) == 0 and value == default)})
        if given:
            raise ValueError(f"{', '.join(sorted(given))}: sampling arguments apply to a shape; "
                             "with a ContactSet of candidates they would be ignored")
        return shape_or_candidates
    sample = getattr(shape_or_candidates, "sample_boundary", None)
    if sample is None:
        raise ValueError("shape_or_candidates must be a closure.shapes shape or a ContactSet, "
                         f"got {type(shape_or_candidates).__name__}")
    if n is None and spacing is None and not _is_point_cloud(shape_or_candidates):
        n = 1000
    return sample(n=n, spacing=spacing, friction=friction, model=model, torsion=torsion,
                  seed=seed, where=where)


def _is_point_cloud(shape):
    from .shapes import PointCloud

    return isinstance(shape, PointCloud)


def exists_closure(shape_or_candidates: Shape | ContactSet, n: int | None = None,
                   spacing: float | None = None, cone: str | int = "exact",
                   friction: ArrayLike = 0.0, model: str | ArrayLike = "auto",
                   torsion: ArrayLike = 0.0, seed: int | np.random.Generator | None = None,
                   where: Iterable[int] | Callable[[np.ndarray], np.ndarray] | None = None,
                   solver: str | None = None, tol: float = 1e-9,
                   **options: object) -> Existence:
    """Whether a closure grasp exists: force closure of all candidates at once.

    Adding fingers never breaks closure, so some subset of the candidates
    closes exactly when all of them do (Mishra, Schwartz and Sharir's
    "fingers everywhere"; docs/conventions.md, "Existence and synthesis").

    Parameters
    ----------
    shape_or_candidates : closure.shapes shape or ContactSet
        A shape is sampled with ``sample_boundary(n or spacing, friction=...,
        model=..., torsion=..., seed=..., where=...)`` (n = 1000 when neither
        is given; every point of a point cloud); a ContactSet is used as it is.
    cone, solver, options
        As for `force_closure`. tol defaults to 1e-9 since the margin of N
        generators is at most 1/N.

    Returns
    -------
    Existence
        With the closure result of all candidates, whose certificate is the
        unresisted wrench when no grasp exists.
    """
    candidates = _candidates(shape_or_candidates, n, spacing, friction, model, torsion, seed,
                             where)
    result = force_closure(candidates, cone=cone, solver=solver, tol=tol, **options)
    return Existence(bool(result.closed), result, candidates)


class BodyCandidates:
    """One rigid body's candidates as synthesis sees them.

    Synthesis needs three things of a candidate set, which chains provide
    too (`closure.chains.ChainCandidates`): a polyhedral basis with its
    matrix of wrenches (`lp`), a closure test of a subset (`closure`), and a
    finger lower bound (`finger_bound`).
    """

    def __init__(self, candidates: ContactSet, cone: str | int, solver: str | None) -> None:
        self.candidates, self.cone, self.solver = candidates, cone, solver

    def lp(self) -> tuple[ConeBasis, np.ndarray]:
        """A polyhedral basis for the LP steps, and its wrench matrix."""
        C = self.candidates
        lp_cone = self.cone if self.cone != "exact" or C.dim == 2 else SPATIAL_EDGES
        basis = cone_basis(C, lp_cone)
        c, rho = reference(C)
        return basis, basis_wrenches(C, basis, c, rho)

    def closure(self, indices: ArrayLike | None, tol: float) -> ClosureResult:
        """`force_closure` of the candidates at ``indices`` (None: all)."""
        subset = self.candidates if indices is None else self.candidates[np.asarray(indices)]
        return force_closure(subset, cone=self.cone, solver=self.solver, tol=tol)

    def finger_bound(self, d_w: int) -> int:
        """`finger_lower_bound` of the candidates."""
        return finger_lower_bound(self.candidates, d_w)


def _support_reduction(system):
    """Fingers used by vertex solutions representing each simplex vertex.

    For each v_k, minimise Σλ subject to Wλ = v_k, λ ≥ 0 with a simplex
    backend (a vertex has at most d_w nonzero weights, Carathéodory); the
    union of the supports positively spans R^(d_w). Re-solves on one
    prepared HiGHS instance, changing only b.
    """
    basis, W = system.lp()
    d_w, N = W.shape
    vertices = simplex_vertices(d_w)
    program = support_program(W)
    names = solvers.available_backends()
    backend = next((b for b in ("highs", "scipy") if b in names), None)
    prepared = solvers.prepare(program, backend)
    used = np.zeros(len(system.candidates), dtype=bool)
    solves = 0
    for v in vertices:
        sol = prepared.solve(b=np.concatenate([v, np.zeros(N)]))
        solves += 1
        if not sol.ok:
            return None, solves
        weights = sol.x
        used[basis.owner[weights > 1e-9 * max(1.0, weights.max())]] = True
    return np.flatnonzero(used), solves


def prune_redundant(candidates: ContactSet, indices: ArrayLike | None = None,
                    cone: str | int = "exact", solver: str | None = None, tol: float = 1e-7,
                    order: Sequence[int] | None = None) -> tuple[np.ndarray, int]:
    """Delete redundant fingers one at a time until none is (the GRASP loop).

    A finger is redundant when the others still close the object. Starting
    from `indices` (default: all candidates), each finger in turn (in
    ``order``, default the order of `indices`) is removed if the rest still
    closes (`force_closure` with `cone`, `solver` and `tol`); the result has
    no redundant finger. For frictionless contacts it ends with at most
    2·d_w fingers (a minimal positive spanning set of R^d has at most 2d
    vectors, Steinitz). Mishra, Schwartz and Sharir; docs/conventions.md,
    "Existence and synthesis".

    Returns
    -------
    (indices, tests) : the kept candidates and the number of closure tests.
    """
    return _prune(BodyCandidates(candidates, check_cone(cone), solver), indices, check_tol(tol),
                  order)


def _prune(system, indices, tol, order=None):
    keep = list(np.arange(len(system.candidates)) if indices is None else np.asarray(indices))
    if order is not None and sorted(np.asarray(order).tolist()) != sorted(
            np.asarray(keep).tolist()):
        raise ValueError("order must list each of the indices being pruned exactly once")
    tests = 0
    for i in list(keep if order is None else order):
        trial = [j for j in keep if j != i]
        if not trial:
            continue
        tests += 1
        if system.closure(trial, tol).closed:
            keep = trial
    return np.array(keep, dtype=int), tests


def _greedy(system, tol):
    start, solves = _support_reduction(system)
    if start is None or not system.closure(start, tol).closed:
        start = np.arange(len(system.candidates))
    keep, tests = _prune(system, start, tol)
    return keep, solves + tests, 0


def _sparse(system, tol, rounds=6):
    """Reweighted group-L1 over the candidates (one group per finger).

    minimise Σᵢ wᵢ tᵢ subject to W λᵏ = v_k (k = 0..d_w), 0 ≤ λᵏⱼ ≤ t_owner(j),
    with wᵢ = 1/(tᵢ + δ) from the previous round; fingers with tᵢ ≤ 10⁻⁶·max t
    are pruned, the rest verified and made irredundant.
    """
    basis, W = system.lp()
    d_w, N = W.shape
    k = len(system.candidates)
    K = d_w + 1
    program = sparse_program(W, basis.owner, k)
    weights = np.ones(k)
    t = None
    rounds_done = 0
    for _ in range(rounds):
        q = np.concatenate([np.zeros(K * N), weights])
        sol = solvers.solve(program.with_data(q=q), system.solver)
        rounds_done += 1
        if not sol.ok:
            break
        new_t = sol.x[K * N:]
        if t is not None and np.array_equal(new_t > 1e-6 * new_t.max(), t > 1e-6 * t.max()):
            t = new_t
            break
        t = new_t
        weights = 1.0 / (t + 1e-3 * t.max())
    if t is None:
        keep = np.arange(k)
    else:
        keep = np.flatnonzero(t > 1e-6 * t.max())
        if not system.closure(keep, tol).closed:
            keep = np.arange(k)
    keep, tests = _prune(system, keep, tol, order=None if t is None else keep[np.argsort(t[keep])])
    return np.sort(keep), rounds_done + tests, rounds_done


def finger_lower_bound(candidates: ContactSet, d_w: int) -> int:
    """⌈(d_w + 1)/s⌉ fingers at least, s the largest dimension of one finger's cone.

    A sum of pointed cones whose dimensions add up to at most d_w is pointed,
    so it is not R^(d_w): the dimensions must add up to d_w + 1 or more
    (frictionless: d_w + 1 fingers; planar hard: 2; spatial hard: 3; soft: 2).
    """
    model = candidates.model_codes
    frictional = (model != FRICTIONLESS) & (candidates.friction > 0)
    if candidates.dim == 2:
        s = 2 if frictional.any() else 1
    else:
        soft = (model == SOFT) & ((candidates.friction > 0) | (candidates.torsion > 0))
        s = 4 if soft.any() else 3 if frictional.any() else 1
    return int(np.ceil((d_w + 1) / s))


def candidates_milp(system: BodyCandidates | ChainCandidates, margin: float,
                    max_fingers: int | None = None) -> tuple[solvers.ConicProgram, int]:
    """`closure.programs.milp_program` of a candidate system; returns (program, first z).

    The finger lower bound is the system's `finger_bound`; ``first z`` is the
    index of the first binary variable z_i.
    """
    basis, W = system.lp()
    return milp_program(W, basis.owner, len(system.candidates), margin,
                        system.finger_bound(W.shape[0]), max_fingers)


def _milp(system, margin, max_fingers, time_limit):
    program, first_z = candidates_milp(system, margin, max_fingers)
    options = {} if time_limit is None else {"time_limit": float(time_limit)}
    sol = solvers.solve(program, system.solver, **options)
    if sol.x is None:
        return np.zeros(0, dtype=int), sol, False
    z = sol.x[first_z:]
    optimal = bool(sol.status is solvers.Status.OPTIMAL and sol.extras.get("optimal", True))
    return np.flatnonzero(z > 0.5), sol, optimal


def _number(value, name):
    return real_number(value, name)


def check_synthesis_arguments(candidates: ContactSet, method: str, margin: float,
                              max_fingers: int | None, time_limit: float | None,
                              solver: str | None) -> tuple[float, float | None]:
    """Validate what `synthesize` and `chain_synthesize` share; returns (margin, time_limit).

    Both as floats; a ValueError names the first bad argument (a margin below
    `MIN_MARGIN`, max_fingers with a method other than milp, ...).
    """
    if not isinstance(candidates, ContactSet):
        raise ValueError(f"candidates must be a ContactSet, got {type(candidates).__name__}")
    if not isinstance(method, str) or method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    margin = _number(margin, "margin")
    if not np.isfinite(margin) or margin < MIN_MARGIN:
        raise ValueError(f"margin must be a finite number >= {MIN_MARGIN}, got {margin!r}")
    if max_fingers is not None:
        if isinstance(max_fingers, bool) or not isinstance(max_fingers, (int, np.integer)) \
                or max_fingers < 1:
            raise ValueError(f"max_fingers must be a positive integer, got {max_fingers!r}")
        if method != "milp":
            raise ValueError("max_fingers applies to method='milp' only (greedy and sparse "
                             "return what they find; check len(result))")
    if time_limit is not None:
        if method != "milp":
            raise ValueError("time_limit applies to method='milp' only (greedy and sparse "
                             "run to the end)")
        time_limit = _number(time_limit, "time_limit")
        if not time_limit > 0:
            raise ValueError(f"time_limit must be a number of seconds > 0, got {time_limit!r}")
    check_solver(solver)
    return margin, time_limit


def synthesize(candidates: ContactSet, method: str = "greedy", cone: str | int = "exact",
               margin: float = 1e-2, max_fingers: int | None = None, solver: str | None = None,
               time_limit: float | None = None, tol: float = 1e-7) -> Synthesis:
    """A closing subset of the candidates, with as few fingers as the method can.

    Parameters
    ----------
    candidates : ContactSet
        E.g. ``shape.sample_boundary(...)``; restrict it (``where=``) for
        fixture planning.
    method : "greedy", "sparse" or "milp"
        greedy: vertex solutions of d_w + 1 LPs drop most candidates at once
        (these LPs always use HiGHS, or SciPy's HiGHS: an interior-point answer
        is not a vertex), then the exact one-at-a-time deletion
        (`prune_redundant`, with `solver`) leaves no redundant finger
        (≤ 2·d_w frictionless fingers). sparse: reweighted
        group-L1, then the same pruning. milp: the minimum number of fingers
        that produce ε·v_k for every simplex vertex v_k with weights ≤ 1
        (ε = `margin`), through a MILP backend.
    margin : float
        ε of the MILP (≥ 1e-4): the robustness a chosen grasp must have —
        weights ≤ 1 per generator must produce ε·v_k. A weak grasp that
        closes only below ε is not counted.
    max_fingers : int, optional
        milp only: at most this many fingers; none chosen (found False) when
        no such grasp exists.
    time_limit : float, optional
        Seconds for the MILP; `optimal` says whether the minimum was proven.
    cone, solver, tol
        As for `force_closure`: the cone and backend of the closure tests
        and of the final re-check.

    Returns
    -------
    Synthesis
        Re-checked with `force_closure`; empty indices when no closure grasp
        exists on the candidates (the result then holds the certificate).

    Notes
    -----
    docs/conventions.md, "Existence and synthesis" has the programs.
    """
    cone = check_cone(cone)
    margin, time_limit = check_synthesis_arguments(candidates, method, margin, max_fingers,
                                                   time_limit, solver)
    return run_synthesis(BodyCandidates(candidates, cone, solver), method, margin, max_fingers,
                         time_limit, tol)


def run_synthesis(system: BodyCandidates | ChainCandidates, method: str, margin: float = 1e-2,
                  max_fingers: int | None = None, time_limit: float | None = None,
                  tol: float = 1e-7) -> Synthesis:
    """`synthesize` on any candidate system (`BodyCandidates`, `chains.ChainCandidates`).

    Arguments already checked (`check_synthesis_arguments`). All candidates
    are tested first (tol at most 1e-9, as in `exists_closure`); when they do
    not close, the result has no fingers and their certificate.
    """
    tol = check_tol(tol)
    candidates = system.candidates
    everything = system.closure(None, min(tol, 1e-9))
    if not everything.closed:
        return Synthesis(np.zeros(0, dtype=int), candidates[np.zeros(0, dtype=int)], everything,
                         method, 1, 0, None, False)
    nodes, optimal = None, False
    if method == "greedy":
        keep, solves, rounds = _greedy(system, tol)
    elif method == "sparse":
        keep, solves, rounds = _sparse(system, tol)
    else:
        keep, sol, optimal = _milp(system, margin, max_fingers, time_limit)
        solves, rounds, nodes = 1, 0, sol.iterations
    chosen = candidates[keep]
    result = system.closure(keep, tol) if keep.size else everything
    if keep.size and not result.closed:
        raise SynthesisError(f"{method} chose {keep.size} fingers that do not close the object "
                             f"(the solver's answer failed the closure re-check; for milp, a "
                             f"larger margin than {margin:g} keeps the targets clear of its "
                             "feasibility tolerance)")
    return Synthesis(keep, chosen, result, method, solves, rounds, nodes, optimal)


__all__ = ["exists_closure", "synthesize", "prune_redundant", "Existence", "Synthesis",
           "BodyCandidates", "finger_lower_bound", "run_synthesis", "check_synthesis_arguments",
           "candidates_milp", "simplex_vertices", "SPATIAL_EDGES", "MIN_MARGIN", "METHODS"]
