"""benchmarks.harness.families: seeded instances of the declared class and question."""

import numpy as np
import pytest

from benchmarks.harness.families import FAMILIES, QUESTIONS
from solvers.conic import same_pattern


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_instances_are_seeded_named_and_of_their_class(name):
    family = FAMILIES[name]
    size = family.quick_sizes[0]
    first = list(family.instances(quick=True, sizes=[size]))
    again = list(family.instances(quick=True, sizes=[size]))
    assert [i.name for i in first] == [f"{name}/{size}/0", f"{name}/{size}/1"]
    assert family.question in QUESTIONS
    for a, b in zip(first, again):
        assert a.program.kind.value == family.kind
        np.testing.assert_array_equal(a.program.A.data, b.program.A.data)
        np.testing.assert_array_equal(a.program.A.indices, b.program.A.indices)
        np.testing.assert_array_equal(a.program.b, b.program.b)
    # the seeds of one size differ in their numbers but share the pattern (the re-solve data)
    a, b = first
    assert not np.array_equal(a.program.A.data, b.program.A.data) or \
        not np.array_equal(a.program.b, b.program.b)
    same_pattern(a.program.A, b.program.A, "A")
    if a.program.P is not None:
        same_pattern(a.program.P, b.program.P, "P")


def test_sizes_grow_from_tiny_to_large():
    for family in FAMILIES.values():
        assert list(family.sizes) == sorted(family.sizes)
        assert set(family.quick_sizes) <= set(family.sizes)
    assert FAMILIES["existence_planar"].sizes[0] == 1000
    assert FAMILIES["existence_planar"].sizes[-1] == 50000
    assert FAMILIES["chain_closure"].sizes[0] == 2 and FAMILIES["chain_closure"].sizes[-1] == 10
