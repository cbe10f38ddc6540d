"""Random solver-layer test programs with a planted primal-dual optimum (see below)."""

import numpy as np

from solvers import SOC, ConicProgram, NonNeg, Status, Zero

from cases import Case

# ---------------------------------------------------------------------------
# Random programs with a planted primal-dual optimum
# ---------------------------------------------------------------------------
#
# Pick x*, and per cone a complementary pair (s, y): Zero rows s = 0, y free;
# NonNeg rows either (s > 0, y = 0) or (s = 0, y > 0); SOC blocks either
# s interior & y = 0, s = 0 & y interior, or both on the boundary on opposite
# rays s = a(1, v), y = β(1, −v) with ‖v‖ = 1 (so sᵀy = aβ(1 − vᵀv) = 0).
# Then b = A x* + s and q = −P x* − Aᵀ y make (x*, s, y) satisfy the KKT
# conditions, so x* is optimal with value ½x*ᵀPx* + qᵀx* and y is an optimal dual.
#
# Uniqueness. Any optimal x is complementary to y: rows with y_i > 0 have
# s_i = 0, SOC blocks with y interior have s = 0, and boundary blocks have s on
# the ray of w = (1, v)/√2, i.e. (I − wwᵀ) s = 0. Stacking these rows of A gives
# a matrix M; x is unique when [M; P] has rank n. Symmetrically any optimal y is
# complementary to s: it lives on the Zero rows, the active NonNeg rows, the
# blocks with s = 0 and (one degree of freedom) the boundary blocks, and solves
# Aᵀy = −q − P x*; y is unique when those columns of Aᵀ are independent.

_KIND_CODE = {"LP": 1, "QP": 2, "SOCP": 3, "QP+SOC": 4}


def _sample_pairs(rng, blocks, keep=None):
    """(s, y) per block; `keep` = previous (s, y) whose directions are reused."""
    s_parts, y_parts = [], []
    for i, (typ, dim, mode) in enumerate(blocks):
        if typ == "Zero":
            s_parts.append(np.zeros(dim))
            y_parts.append(rng.normal(size=dim))
        elif typ == "NonNeg":
            act = np.asarray(mode)
            s_parts.append(np.where(act, 0.0, rng.uniform(0.5, 2.0, dim)))
            y_parts.append(np.where(act, rng.uniform(0.5, 2.0, dim), 0.0))
        else:
            if mode == "boundary":
                v = keep[i] if keep is not None else _unit(rng, dim - 1)
                s_parts.append(rng.uniform(0.5, 2.0) * np.concatenate([[1.0], v]))
                y_parts.append(rng.uniform(0.5, 2.0) * np.concatenate([[1.0], -v]))
            else:
                w = rng.normal(size=dim - 1)
                inner = np.concatenate([[np.linalg.norm(w) + rng.uniform(0.5, 1.5)], w])
                zero = np.zeros(dim)
                s_parts.append(zero if mode == "y_interior" else inner)
                y_parts.append(inner if mode == "y_interior" else zero)
    return s_parts, y_parts


def _unit(rng, k):
    v = rng.normal(size=k)
    return v / np.linalg.norm(v)


def _directions(blocks, s_parts):
    return [s[1:] / s[0] if (t == "SOC" and m == "boundary") else None
            for (t, _, m), s in zip(blocks, s_parts)]


def _uniqueness(blocks, A, P, s_parts):
    """(pinned-row matrix M, dual-direction matrix D) of the planted solution."""
    M, D, start = [], [], 0
    for (typ, dim, mode), s in zip(blocks, s_parts):
        Ab = A[start:start + dim]
        if typ == "Zero":
            M.append(Ab)
            D.append(Ab.T)
        elif typ == "NonNeg":
            act = np.asarray(mode)
            M.append(Ab[act])
            D.append(Ab[act].T)
        elif mode == "y_interior":
            M.append(Ab)
            D.append(Ab.T)
        elif mode == "boundary":
            w = s / np.linalg.norm(s)
            proj = np.eye(dim) - np.outer(w, w)
            M.append((proj @ Ab)[1:])  # rank dim - 1
            u = np.concatenate([[1.0], -s[1:] / s[0]])
            D.append((Ab.T @ u)[:, None])
        start += dim
    n = A.shape[1]
    M = np.vstack(M) if M else np.zeros((0, n))
    D = np.hstack(D) if D else np.zeros((n, 0))
    if P is not None:
        M = np.vstack([M, P])
    return M, D


def _well_conditioned(mat, full_rank_dim):
    if full_rank_dim == 0:
        return True
    sv = np.linalg.svd(mat, compute_uv=False)
    return len(sv) >= full_rank_dim and sv[full_rank_dim - 1] >= 0.05 * sv[0]


def _assemble(name, kind, blocks, A, P, x, s_parts, y_parts):
    s, y = np.concatenate(s_parts), np.concatenate(y_parts)
    b = A @ x + s
    q = -A.T @ y - (P @ x if P is not None else 0.0)
    cones = [{"Zero": Zero, "NonNeg": NonNeg, "SOC": SOC}[t](d) for t, d, _ in blocks]
    prog = ConicProgram(q=q, A=A, b=b, cones=cones, P=P)
    M, D = _uniqueness(blocks, A, P, s_parts)
    n = A.shape[1]
    x_unique = np.linalg.matrix_rank(M) == n
    y_unique = np.linalg.matrix_rank(D) == D.shape[1]
    objective = float(q @ x + (0.5 * x @ P @ x if P is not None else 0.0))
    meta = dict(kind=kind, blocks=blocks, A=A, P=P, x=x, s_parts=s_parts, y_parts=y_parts,
                pattern=A != 0)
    return Case(name, prog, Status.OPTIMAL, objective, x if x_unique else None,
                y if y_unique else None, None, meta), (M, D)


