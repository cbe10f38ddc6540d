"""Tests of closure.kernels: the compiled arithmetic of all-hard spatial grasps.

The kernel must give what the numpy functions give (`reference`,
`cone_basis`, `basis_wrenches`, `margin_values`, the Gram eigenvalues), and
what docs/conventions.md defines, rebuilt here by hand (np.cross torques, the frame of
Duff et al., inscribed edges); `force_closure` must answer the same with the
compiled path on and off.
"""

import contextlib
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from closure import ContactSet, equilibrium, examples, force_closure, kernels
from closure.cones import cone_basis
from closure.grasp_arrays import GraspArrays
from closure.programs import margin_values
from closure.wrenches import basis_wrenches, reference

from closure_checks import (
    assert_closed_certificate,
    assert_unresisted_certificate,
    make_grasp,
    random_grasp,
    wrench_of,
)

compiled = pytest.mark.skipif(not kernels.enabled(), reason="numba not installed or CLOSURE_JIT=0")

PROPS = settings(max_examples=40, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.too_slow])


def grasp(seed, k, mu=0.5, spread=0.8):
    rng = np.random.default_rng(seed)
    P, N = random_grasp(rng, 3, k, spread=spread)
    mus = mu * rng.uniform(0.5, 1.5, size=k)
    return ContactSet(P, N, friction=mus)


def numpy_path(cs, cone, center=None, scale=None):
    c, rho = reference(cs, center, scale)
    basis = cone_basis(cs, cone)
    W = basis_wrenches(cs, basis, c, rho)
    lam = np.linalg.eigvalsh(W @ W.T)
    return GraspArrays(c, rho, basis, W, (lam[0], lam[-1]))


def fields(g):
    """The arrays of a GraspArrays, and the basis's structure, to compare paths."""
    return (g.center, g.scale, g.basis.forces, g.W, g.gram[0], g.gram[1], g.basis.owner,
            g.basis.normal, g.basis.n_nonneg, len(g.basis.soc_sizes))


def assert_same(got, want, rtol=1e-12):
    assert isinstance(got, GraspArrays)
    names = ("c", "rho", "forces", "W", "lam_min", "lam_max", "owner", "normal", "n_nonneg",
             "soc_blocks")
    for name, a, b in zip(names, fields(got), fields(want)):
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        assert a.shape == b.shape, name
        scale = 1.0 + np.abs(b).max(initial=0.0)
        assert np.abs(a - b).max(initial=0.0) <= rtol * scale, name


# ------------------------------------------------------------ against the numpy path
@compiled
@PROPS
@given(st.integers(0, 10**6), st.integers(1, 8), st.sampled_from(["exact", 3, 4, 8]),
       st.booleans())
def test_kernel_equals_numpy_path(seed, k, cone, given_reference):
    cs = grasp(seed, k)
    center = scale = None
    if given_reference:
        rng = np.random.default_rng(seed + 1)
        center, scale = rng.normal(size=3), float(rng.uniform(0.1, 5.0))
    m = 0 if cone == "exact" else cone
    got = kernels.hard_grasp(cs.points, cs.normals, cs.friction, m, center, scale)
    assert_same(got, numpy_path(cs, cone, center, scale))


@compiled
@pytest.mark.parametrize("normal", [
    [0, 0, 1], [0, 0, -1], [1, 0, 0], [0, 1, 0], [0, 1, -0.0], [1, 1, -0.0],
    [1e-9, 0, -1], [-1e-9, 1e-9, -1], [0.3, -0.4, -1e-14],
])
@pytest.mark.parametrize("cone", ["exact", 6])
def test_frame_branches_equal_numpy(normal, cone):
    # n_z = ±1, 0, −0.0 and near −1 exercise both signs s of the frame construction
    P = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]])
    N = np.array([normal, [0.0, -1.0, 0.2]], dtype=float)
    cs = ContactSet(P, N, friction=0.7)
    got = kernels.hard_grasp(cs.points, cs.normals, cs.friction, 0 if cone == "exact" else cone)
    assert_same(got, numpy_path(cs, cone))


