"""Speed of the planar-chain programs against the same programs built fresh in cvxpy.

Chains of n rectangles 2 × 1 end to end, hinges at the shared edge midpoints
(passive joints), generalized forces in R^(n+2).

1. Closure test, n = 2 … 10: for each n a fixed random closing grasp (a closing
   core padded with random candidates, see `closing_grasp`) of 2n + 4
   frictionless contacts and one of n + 3 hard contacts with μ = 0.5 (2n + 6
   generators): median time of `chain_force_closure` and of its bare solver call
   (Clarabel), beside the margin program written in cvxpy and built fresh each
   call — W from ``chain.generalized_forces``, maximise s subject to Wλ = 0,
   Σλ = 1, λ ≥ s — solved by cvxpy's CLARABEL.
2. Synthesis, n = 2 and 3, 200 frictionless candidates (a fixed random subset
   of ``chain.sample_boundary``): `chain_synthesize(method="milp")` beside the
   same MILP built fresh in cvxpy and solved by cvxpy's HIGHS — binary zᵢ,
   W λᵏ = ε vₖ for the d + 1 simplex vertices vₖ, 0 ≤ λᵏⱼ ≤ z_owner(j),
   Σz ≥ n + 3, minimise Σz (ε = 1e-2).

    python -m benchmarks.chain_speed [--repeat 50] [--budget 2]
"""

from __future__ import annotations

import argparse
import time

import cvxpy as cp
import numpy as np

from benchmarks.common import machine, markdown_table, median_time
from closure import Chain, chain_force_closure, chain_synthesize, shapes
from closure.synthesis import simplex_vertices


def rectangle_chain(n, w=2.0, h=1.0):
    bodies = [shapes.polygon([[k * w, 0], [(k + 1) * w, 0], [(k + 1) * w, h], [k * w, h]])
              for k in range(n)]
    return Chain([[(k + 1) * w, h / 2] for k in range(n - 1)], bodies)


def closing_grasp(chain, size, friction=0.0, seed=0):
    """A fixed random closing grasp of `size` contacts: a closing core padded with random
    other candidates. Frictionless: the core is greedy's irredundant set on 24 candidates per
    body (n + 3 … 2n + 4 contacts, Steinitz). Frictional: greedy's sets are nearly degenerate
    there (margins down to 1e-7 for n ≥ 8: it deletes while the margin stays above tol), and
    random (n + 3)-subsets rarely close for large n, so the core is milp's minimum on 10
    candidates per body (robust to its ε = 1e-2)."""
    if friction > 0:
        candidates, body = chain.sample_boundary(n=10, friction=friction)
        core = chain_synthesize(chain, candidates, body, method="milp").indices
    else:
        candidates, body = chain.sample_boundary(n=24)
        core = chain_synthesize(chain, candidates, body, method="greedy").indices
    rng = np.random.default_rng(seed)
    rest = np.setdiff1d(np.arange(len(candidates)), core)
    extra = rng.choice(rest, max(0, size - core.size), replace=False)
    idx = np.sort(np.concatenate([core, extra]))
    return candidates[idx], body[idx]


def cvxpy_margin(chain, contacts, body):
    """The chain's margin program, built fresh in cvxpy (every planar generator has normal
    component 1, so Σλ is the sum of the normal forces)."""
    W, _ = chain.generalized_forces(contacts, body)
    lam = cp.Variable(W.shape[1])
    s = cp.Variable()
    problem = cp.Problem(cp.Maximize(s), [W @ lam == 0, cp.sum(lam) == 1, lam >= s])
    problem.solve(solver="CLARABEL")
    return problem.value


