"""Certificates of closure and of its failure, checked in plain numpy.

- Closed: weights x of the cone basis with W x ≈ 0, Σ_normal x = 1, strictly
  inside every cone, and rank W = d_w. The residual r = W x is absorbed by
  the correction δ = −W⁺ r, ‖δ‖ ≤ ‖r‖/σ_min(W); x + δ is still inside every
  cone when the interior slack exceeds 2‖r‖/σ_min (a unit change of x moves
  c − ‖t‖ by at most √2). So the check proves that an exact internal force
  strictly inside the cones exists, which with full rank is force closure
  (Murray, Li and Sastry, Prop. 5.2).
- Not closed by a margin in (0, tol]: the internal force, checked as above
  ("margin_below_tol"); there is no unresisted wrench to show.
- Not closed: a unit wrench direction u with Wᵢᵀu ∈ Kᵢ* for every cone (up to
  `tol`): no contact force has a negative component along u, so an external
  wrench along u cannot be resisted.

docs/conventions.md, "Certificates".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .cones import ConeBasis
from .tolerances import DIRECTION_TOL, RESIDUAL_TOL, SLACK_TOL


@dataclass(frozen=True, repr=False)
class Certificate:
    """Evidence for a closure answer, re-checked before it is returned.

    Attributes
    ----------
    kind : str
        "internal_force" (closed), "unresisted_wrench" (not closed), or
        "margin_below_tol" (not closed because the margin, though positive,
        is at most tol: the weights are an internal force with that margin).
    weights : (N,) array or None
        Cone-basis weights of the internal force (closed, margin_below_tol).
    wrench : (d_w,) array or None
        Unit wrench direction u that cannot be resisted (not closed).
    residual : float
        ‖W x‖₂ (closed) or the worst dual-cone violation of u (not closed).
    slack : float
        Smallest interior slack of the weights (closed) or the smallest
        dual-cone slack of Wᵀu (not closed).
    sigma_min : float
        Smallest singular value of W (0 when rank deficient).

    Notes
    -----
    The checks that produce each kind are `check_internal_force` and
    `check_unresisted` (docs/conventions.md, "Certificates").
    """

    kind: str
    weights: np.ndarray | None
    wrench: np.ndarray | None
    residual: float
    slack: float
    sigma_min: float

    def __repr__(self) -> str:
        return (f"Certificate({self.kind}, residual={self.residual:.2e}, slack={self.slack:.3g}, "
                f"sigma_min={self.sigma_min:.3g})")


def cone_slacks(values: np.ndarray, basis: ConeBasis) -> np.ndarray:
    """Per cone of a 1-D vector: the value for generators, v₀ − ‖v₁:‖ for each SOC block.

    The interior slack of weights (how far inside K they are) and, applied
    to Wᵀu, the dual-cone slack of a direction u (R₊ and the second-order
    cones are self-dual); docs/conventions.md, "Certificates".
    """
    n0 = basis.n_nonneg
    if not basis.soc_sizes:
        return values[:n0]
    r = basis.block
    if r == 3 and not n0:
        return values[0::3] - np.hypot(values[1::3], values[2::3])
    if r and not n0:
        v = values.reshape(-1, r)
        t = v[:, 1:]
        return v[:, 0] - np.sqrt(np.einsum("ij,ij->i", t, t))
    sizes = np.asarray(basis.soc_sizes)
    start = n0 + np.cumsum(sizes) - sizes
    rest = values[n0:]
    sq = np.add.reduceat(rest * rest, start - n0) - rest[start - n0] ** 2
    return np.concatenate([values[:n0], values[start] - np.sqrt(np.maximum(sq, 0.0))])


def normal_total(weights: np.ndarray, basis: ConeBasis) -> float:
    """Σ of the weights of the normal columns: the total normal force of the weights.

    Every normal column has normal component 1 (docs/conventions.md,
    "Generators and normalisation").
    """
    r = basis.block
    if r and not basis.n_nonneg:
        return float(weights[::r].sum())
    if r and not basis.soc_sizes:
        return float(weights.sum())
    return float(weights[basis.normal].sum())


def check_internal_force(W: np.ndarray, basis: ConeBasis, weights: np.ndarray | None,
                         sigma_min: float, rank_tol: float) -> tuple[Certificate | None, str]:
    """A closed certificate for `weights`, or None with the reason it fails.

    Passes when rank W = d_w (σ_min > rank_tol), the normal forces add up to a
    positive total, and the normalised weights x keep an interior slack above
    2‖W x‖/σ_min in every cone (the module docstring's residual argument).
    """
    if (weights is None or weights.shape != (W.shape[1],)
            or not (math.isfinite(weights @ weights) or np.isfinite(weights).all())):
        return None, "no finite weights"
    if sigma_min <= rank_tol:
        return None, f"wrench matrix rank deficient (sigma_min={sigma_min:.3g})"
    total = normal_total(weights, basis)
    if not total > 0:
        return None, "normal forces do not add up to a positive total"
    x = weights / total
    r = W @ x
    residual = math.sqrt(r @ r)
    slacks = cone_slacks(x, basis)
    slack = float(np.minimum.reduce(slacks)) if slacks.size else math.inf
    if not slack > 2.0 * residual / sigma_min:
        return None, (f"internal force not strictly inside the cones after the residual is "
                      f"absorbed (slack={slack:.3g}, residual={residual:.3g})")
    return Certificate("internal_force", x, None, residual, slack, sigma_min), ""


def check_unresisted(W: np.ndarray, basis: ConeBasis, u: np.ndarray | None, sigma_min: float,
                     tol: float) -> tuple[Certificate | None, str]:
    """A not-closed certificate for direction u, or None with the reason it fails.

    Passes when u ≠ 0 is finite and, normalised, Wᵢᵀu lies in every dual cone
    up to ``tol``.
    """
    if u is None or u.shape != (W.shape[0],) or not np.isfinite(u).all():
        return None, "no finite direction"
    norm = float(np.linalg.norm(u))
    if norm <= DIRECTION_TOL:
        return None, "direction is zero"
    u = u / norm
    slack = float(cone_slacks(W.T @ u, basis).min(initial=np.inf))
    if slack < -tol:
        return None, f"direction violates a dual cone by {-slack:.3g}"
    return Certificate("unresisted_wrench", None, u, max(0.0, -slack), slack, sigma_min), ""


def check_balance(W: np.ndarray, basis: ConeBasis, weights: np.ndarray, load: np.ndarray,
                  extra: np.ndarray | None = None) -> tuple[float, float, str]:
    """Whether weights x in the cones balance a load w: (residual, slack, reason or "").

    residual = ‖W x + extra + w‖₂ (``extra``: the actuator part E τ of a
    chain) must be at most `RESIDUAL_TOL` · (1 + ‖w‖∞), and the smallest cone
    slack of x at least −`SLACK_TOL` · (1 + ‖w‖∞). The one equilibrium check
    of `closure.equilibrium` and `closure.chain_equilibrium`.
    """
    scale = 1.0 + float(np.abs(load).max(initial=0.0))
    r = W @ weights + load
    if extra is not None:
        r = r + extra
    residual = float(np.linalg.norm(r))
    slack = float(cone_slacks(weights, basis).min(initial=0.0))
    if not (residual <= RESIDUAL_TOL * scale and slack >= -SLACK_TOL * scale):
        return residual, slack, (f"forces fail the check (residual={residual:.2e}, "
                                 f"cone slack={slack:.2e})")
    return residual, slack, ""