def random_case(kind, seed):
    """A random feasible and bounded LP, QP, SOCP or QP+SOC with planted optimum.

    Deterministic in (kind, seed). Small (n <= 5), with x unique for LP and
    SOCP (the pinned rows number n) and for QP (P positive definite).
    """
    rng = np.random.default_rng([seed, _KIND_CODE[kind]])
    for _ in range(200):
        built = _try_random(kind, rng, f"random_{kind.replace('+', '').lower()}_{seed}")
        if built is not None:
            return built
    raise RuntimeError(f"could not generate a well-conditioned {kind} with seed {seed}")


def _try_random(kind, rng, name):
    n = int(rng.integers(3, 6))
    quad, soc = kind in ("QP", "QP+SOC"), kind in ("SOCP", "QP+SOC")
    blocks, pinned = [], 0
    mz = int(rng.integers(0, 3)) if n > 3 else int(rng.integers(0, 2))
    if mz:
        blocks.append(("Zero", mz, None))
        pinned += mz
    if soc:
        for _ in range(int(rng.integers(1, 3))):
            dim = int(rng.integers(3, 5))
            mode = str(rng.choice(["boundary", "y_interior", "s_interior"]))
            blocks.append(("SOC", dim, mode))
            pinned += {"boundary": dim - 1, "y_interior": dim, "s_interior": 0}[mode]
    if pinned > n:
        return None
    active = int(rng.integers(0, n - pinned + 1)) if quad else n - pinned
    inactive = int(rng.integers(1, 4))
    flags = rng.permutation(np.array([True] * active + [False] * inactive))
    cut = int(rng.integers(1, len(flags))) if len(flags) > 1 and rng.random() < 0.5 else len(flags)
    for part in (flags[:cut], flags[cut:]):
        if len(part):
            blocks.append(("NonNeg", len(part), tuple(bool(f) for f in part)))
    blocks = [blocks[i] for i in rng.permutation(len(blocks))]
    m = sum(d for _, d, _ in blocks)
    A = _random_matrix(rng, m, n)
    P = _random_pd(rng, n) if quad else None
    x = rng.normal(size=n)
    s_parts, y_parts = _sample_pairs(rng, blocks)
    built, (M, D) = _assemble(name, kind, blocks, A, P, x, s_parts, y_parts)
    if built.x is None or built.y is None:
        return None
    if not (_well_conditioned(M, n) and _well_conditioned(D, D.shape[1])):
        return None
    return built


def _random_matrix(rng, m, n, pattern=None):
    A = rng.normal(size=(m, n))
    if pattern is None:
        pattern = rng.random((m, n)) < 0.75
        pattern[np.arange(m), rng.integers(0, n, m)] = True
        pattern[rng.integers(0, m, n), np.arange(n)] = True
    A[~pattern] = 0.0
    A[pattern & (np.abs(A) < 0.1)] += 0.5  # keep the pattern's entries nonzero
    return A


def _random_pd(rng, n):
    M = rng.normal(size=(n, n))
    return M @ M.T / n + 0.5 * np.eye(n)


def refresh(c: Case, seed, change):
    """New numbers for a random case, same sparsity pattern and cones, known optimum.

    change = "q": new y (A, b, P unchanged); "b": new x*, s for LP/SOCP
    (A, q unchanged); "all": new A (same pattern), P, x*, s, y.
    """
    meta = c.meta
    rng = np.random.default_rng([seed, 99])
    blocks, A, P, x = meta["blocks"], meta["A"], meta["P"], meta["x"]
    s_parts, y_parts = meta["s_parts"], meta["y_parts"]
    for _ in range(200):
        if change == "q":
            _, y_new = _sample_pairs(rng, blocks, keep=_directions(blocks, s_parts))
            out, _ = _assemble(c.name + "_q", meta["kind"], blocks, A, P, x, s_parts, y_new)
            return out
        if change == "b":
            if P is not None:
                raise ValueError("a b-only change keeps q only when P is None")
            s_new, _ = _sample_pairs(rng, blocks, keep=_directions(blocks, s_parts))
            # keep each boundary block's y on the opposite ray: same directions reused
            out, _ = _assemble(c.name + "_b", meta["kind"], blocks, A, P, rng.normal(size=len(x)),
                               s_new, y_parts)
            return out
        A_new = _random_matrix(rng, *A.shape, pattern=meta["pattern"])
        P_new = None if P is None else _random_pd(rng, len(x))
        s_new, y_new = _sample_pairs(rng, blocks)
        out, (M, D) = _assemble(c.name + "_all", meta["kind"], blocks, A_new, P_new,
                                rng.normal(size=len(x)), s_new, y_new)
        if out.x is not None and out.y is not None and _well_conditioned(M, len(x)) \
                and _well_conditioned(D, D.shape[1]):
            return out
    raise RuntimeError("could not refresh the case")


RANDOM_SEEDS = (0, 1, 2)
RANDOM_CASES = [random_case(k, s) for k in ("LP", "QP", "SOCP", "QP+SOC") for s in RANDOM_SEEDS]
