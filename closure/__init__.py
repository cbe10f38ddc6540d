"""Grasp and fixture closure as convex programs.

>>> import numpy as np
>>> from closure import ContactSet, force_closure
>>> square = ContactSet([[-1, 0], [1, 0]], [[1, 0], [-1, 0]], friction=0.5)
>>> force_closure(square).closed
True
"""

from . import batch, metrics, shapes  # noqa: F401  (closure.shapes etc. after `import closure`)
from .analysis import equilibrium, force_closure, form_closure
from .certificates import Certificate
from .chains import Chain, chain_equilibrium, chain_force_closure, chain_synthesize
from .contacts import ContactSet, concatenate
from .errors import CertificateError, ClosureError, MetricError, SynthesisError
from .results import ClosureResult, EquilibriumResult
from .synthesis import Existence, Synthesis, exists_closure, prune_redundant, synthesize
from .wrenches import WrenchMatrix, wrench_matrix

__all__ = [
    "ContactSet", "concatenate", "wrench_matrix", "WrenchMatrix",
    "force_closure", "form_closure", "equilibrium",
    "ClosureResult", "EquilibriumResult", "Certificate",
    "ClosureError", "CertificateError", "MetricError", "SynthesisError",
    "exists_closure", "synthesize", "prune_redundant", "Existence", "Synthesis",
    "Chain", "chain_force_closure", "chain_equilibrium", "chain_synthesize",
]
