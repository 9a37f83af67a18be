"""``Context(bounds=False)`` predicts what ``Context(bounds=True)`` predicts: the same pixels and
the same feedback, without the bounds (a tool that wants the image alone does not pay for them).
Checked on every fortieth catalogue case, each profile's prediction, in both precisions."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
import pytest

import glfixed_ref as gl
from conformance.catalogue import all_cases
from conformance.replay import run_scene
from conformance.scene import decode


class _Executor:
    """replay's Executor over a fresh Context(bounds=...) per pass: the prediction only."""

    def __init__(self, bounds: bool, precision: str, rasterizer: str) -> None:
        self.options = {"bounds": bounds, "precision": precision, "rasterizer": rasterizer}
        self.ctx = gl.Context(1, 1, **self.options)  # type: ignore[arg-type]
        self.info: dict[str, str] = {}

    def reset(self, width: int, height: int) -> None:
        self.ctx = gl.Context(width, height, **self.options)  # type: ignore[arg-type]

    def call(self, name: str, args: Sequence[Any]) -> Any:
        return getattr(self.ctx, name)(*args)

    def get_error(self) -> int:
        return int(self.ctx.glGetError())

    def begin_feedback(self, size: int) -> None:
        self.buffer = self.ctx.glFeedbackBuffer(size, gl.GL_3D_COLOR)
        self.ctx.glRenderMode(gl.GL_FEEDBACK)

    def end_feedback(self) -> tuple[int, np.ndarray]:
        return int(self.ctx.glRenderMode(gl.GL_RENDER)), self.buffer.astype(np.float64)

    def read_pixels(self) -> np.ndarray:
        return self.ctx.glReadPixels(0, 0, self.ctx.width, self.ctx.height, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE)


CASES = all_cases()[::40]


@pytest.mark.parametrize("precision, rasterizer", [("float64", "llvmpipe"), ("float32", "softpipe")])
def test_the_prediction_does_not_depend_on_the_bounds(precision: str, rasterizer: str) -> None:
    differ = []
    for case in CASES:
        scene = decode(case.scene, case.id)
        with_bounds, without = (run_scene(_Executor(bounds, precision, rasterizer), scene) for bounds in (True, False))
        same_pixels = (with_bounds.pixels is None) == (without.pixels is None) and (
            with_bounds.pixels is None or np.array_equal(with_bounds.pixels, without.pixels))
        same_feedback = [(i.kind, i.vertices.tobytes()) for i in with_bounds.feedback or []] == \
            [(i.kind, i.vertices.tobytes()) for i in without.feedback or []]
        if not (same_pixels and same_feedback and with_bounds.errors == without.errors):
            differ.append(case.id)
    assert len(CASES) > 30 and differ == []


def test_a_context_without_bounds_says_so() -> None:
    ctx = gl.Context(4, 4, bounds=False)
    with pytest.raises(ValueError, match="bounds=True"):
        ctx.pixel_bounds(0, 0, 4, 4)