# ------------------------------------------------------------ against the conventions by hand
@compiled
def test_kernel_geometry_by_hand():
    cs = grasp(7, 5)
    k = len(cs)
    g = kernels.hard_grasp(cs.points, cs.normals, cs.friction, 0)
    c, rho, forces, W, (low, high) = g.center, g.scale, g.basis.forces, g.W, g.gram
    # docs/conventions.md: c = the mean of the points, ρ = the largest distance from it
    assert np.allclose(c, cs.points.mean(axis=0), atol=1e-14)
    assert np.isclose(rho, np.linalg.norm(cs.points - c, axis=1).max(), rtol=1e-14)
    cols = forces.reshape(k, 3, 3)
    for i in range(k):
        n, mu = cs.normals[i], cs.friction[i]
        u, v = cols[i, 1] / mu, cols[i, 2] / mu
        # (u, v, n) right-handed orthonormal, the exact block's columns (n, μu, μv)
        assert np.allclose(cols[i, 0], n, atol=1e-15)
        assert np.allclose([u @ u, v @ v, u @ v, u @ n, v @ n], [1, 1, 0, 0, 0], atol=1e-14)
        assert np.allclose(np.cross(u, v), n, atol=1e-14)
        for j in range(3):
            assert np.allclose(W[:, 3 * i + j], wrench_of(cs.points[i], cols[i, j], c, rho),
                               atol=1e-14)
    # the margin program's nonzeros come from its builder, on the kernel's W and basis:
    # per column the 6 wrench entries, the normal flag, −1; then a 1 per normal column
    values = margin_values(W, g.basis)
    per = values[:8 * 3 * k].reshape(3 * k, 8)
    assert np.array_equal(per[:, :6], W.T)
    assert np.array_equal(per[:, 6], np.tile([1.0, 0.0, 0.0], k))
    assert np.array_equal(per[:, 7], -np.ones(3 * k))
    assert np.array_equal(values[8 * 3 * k:], np.ones(k))
    lam = np.linalg.eigvalsh(W @ W.T)
    assert np.isclose(low, lam[0], atol=1e-12) and np.isclose(high, lam[-1], rtol=1e-12)


@compiled
def test_polyhedral_edges_by_hand():
    # edge j of contact i: n + μ(cos θ_j u + sin θ_j v), θ_j = 2πj/m, normal part 1, tangent μ
    cs = grasp(3, 3)
    m = 5
    forces = kernels.hard_grasp(cs.points, cs.normals, cs.friction, m).basis.forces
    exact = kernels.hard_grasp(cs.points, cs.normals, cs.friction, 0).basis.forces
    theta = 2 * np.pi * np.arange(m) / m
    for i in range(3):
        n, mu = cs.normals[i], cs.friction[i]
        u, v = exact[3 * i + 1] / mu, exact[3 * i + 2] / mu
        want = n + mu * (np.cos(theta)[:, None] * u + np.sin(theta)[:, None] * v)
        assert np.allclose(forces[m * i:m * (i + 1)], want, atol=1e-14)
        assert np.allclose(forces[m * i:m * (i + 1)] @ n, 1.0, atol=1e-14)


# ------------------------------------------------------------ inputs
@compiled
def test_array_layouts_give_the_same_answer():
    cs = grasp(11, 4)
    want = kernels.hard_grasp(cs.points, cs.normals, cs.friction, 8)
    writable = [np.array(a) for a in (cs.points, cs.normals, cs.friction)]
    fortran = [np.asfortranarray(cs.points), np.asfortranarray(cs.normals), cs.friction]
    strided = [np.repeat(cs.points, 2, axis=0)[::2], cs.normals, np.repeat(cs.friction, 2)[::2]]
    for arrays in (writable, fortran, strided):
        assert_same(kernels.hard_grasp(*arrays, 8), want, rtol=0.0)
    # integer arrays are converted (the one compiled signature takes float64)
    ints = ContactSet(np.array([[1, 0, 0], [-1, 0, 0]]), np.array([[-1, 0, 0], [1, 0, 0]]),
                      friction=1.0)
    got = kernels.hard_grasp(ints.points.astype(int), ints.normals.astype(int), [1, 1], 4)
    assert_same(got, numpy_path(ints, 4))


def test_contact_arrays_are_c_contiguous_whatever_the_input():
    # the compiled signature takes C-contiguous arrays: a Fortran-ordered or strided input
    # must not send every call down the conversion path
    P, N = random_grasp(np.random.default_rng(4), 3, 5)
    for points, normals in ((np.asfortranarray(P), np.asfortranarray(N)), (P.T.copy().T, N),
                            (np.repeat(P, 2, axis=0)[::2], np.repeat(N, 2, axis=0)[::2])):
        cs = ContactSet(points, normals, friction=0.5)
        assert cs.points.flags.c_contiguous and cs.normals.flags.c_contiguous
        for sub in (cs[[0, 2, 4]], cs[1:3], cs + cs, cs.transformed(np.eye(3), [1.0, 0, 0])):
            assert sub.points.flags.c_contiguous and sub.normals.flags.c_contiguous


