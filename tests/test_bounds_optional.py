"""``Context(bounds=False)`` predicts what ``Context(bounds=True)`` predicts: the same pixels and
the same feedback, without the bounds (a tool that wants the image alone does not pay for them).
Checked on every fortieth catalogue case, each profile's prediction, in two precisions."""

from __future__ import annotations

import numpy as np
import pytest

import glfixed_ref as gl
from conformance.catalogue import all_cases
from conformance.model import run_model
from conformance.scene import decode

CASES = all_cases()[::40]


@pytest.mark.parametrize("precision, rasterizer", [("float64", "llvmpipe"), ("float32", "softpipe")])
def test_the_prediction_does_not_depend_on_the_bounds(precision: str, rasterizer: str) -> None:
    differ = []
    for case in CASES:
        scene = decode(case.scene, case.id)
        with_bounds, without = (run_model(scene, precision=precision, rasterizer=rasterizer, bounds=bounds).observation
                                for bounds in (True, False))
        same_pixels = (with_bounds.pixels is None) == (without.pixels is None) and (
            with_bounds.pixels is None or np.array_equal(with_bounds.pixels, without.pixels))
        same_feedback = [(i.kind, i.vertices.tobytes()) for i in with_bounds.feedback or []] == \
            [(i.kind, i.vertices.tobytes()) for i in without.feedback or []]
        if not (same_pixels and same_feedback and with_bounds.errors == without.errors
                and with_bounds.queries == without.queries):
            differ.append(case.id)
    assert len(CASES) > 30 and differ == []


def test_a_context_without_bounds_says_so() -> None:
    ctx = gl.Context(4, 4, bounds=False)
    with pytest.raises(ValueError, match="bounds=True"):
        ctx.pixel_bounds(0, 0, 4, 4)
