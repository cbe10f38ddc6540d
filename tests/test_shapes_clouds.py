"""Tests of closure.shapes.clouds: the deprecated module that re-exports
closure.shapes.cloud and closure.shapes.meshes (tested in test_shapes_cloud.py
and test_shapes_meshes.py).
"""

import importlib
import subprocess
import sys

import pytest

from closure import shapes


def test_clouds_is_a_deprecated_shim(monkeypatch):
    monkeypatch.delitem(sys.modules, "closure.shapes.clouds", raising=False)
    with pytest.warns(DeprecationWarning, match="closure.shapes.clouds is deprecated"):
        clouds = importlib.import_module("closure.shapes.clouds")
    assert clouds.PointCloud is shapes.PointCloud and clouds.point_cloud is shapes.point_cloud
    assert clouds.Mesh is shapes.Mesh and clouds.mesh is shapes.mesh
    assert sorted(clouds.__all__) == ["Mesh", "PointCloud", "mesh", "point_cloud"]


def test_the_package_does_not_import_the_shim():
    code = ("import sys, closure, closure.shapes, closure.shapes.distance; "
            "print('closure.shapes.clouds' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.strip() == "False", done.stderr
