"""Shared helpers of the benchmark scripts: timing, tables, problem instances."""

from __future__ import annotations

import platform
import statistics
import time

import numpy as np


def median_time(fn, repeat=200, warmup=5, budget=5.0):
    """Median wall seconds of fn() over `repeat` calls (fewer if over `budget` s)."""
    for _ in range(warmup):
        fn()
    times = []
    start = time.perf_counter()
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
        if time.perf_counter() - start > budget:
            break
    return statistics.median(times)


def markdown_table(header, rows):
    """A GitHub markdown table."""
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def machine():
    """One line naming this machine and the numpy build."""
    import os

    return (f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
            f"numpy {np.__version__}")


def random_spatial_grasp(k=4, friction=0.5, seed=0):
    """k hard contacts on the unit sphere with inward normals (a random 3D grasp)."""
    from closure import ContactSet

    rng = np.random.default_rng(seed)
    p = rng.normal(size=(k, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return ContactSet(p, -p, friction=friction)


def random_planar_frictionless(k=4, seed=0):
    """k frictionless contacts on a random convex-ish planar object (ellipse)."""
    from closure import ContactSet

    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, k))
    a, b = 2.0, 1.0
    p = np.stack([a * np.cos(t), b * np.sin(t)], axis=1)
    n = -np.stack([np.cos(t) / a, np.sin(t) / b], axis=1)
    return ContactSet(p, n)
