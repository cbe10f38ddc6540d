"""Tests of closure.examples: the textbook grasps of `closure demo`."""

import numpy as np
import pytest

from closure import examples, force_closure


def test_disc_normals_are_never_closed_and_the_old_name_is_deprecated():
    # frictionless normals through the centre produce no torque about it: not closed
    cs = examples.disc_normals(6, radius=2.0)
    assert np.allclose(np.linalg.norm(cs.points, axis=1), 2.0)
    assert np.allclose(cs.normals, -cs.points / 2.0)
    assert not force_closure(cs).closed
    with pytest.warns(DeprecationWarning, match="disc_normals"):
        old = examples.disc(6, radius=2.0)
    assert np.array_equal(old.points, cs.points)


@pytest.mark.parametrize("name, grasp, cone", examples.catalog())
def test_catalog_entries_close_as_their_names_say(name, grasp, cone):
    # the docstrings derive each answer: misplaced, μ = 0, disc, 3 on a triangle (3 < d_w + 1),
    # 6 on a cube and 2 hard fingers on a box are the open ones
    open_ones = ("mu=0,", "misplaced", "disc", "triangle", "cube, 6", "box, 2 hard")
    expected = not any(word in name + "," for word in open_ones)
    assert force_closure(grasp, cone=cone).closed is expected
