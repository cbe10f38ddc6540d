"""Grasp synthesis: does a closure grasp exist, and how few fingers does it need?

1. Existence ("fingers everywhere", Mishra, Schwartz and Sharir): sample the
   boundary densely and ask force closure of all samples together. A
   frictionless disc, sphere or cylinder has no closure grasp; the certificate
   is the wrench nobody resists (a torque about the axis).
2. Synthesis on a frictional polygon with the three methods: greedy (delete
   redundant fingers), sparse (reweighted group-L1) and milp (the exact minimum).

    python examples/grasp_synthesis.py [--out grasps.png] [--friction 0.4] [--n 80]
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

try:
    import closure  # noqa: F401
except ImportError:  # run from a clone without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from closure import force_closure, shapes
from closure.plot import plot_planar
from closure.synthesis import exists_closure, synthesize

#: a convex pentagon without parallel edges (counter-clockwise)
PENTAGON = [[0.0, 0.0], [3.0, -0.4], [3.6, 1.6], [1.7, 2.9], [-0.3, 1.8]]


def existence_table(n):
    cases = [
        ("disc, frictionless", shapes.disc(1.0), 0.0),
        ("disc, mu = 0.3", shapes.disc(1.0), 0.3),
        ("ellipse 1 x 0.6, frictionless", shapes.ellipse(1.0, 0.6), 0.0),
        ("pentagon, frictionless", shapes.polygon(PENTAGON), 0.0),
        ("sphere, frictionless", shapes.sphere(1.0), 0.0),
        ("cylinder, frictionless", shapes.cylinder(0.5, 2.0), 0.0),
        ("box 1 x 2 x 3, frictionless", shapes.box([1.0, 2.0, 3.0]), 0.0),
    ]
    print(f"Existence: fingers everywhere ({n} samples each)")
    print(f"  {'shape':<32} {'exists':<7} {'rank':<5} unresisted wrench u (scaled: f, tau/rho)")
    for name, shape, mu in cases:
        e = exists_closure(shape, n=n, friction=mu)
        r = e.result
        u = "" if e.exists else np.array2string(np.round(e.certificate.wrench, 3) + 0.0,
                                                separator=", ")
        print(f"  {name:<32} {str(e.exists):<7} {r.rank}/{r.wrench_dim}  {u}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="grasps.png", help="picture to write (default grasps.png)")
    parser.add_argument("--friction", type=float, default=0.4,
                        help="Coulomb friction (default 0.4)")
    parser.add_argument("--n", type=int, default=80, help="candidates on the polygon (default 80)")
    args = parser.parse_args(argv)

    existence_table(400)

    part = shapes.polygon(PENTAGON)
    candidates = part.sample_boundary(n=args.n, friction=args.friction)
    print(f"\nSynthesis on {part}, {len(candidates)} candidates, mu = {args.friction}")
    print(f"  {'method':<8} {'fingers':>7} {'margin':>8} {'seconds':>8}  optimal")
    # warm up (imports, first solver calls) so that the seconds compare the methods
    for method in ("greedy", "sparse", "milp"):
        synthesize(shapes.box([2.0, 1.0]).sample_boundary(n=12, friction=args.friction),
                   method=method)
    plans = {}
    for method in ("greedy", "sparse", "milp"):
        t = time.perf_counter()
        plan = synthesize(candidates, method=method)
        seconds = time.perf_counter() - t
        # every plan is re-checked by synthesize; check once more here, from scratch
        assert force_closure(candidates[plan.indices]).closed
        plans[method] = plan
        print(f"  {method:<8} {len(plan):>7} {plan.result.margin:>8.4f} {seconds:>8.3f}  "
              f"{plan.optimal}")
    print("  (margin: force-closure margin s* of the chosen fingers; milp minimises the number of\n"
          "   fingers subject to its robustness margin eps = 1e-2, it does not maximise s*)")

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(15, 5.2))
    FigureCanvasAgg(fig)
    for ax, (method, plan) in zip(fig.subplots(1, 3), plans.items()):
        plot_planar(part, candidates=candidates, fingers=plan.contacts, ax=ax,
                    title=f"{method}: {len(plan)} fingers (mu = {args.friction}), "
                          f"margin {plan.result.margin:.3f}")
    fig.savefig(args.out, dpi=100, bbox_inches="tight")
    print(f"\nwrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
