"""Every tolerance of the closure decisions and their checks, in one place.

Wrench coordinates are scaled (generators have normal component 1, torques
are divided by ρ), so these numbers are relative to O(1) quantities; loads
and task wrenches are compared relative to their own size (``1 + ‖w‖∞``).
"""

from __future__ import annotations

#: relative threshold on singular values below which W is rank deficient:
#: σ ≤ RANK_TOL · max(1, σ_max) counts as zero
RANK_TOL = 1e-9

#: λ_min(W Wᵀ) / λ_max above which the d_w × d_w Gram matrix decides full rank
#: without an SVD (σ_min > 1e-3 σ_max: its eigenvalues are then accurate to
#: ~1e-8 relative)
GRAM_SCREEN = 1e-6

#: allowed dual-cone violation of a unit unresisted-wrench direction u
#: (Wᵢᵀu ∈ Kᵢ* up to this)
CERT_TOL = 1e-6

#: a margin s may exceed the smallest interior slack of its own internal force
#: (unit normal total) by at most MARGIN_CHECK · (1 + |s|); honest backends stay
#: well below it (first-order solvers are the loosest)
MARGIN_CHECK = 1e-4

#: a force distribution balances a load w when ‖W x + w‖ ≤ RESIDUAL_TOL · (1 + ‖w‖∞)
RESIDUAL_TOL = 1e-6

#: and lies in the cones when every cone slack ≥ −SLACK_TOL · (1 + ‖w‖∞)
SLACK_TOL = 1e-7

#: a unit direction shorter than this is no direction
DIRECTION_TOL = 1e-12

#: a hull metric at or below this (scaled wrench coordinates) is "origin on the
#: boundary": the grasp is not closed and the metric is 0
ZERO_TOL = 1e-10

#: relative thickness σ_min/σ_max below which a point set counts as flat: its
#: hull lies in a slab of half-width σ_min, so its inradius is below that
FLAT_TOL = 1e-10

#: a default reference scale ρ at or below this (every contact at the reference point)
#: falls back to 1; 0, so that the answers do not depend on the units of the points
MIN_SCALE = 0.0

#: a given torque scale ρ must lie within this factor of the contacts' largest distance
#: from the reference point: beyond it the torque rows (p − c) × f / ρ of W are so much
#: larger or smaller than the force rows that the rank test decides on rounding errors
MAX_LEVER = 1e6

#: the largest friction coefficient a contact may have: beyond it the edges n ± μt are, to
#: double precision, the tangent alone (their normal part 1 falls below the relative
#: precision of the rank test and of the solvers), and the answers would be noise
MAX_FRICTION = 1e6

#: memory budget: the most edges a polyhedral cone may have (the LPs, hulls and batches
#: allocate k·m columns of d_w numbers; m = 10**6 aborted the process before)
MAX_CONE_EDGES = 4096

#: memory budget: the most boundary samples one `sample_boundary` call may draw (given as
#: n, or estimated from a spacing and the shape's size)
MAX_SAMPLES = 10_000_000

__all__ = ["RANK_TOL", "GRAM_SCREEN", "CERT_TOL", "MARGIN_CHECK", "RESIDUAL_TOL", "SLACK_TOL",
           "DIRECTION_TOL", "ZERO_TOL", "FLAT_TOL", "MIN_SCALE", "MAX_FRICTION", "MAX_CONE_EDGES",
           "MAX_SAMPLES", "MAX_LEVER"]
