"""Every convex program the toolkit poses, one module per question.

=====================  ==============================================================
module                 programs
=====================  ==============================================================
`.margin`              force-closure margin program, separating-direction program
`.equilibrium`         contact forces (and actuator torques) balancing a load
`.metric`              gauge of the Q1 grasp wrench space, and its polar program
`.synthesis`           support LPs, reweighted sparse LP, the minimum-finger MILP
`.chain`               the chain versions of the margin and equilibrium programs
=====================  ==============================================================

Each builder takes the wrench matrix W (d_w, N) of a `closure.cones.ConeBasis`
and returns a `solvers.ConicProgram`, its formula in the docstring. The API's
questions (`closure.force_closure`, `closure.equilibrium`, ...) call these;
`closure.export` gives the program of a question about a `ContactSet`.
"""

from .chain import actuator_columns, chain_equilibrium_program, chain_margin_program
from .common import cone_list, dense_pattern
from .equilibrium import OBJECTIVES, equilibrium_program, sum_squares_hessian
from .margin import margin_program, margin_structure, margin_values, separating_program
from .metric import (
                     block_tails,
                     gauge_program,
                     polar_program,
                     polar_structure,
                     polar_values,
                     polar_weights,
)
from .synthesis import (
                     milp_program,
                     simplex_vertices,
                     sparse_program,
                     support_program,
                     vertex_blocks,
)

__all__ = ["cone_list", "dense_pattern",
           "margin_program", "margin_structure", "margin_values", "separating_program",
           "equilibrium_program", "sum_squares_hessian", "OBJECTIVES",
           "gauge_program", "polar_program", "polar_values", "polar_structure", "block_tails",
           "polar_weights",
           "simplex_vertices", "support_program", "vertex_blocks", "sparse_program",
           "milp_program",
           "chain_margin_program", "chain_equilibrium_program", "actuator_columns"]
