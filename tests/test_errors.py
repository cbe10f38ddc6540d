"""Tests of closure.errors: one base class for the toolkit's own refusals."""

import dataclasses

import numpy as np
import pytest

import closure
from closure import errors, metrics, shapes, synthesize
from closure.errors import CertificateError, ClosureError, MetricError, SynthesisError


@pytest.mark.parametrize("cls", [CertificateError, MetricError, SynthesisError])
def test_every_toolkit_error_is_a_closure_error_and_a_runtime_error(cls):
    # ClosureError derives from RuntimeError so `except RuntimeError` keeps working
    assert issubclass(cls, ClosureError) and issubclass(cls, RuntimeError)
    assert not issubclass(cls, ValueError)


def test_the_errors_are_exported_where_users_look():
    assert closure.ClosureError is errors.ClosureError
    assert closure.CertificateError is CertificateError
    assert metrics.MetricError is MetricError
    from closure.analysis import CertificateError as from_analysis

    assert from_analysis is CertificateError


def test_a_synthesis_whose_fingers_fail_the_re_check_is_a_synthesis_error(monkeypatch):
    # a greedy step that picks 3 frictionless fingers (fewer than the d_w + 1 = 4 any planar
    # frictionless closure grasp needs) and a re-check that says so: the chosen fingers do
    # not close the object, which synthesis must refuse rather than return
    from closure import synthesis

    cands = shapes.polygon([[0, 0], [2, 0], [2, 1], [0, 1]]).sample_boundary(n=40)
    real = synthesis.BodyCandidates.closure

    def lying(self, indices, tol):
        res = real(self, indices, tol)
        if indices is not None and len(indices) < len(self.candidates):
            return dataclasses.replace(res, closed=False)
        return res

    monkeypatch.setattr(synthesis, "_greedy", lambda system, tol: (np.arange(3), 1, 0))
    monkeypatch.setattr(synthesis.BodyCandidates, "closure", lying)
    with pytest.raises(SynthesisError, match="do not close"):
        synthesize(cands, method="greedy")