_GOOD = (np.zeros((2, 3)), np.ones((2, 3)), np.ones(2))


@compiled
@pytest.mark.parametrize("args, kwargs, name", [
    ((np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0), 0), {}, "points"),
    ((np.zeros((2, 2)), np.zeros((2, 2)), np.ones(2), 0), {}, "points"),
    ((np.zeros((2, 3)), np.zeros((3, 3)), np.ones(2), 0), {}, "normals"),
    ((np.zeros((2, 3)), np.ones((2, 3)), np.ones(3), 0), {}, "mu"),
    ((*_GOOD, 2), {}, "m"),
    ((*_GOOD, 3.5), {}, "m"),
    ((*_GOOD, np.float64(5.0)), {}, "m"),
    ((*_GOOD, True), {}, "m"),
    ((*_GOOD, 0), {"center": np.zeros(2)}, "center"),
    ((*_GOOD, 0), {"center": [0.0, np.nan, 0.0]}, "center"),
    ((*_GOOD, 0), {"scale": "2.0"}, "scale"),
    ((*_GOOD, 0), {"scale": -1.0}, "scale"),
    ((*_GOOD, 0), {"scale": float("nan")}, "scale"),
    ((np.zeros((2, 3)) + 1j, *_GOOD[1:], 0), {}, "points"),
    ((np.full((2, 3), np.inf), *_GOOD[1:], 0), {}, "points"),
])
def test_bad_input_names_the_argument(args, kwargs, name):
    with pytest.raises(ValueError, match=name):
        kernels.hard_grasp(*args, **kwargs)


# ------------------------------------------------------------ the analyses, on and off
@contextlib.contextmanager
def kernel_off():
    previous = kernels.set_enabled(False)
    try:
        yield
    finally:
        kernels.set_enabled(previous)


def answers(cs, cone, **kw):
    on = force_closure(cs, cone=cone, **kw)
    with kernel_off():
        off = force_closure(cs, cone=cone, **kw)
    return on, off


@compiled
@PROPS
@given(st.integers(0, 10**6), st.integers(2, 6), st.sampled_from(["exact", 4, 8]),
       st.floats(0.1, 1.0))
def test_force_closure_same_with_and_without_kernel(seed, k, cone, mu):
    cs = make_grasp(seed, 3, k, mu)
    on, off = answers(cs, cone)
    assert on.closed == off.closed
    assert on.rank == off.rank and on.backend == off.backend
    if np.isfinite(off.margin):
        assert abs(on.margin - off.margin) <= 1e-7 * (1 + abs(off.margin))
    assert np.allclose(on.center, off.center, atol=1e-14) and np.isclose(on.scale, off.scale)
    if on.closed:
        assert_closed_certificate(on, cs)
    elif on.certificate.kind == "unresisted_wrench":
        assert_unresisted_certificate(on, cs, cone)


@compiled
@pytest.mark.parametrize("name, contacts, cone", [
    case for case in examples.catalog() if case[1].all_hard])
def test_textbook_grasps_same_with_and_without_kernel(name, contacts, cone):
    # the spatial hard-contact grasps of `closure demo`, each on both paths:
    # - three at 120° on a sphere's equator, μ = 0.5: equal normal forces 1/3 are an internal
    #   force; exact cones: margin 1/3 (tangential parts only lower c − ‖a‖); 8 edges: the
    #   24 weights sum to the unit normal total, so min ≤ 1/24, reached by equal weights
    #   (each ring of inscribed edges sums to 8n): margin 1/24;
    # - two on opposite box faces: no torque about the axis joining them, rank 5, not closed
    want = {"exact": 1 / 3, 8: 1 / 24}
    on, off = answers(contacts, cone)
    for result in (on, off):
        if contacts.points.shape[0] == 3:
            assert result.closed and np.isclose(result.margin, want[cone], atol=1e-6)
        else:
            assert not result.closed and result.rank == 5
    assert on.backend == off.backend


