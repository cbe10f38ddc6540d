"""Fixture planning: immobilise a workpiece with 4 frictionless locators on chosen edges.

A fixture holds a part with frictionless locators (pins, clamps); the part is
immobilised exactly when the locators give first-order form closure, i.e.
frictionless force closure. Locators may only touch some edges (the others are
machined, or face away from the fixture plate), so the candidates are sampled on
those edges only, with ``sample_boundary(where=[edge indices])``.

milp finds the fewest locators (d_w + 1 = 4 in the plane, the minimum possible);
greedy (delete redundant locators while one exists) is shown for comparison.

    python examples/fixture_planning.py [--out fixture.png] [--edges 0 2 4 6] [--n 60]
"""

from __future__ import annotations

import argparse
import os
import sys
import time

try:
    import closure  # noqa: F401
except ImportError:  # run from a clone without installing
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from closure import shapes
from closure.plot import plot_planar
from closure.synthesis import exists_closure, synthesize

#: an irregular bracket (counter-clockwise); edge i joins vertex i and vertex i + 1
WORKPIECE = [[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [1.6, 1.4], [1.2, 3.0], [0.0, 3.2]]
#: edges the locators may touch: 0 bottom, 2 the slanted top of the foot,
#: 3 the slanted inner wall, 5 the left side
DEFAULT_EDGES = [0, 2, 3, 5]


def describe(name, plan, labels, seconds):
    print(f"\n{name}: {len(plan)} locators, closure margin {plan.result.margin:.4f}, "
          f"optimal={plan.optimal}, {seconds * 1e3:.0f} ms")
    print("   edge   point               inward normal")
    for i, p, n in zip(plan.indices, plan.contacts.points, plan.contacts.normals):
        print(f"   {labels[i]:>4}   ({p[0]:6.3f}, {p[1]:6.3f})    ({n[0]:6.3f}, {n[1]:6.3f})")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="fixture.png",
                        help="picture to write (default fixture.png)")
    parser.add_argument("--edges", type=int, nargs="+", default=DEFAULT_EDGES,
                        help=f"edges that may carry locators (default {DEFAULT_EDGES})")
    parser.add_argument("--n", type=int, default=60, help="candidate locators (default 60)")
    args = parser.parse_args(argv)

    part = shapes.polygon(WORKPIECE)
    candidates, labels = part.sample_boundary(n=args.n, where=args.edges, return_labels=True)
    print(f"workpiece: {part}")
    print(f"candidates: {len(candidates)} on edges {sorted(set(labels.tolist()))}")

    existence = exists_closure(candidates)
    if not existence:
        u = existence.certificate.wrench
        print("no fixture on these edges can immobilise the part; an unresisted wrench "
              f"(fx, fy, tau/rho) = ({u[0]:.3f}, {u[1]:.3f}, {u[2]:.3f})")
        return 1

    t = time.perf_counter()
    milp = synthesize(candidates, method="milp")
    t_milp = time.perf_counter() - t
    t = time.perf_counter()
    greedy = synthesize(candidates, method="greedy")
    t_greedy = time.perf_counter() - t
    describe("milp (fewest locators)", milp, labels, t_milp)
    describe("greedy (for comparison)", greedy, labels, t_greedy)

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 5.5))
    FigureCanvasAgg(fig)
    for ax, name, plan in zip(fig.subplots(1, 2), ("milp", "greedy"), (milp, greedy)):
        v = part.vertices
        for k, e in enumerate(sorted(set(args.edges))):
            a, b = v[e], v[(e + 1) % len(v)]
            ax.plot([a[0], b[0]], [a[1], b[1]], color="tab:green", linewidth=5, alpha=0.35,
                    solid_capstyle="butt", zorder=2, label="locator edges" if k == 0 else None)
        plot_planar(part, candidates=candidates, fingers=plan.contacts, ax=ax,
                    title=f"{name}: {len(plan)} locators, margin {plan.result.margin:.3f}")
        for i, p in zip(plan.indices, plan.contacts.points):
            ax.annotate(f"e{labels[i]}", p, textcoords="offset points", xytext=(6, 6),
                        fontsize=8, color="tab:red")
    fig.savefig(args.out, dpi=110, bbox_inches="tight")
    print(f"\nwrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