def cvxpy_milp(chain, candidates, body, margin=1e-2):
    """The minimum-contact MILP of `chain_synthesize`, built fresh in cvxpy."""
    W, owner = chain.generalized_forces(candidates, body)
    d, N = W.shape
    k = len(candidates)
    V = simplex_vertices(d)                          # (d + 1, d)
    lam = cp.Variable((d + 1, N), nonneg=True)
    z = cp.Variable(k, boolean=True)
    Z = np.zeros((N, k))
    Z[np.arange(N), owner] = 1.0                      # column j belongs to contact owner[j]
    cons = [W @ lam.T == margin * V.T, lam <= np.ones((d + 1, 1)) @ (Z @ z)[None, :],
            cp.sum(z) >= d + 1]
    problem = cp.Problem(cp.Minimize(cp.sum(z)), cons)
    problem.solve(solver="HIGHS")
    return np.flatnonzero(z.value > 0.5), problem.status


def closure_rows(n_values, repeat, budget):
    rows = []
    for n in n_values:
        chain = rectangle_chain(n)
        for label, (contacts, body) in (("frictionless", closing_grasp(chain, 2 * n + 4, seed=n)),
                                        ("μ = 0.5", closing_grasp(chain, n + 3, 0.5, seed=n))):
            result = chain_force_closure(chain, contacts, body)
            ours = median_time(lambda: chain_force_closure(chain, contacts, body), repeat=repeat,
                               budget=budget)
            bare = [getattr(chain_force_closure(chain, contacts, body).solution, "solve_time",
                            np.nan) for _ in range(repeat)]
            fresh = median_time(lambda: cvxpy_margin(chain, contacts, body), repeat=repeat,
                                warmup=2, budget=budget)
            s_cvx = cvxpy_margin(chain, contacts, body)
            agree = abs(s_cvx - result.margin) < 1e-6
            columns = chain.generalized_forces(contacts, body)[0].shape[1]
            rows.append([n, f"{len(contacts)} {label}", f"{n + 2}×{columns}", result.backend,
                         f"{ours * 1e6:.0f}", f"{np.median(bare) * 1e6:.0f}",
                         f"{fresh * 1e6:.0f}", f"{fresh / ours:.0f}x",
                         f"{result.closed} ({result.margin:.4f}, {'=' if agree else '≠'})"])
            print(f"  n={n} {label}: {ours * 1e6:.0f} µs, cvxpy {fresh * 1e6:.0f} µs", flush=True)
    return rows


def milp_rows(n_values, k=200, seed=0):
    rows = []
    for n in n_values:
        chain = rectangle_chain(n)
        candidates, body = chain.sample_boundary(n=160)
        idx = np.sort(np.random.default_rng(seed).choice(len(candidates), k, replace=False))
        candidates, body = candidates[idx], body[idx]
        t = time.perf_counter()
        plan = chain_synthesize(chain, candidates, body, method="milp")
        ours = time.perf_counter() - t
        t = time.perf_counter()
        chosen, status = cvxpy_milp(chain, candidates, body)
        fresh = time.perf_counter() - t
        closed = chain_force_closure(chain, candidates[chosen], body[chosen]).closed
        rows.append([n, k, f"{len(plan)} (optimal={plan.optimal}, closed={plan.found})",
                     f"{ours:.3f}", f"{chosen.size} ({status}, closed={closed})", f"{fresh:.3f}",
                     f"{fresh / ours:.1f}x"])
        print(f"  milp n={n}: {ours:.3f} s, cvxpy {fresh:.3f} s", flush=True)
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=50)
    parser.add_argument("--budget", type=float, default=2.0,
                        help="seconds per timing (fewer repeats beyond it)")
    parser.add_argument("--n-max", type=int, default=10)
    args = parser.parse_args(argv)
    from solvers.highs_ import silence_banner

    silence_banner()
    print(f"machine: {machine()}\n")
    closure = closure_rows(range(2, args.n_max + 1), args.repeat, args.budget)
    synthesis = milp_rows((2, 3))
    print()
    print(markdown_table(["n", "grasp", "W", "backend", "chain_force_closure µs",
                          "bare solver µs", "fresh cvxpy µs (CLARABEL)", "speed-up",
                          "closed (margin, = cvxpy)"], closure))
    print()
    print(markdown_table(["n", "candidates", "chain_synthesize milp: contacts", "seconds",
                          "fresh cvxpy MILP (HIGHS): contacts", "seconds", "cvxpy / ours"],
                         synthesis))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
