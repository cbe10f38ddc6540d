"""closure.export: the exported programs are the ones the API solves."""

import numpy as np
import pytest

import solvers
from closure import (
    Chain,
    ContactSet,
    chain_force_closure,
    equilibrium,
    force_closure,
    shapes,
    synthesize,
)
from closure.export import (
    chain_closure_program,
    chain_synthesis_program,
    equilibrium_program_for,
    force_closure_program,
    synthesis_program,
)


def rectangle_chain(n, w=2.0, h=1.0):
    bodies = [shapes.polygon([[k * w, 0], [(k + 1) * w, 0], [(k + 1) * w, h], [k * w, h]])
              for k in range(n)]
    return Chain([[(k + 1) * w, h / 2] for k in range(n - 1)], bodies)


def random_grasp(seed, k=4):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(k, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return ContactSet(p, -p + 0.2 * rng.normal(size=(k, 3)), friction=0.5)


@pytest.mark.parametrize("cone", ["exact", 8])
@pytest.mark.parametrize("seed", range(4))
def test_force_closure_program_optimum_is_the_margin(cone, seed):
    contacts = random_grasp(seed)
    program = force_closure_program(contacts, cone)
    assert program.kind.value == ("SOCP" if cone == "exact" else "LP")
    sol = solvers.solve(program, "clarabel")
    result = force_closure(contacts, cone=cone)
    if sol.status.is_optimal:
        # the program is min −s; the API reports s*
        assert -sol.objective == pytest.approx(result.margin, abs=1e-6)
        assert (-sol.objective > 1e-7) == result.closed
    else:
        assert not result.closed


def test_equilibrium_program_is_feasible_exactly_when_the_api_finds_forces():
    for seed in range(6):
        contacts = random_grasp(seed)
        wrench = np.random.default_rng(100 + seed).normal(size=6)
        program = equilibrium_program_for(contacts, wrench, 8, "max_normal")
        sol = solvers.solve(program, "clarabel")
        res = equilibrium(contacts, wrench, cone=8, objective="max_normal")
        assert sol.status.is_optimal == res.feasible
        if res.feasible:
            assert sol.objective == pytest.approx(res.max_normal, rel=1e-5, abs=1e-7)


def test_equilibrium_program_names_a_bad_wrench():
    with pytest.raises(ValueError, match="wrench"):
        equilibrium_program_for(random_grasp(0), [1.0, 2.0])


def test_synthesis_program_optimum_is_the_fewest_fingers():
    # frictionless fingers in the plane: at least d_w + 1 = 4 (Mason); a square with
    # samples on every edge has a 4-finger closure grasp
    candidates = shapes.box([2.0, 2.0]).sample_boundary(n=24)
    sol = solvers.solve(synthesis_program(candidates), "highs")
    assert round(sol.objective) == 4 == len(synthesize(candidates, method="milp"))


def test_chain_programs():
    chain = rectangle_chain(2)
    candidates, body = chain.sample_boundary(n=12)
    sol = solvers.solve(chain_closure_program(chain, candidates, body), "clarabel")
    result = chain_force_closure(chain, candidates, body)
    assert -sol.objective == pytest.approx(result.margin, abs=1e-6) and result.closed
    milp = solvers.solve(chain_synthesis_program(chain, candidates, body), "highs")
    assert round(milp.objective) == 5          # n + 3 frictionless contacts for n = 2
    with pytest.raises(ValueError, match="chain"):
        chain_closure_program("not a chain", candidates, body)
