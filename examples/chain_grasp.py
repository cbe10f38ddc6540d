"""Grasping planar articulated chains: 2 and 3 polygons given as point clouds, joined by hinges.

The seed paper's setting: each object is known only by points sampled on its
boundary with outward normals (``shapes.point_cloud``), consecutive objects
share an edge and turn about a hinge at its midpoint, the fingers are
frictionless. A chain of n bodies has n + 2 generalized coordinates (the base
pose, then the joint angles), so a frictionless closure grasp needs at least
n + 3 contacts: 5 for two objects, 6 for three.

1. Fingers everywhere: force closure of all candidates together
   (`chain_force_closure`) says whether any closure grasp exists.
2. Synthesis: milp finds the fewest contacts (n + 3); greedy (delete redundant
   contacts while one exists) is shown for comparison.

    python examples/chain_grasp.py [--out-dir .] [--spacing 0.05] [--friction 0.0]

writes chain2.png and chain3.png in --out-dir.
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

from closure import Chain, chain_force_closure, chain_synthesize, shapes
from closure.plot import plot_chain

#: three irregular convex polygons, consecutive ones sharing an edge (counter-clockwise)
POLYGONS = [
    [[0.0, 0.0], [2.0, -0.3], [2.2, 1.2], [1.0, 1.6], [-0.2, 0.9]],   # pentagon
    [[2.0, -0.3], [4.2, 0.1], [3.8, 1.3], [2.2, 1.2]],                # quadrilateral
    [[4.2, 0.1], [5.6, 0.7], [3.8, 1.3]],                             # triangle
]


def cloud_of(vertices, spacing):
    """The polygon as the paper sees it: boundary points with OUTWARD normals."""
    sample = shapes.polygon(vertices).sample_boundary(spacing=spacing)
    return shapes.point_cloud(sample.points, -sample.normals)


def chain_of(n, spacing):
    """n point-cloud bodies; hinge k at the midpoint of the edge bodies k and k + 1 share."""
    polys = POLYGONS[:n]
    joints = []
    for a, b in zip(polys, polys[1:]):
        shared = [v for v in a if v in b]
        joints.append(np.mean(shared, axis=0))
    return Chain(joints, [cloud_of(p, spacing) for p in polys])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out-dir", default=".", help="where chain2.png, chain3.png go")
    parser.add_argument("--spacing", type=float, default=0.05,
                        help="distance between boundary points of the clouds (default 0.05)")
    parser.add_argument("--friction", type=float, default=0.0,
                        help="Coulomb friction of the contacts (default 0: frictionless)")
    args = parser.parse_args(argv)
    os.makedirs(args.out_dir, exist_ok=True)

    # warm up imports and the first solver calls, so that the seconds compare the methods
    warm = chain_of(2, 0.1)
    chain_synthesize(warm, *warm.sample_boundary(friction=args.friction), method="milp")

    header = (f"{'chain':<10} {'candidates':>10} {'everywhere':>10} {'method':<7} "
              f"{'contacts':>8} {'per body':<12} {'margin':>7} {'seconds':>8}  optimal")
    print(f"Planar chains of point-cloud polygons, mu = {args.friction} "
          f"(lower bound n + 3 frictionless)\n")
    print(header)
    print("-" * len(header))
    for n in (2, 3):
        chain = chain_of(n, args.spacing)
        candidates, body = chain.sample_boundary(friction=args.friction)
        t = time.perf_counter()
        everywhere = chain_force_closure(chain, candidates, body)
        t_all = time.perf_counter() - t
        label = f"{n} bodies"
        print(f"{label:<10} {len(candidates):>10} {str(everywhere.closed):>10} {'all':<7} "
              f"{len(candidates):>8} {'':<12} {everywhere.margin:>7.4f} {t_all:>8.3f}")
        plans = {}
        for method in ("milp", "greedy"):
            t = time.perf_counter()
            plan = chain_synthesize(chain, candidates, body, method=method)
            seconds = time.perf_counter() - t
            # chain_synthesize re-checks its answer; check once more from scratch
            assert chain_force_closure(chain, plan.contacts, body[plan.indices]).closed
            per_body = np.bincount(body[plan.indices], minlength=n).tolist()
            plans[method] = plan
            print(f"{'':<10} {'':>10} {'':>10} {method:<7} {len(plan):>8} {str(per_body):<12} "
                  f"{plan.result.margin:>7.4f} {seconds:>8.3f}  {plan.optimal}")
        plan = plans["milp"]
        path = os.path.join(args.out_dir, f"chain{n}.png")
        plot_chain(chain, candidates, body, plan.contacts, body[plan.indices], path=path,
                   title=f"{n} point-cloud polygons, {n - 1} hinge{'s' if n > 2 else ''}: "
                         f"milp closes with {len(plan)} contacts (n + 3 = {n + 3})")
        print(f"{'':<10} wrote {path}")
    print("\n(everywhere: closure of all candidates at once; margin: the force-closure margin s*\n"
          " of the contacts over R^(n+2) — milp minimises their number subject to its robustness\n"
          " margin eps = 1e-2, it does not maximise s*)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