@compiled
def test_given_center_and_scale_reach_the_kernel():
    cs = grasp(5, 4)
    on, off = answers(cs, "exact", center=[0.3, -0.2, 1.0], scale=2.5)
    assert np.array_equal(on.center, [0.3, -0.2, 1.0]) and on.scale == 2.5
    assert on.closed == off.closed and np.isclose(on.margin, off.margin, atol=1e-7)
    hinted = ContactSet(cs.points, cs.normals, cs.friction, center=[1.0, 1.0, 1.0], scale=3.0)
    on, off = answers(hinted, 8)
    assert np.array_equal(on.center, [1.0, 1.0, 1.0]) and on.scale == 3.0
    assert on.closed == off.closed and np.isclose(on.margin, off.margin, atol=1e-7)


@compiled
def test_bad_center_is_still_a_value_error():
    cs = grasp(5, 4)
    with pytest.raises(ValueError, match="center"):
        force_closure(cs, center=[1.0, 2.0])
    with pytest.raises(ValueError, match="scale"):
        force_closure(cs, scale=-1.0)


@compiled
@pytest.mark.parametrize("objective", ["feasible", "max_normal", "sum_squares"])
def test_equilibrium_same_with_and_without_kernel(objective):
    # three hard fingers at 120° on a sphere's equator, μ = 0.5, are in force closure, so
    # every load, here gravity (0, 0, −1) and a torque about z, can be resisted: feasible
    cs = examples.sphere_three(0.5)
    load = np.array([0.0, 0.0, -1.0, 0.0, 0.0, 0.2])
    on = equilibrium(cs, load, objective=objective)
    with kernel_off():
        off = equilibrium(cs, load, objective=objective)
    assert on.feasible and off.feasible
    # the forces balance the load: Σ fᵢ = −f_ext (checked here with the forces alone)
    assert np.allclose(on.forces.sum(axis=0), -load[:3], atol=1e-6)
    if objective != "feasible":  # the optimum is unique in value
        assert np.isclose(on.max_normal, off.max_normal, rtol=1e-6)
    if objective == "sum_squares":  # strictly convex: the forces themselves are unique
        assert np.allclose(on.forces, off.forces, atol=1e-6)


@compiled
def test_warm_loads_the_kernel_unless_switched_off():
    assert kernels.warm() and kernels._compiled is not None
    previous = kernels.set_enabled(False)
    try:
        assert not kernels.warm()
    finally:
        kernels.set_enabled(previous)


@compiled
def test_set_enabled_returns_the_previous_state():
    assert kernels.set_enabled(False) is True
    try:
        assert not kernels.enabled()
    finally:
        assert kernels.set_enabled(True) is False
    assert kernels.enabled()


@pytest.mark.parametrize("value", ["0", "false", "No", " off "])
def test_environment_switch_turns_the_kernel_off(value):
    code = ("import closure.kernels as k, sys; import closure; "
            "sys.exit(0 if not k.enabled() and 'numba' not in sys.modules else 1)")
    env = dict(os.environ, CLOSURE_JIT=value)
    assert subprocess.run([sys.executable, "-c", code], env=env).returncode == 0


_BROKEN = """
import warnings, numpy as np
from closure import ContactSet, force_closure, kernels
cs = ContactSet([[1, 0, 0], [-1, 0, 0], [0, 1, 0]], [[-1, 0, 0], [1, 0, 0], [0, -1, 0]],
                friction=0.5)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    result = force_closure(cs)
assert not kernels.enabled()
assert any("numpy path" in str(w.message) for w in caught)
print(result.closed)
"""


def test_a_numba_that_cannot_import_falls_back_to_numpy(tmp_path):
    # a numba built for another numpy fails on import: the analyses must still answer
    fake = tmp_path / "numba"
    fake.mkdir()
    (fake / "__init__.py").write_text('raise ImportError("built for another numpy")\n')
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get(
        "PYTHONPATH", "")]), CLOSURE_JIT="1")
    run = subprocess.run([sys.executable, "-c", _BROKEN], env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    # the expected decision is the numpy path's, computed here with the kernel switched off
    with kernel_off():
        want = force_closure(ContactSet([[1, 0, 0], [-1, 0, 0], [0, 1, 0]],
                                        [[-1, 0, 0], [1, 0, 0], [0, -1, 0]], friction=0.5))
    assert run.stdout.split()[-1] == str(want.closed)
