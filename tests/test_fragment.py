"""Per-fragment state the model holds but does not apply (GL 1.5 §4.1, §4.2.2, §3.5.5):
defaults from §6.2's state tables, the errors of each setter, the queries, and that a draw under
any of it names it in ``Context.unmodelled`` rather than predicting pixels.  Expected values
are the spec's, never the model's output."""

from __future__ import annotations

import numpy as np
import pytest

import glfixed_ref as gl
from glfixed_ref import Context


def test_defaults() -> None:
    """§6.2's state tables: the scissor box is the window, every channel is written,
    blending is (ONE, ZERO), the alpha test ALWAYS against 0, the logic op COPY, no offset."""
    assert fragment_state(Context(12, 7)) == ([0, 0, 12, 7], [1, 1, 1, 1], gl.GL_ONE, gl.GL_ZERO, gl.GL_ALWAYS, 0.0,
                                             gl.GL_COPY, 0.0, 0.0)


def fragment_state(ctx: Context) -> tuple:
    """The scissor box, colour mask, blend source and destination, alpha function and reference,
    logic op, polygon offset factor and units, as the queries return them."""
    return (ctx.glGetIntegerv(gl.GL_SCISSOR_BOX).tolist(), ctx.glGetBooleanv(gl.GL_COLOR_WRITEMASK).tolist(),
            ctx.glGetIntegerv(gl.GL_BLEND_SRC), ctx.glGetIntegerv(gl.GL_BLEND_DST),
            ctx.glGetIntegerv(gl.GL_ALPHA_TEST_FUNC), ctx.glGetFloatv(gl.GL_ALPHA_TEST_REF),
            ctx.glGetIntegerv(gl.GL_LOGIC_OP_MODE), ctx.glGetFloatv(gl.GL_POLYGON_OFFSET_FACTOR),
            ctx.glGetFloatv(gl.GL_POLYGON_OFFSET_UNITS))


def test_setters_store_what_the_queries_return() -> None:
    ctx = Context(8, 8)
    ctx.glScissor(1, 2, 3, 4)
    ctx.glColorMask(1, 0, 1, 0)
    ctx.glBlendFunc(gl.GL_SRC_ALPHA_SATURATE, gl.GL_ONE_MINUS_CONSTANT_ALPHA)
    ctx.glAlphaFunc(gl.GL_GEQUAL, 0.25)
    ctx.glLogicOp(gl.GL_XOR)
    ctx.glPolygonOffset(1.5, -2.0)
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert fragment_state(ctx) == ([1, 2, 3, 4], [1, 0, 1, 0], gl.GL_SRC_ALPHA_SATURATE, gl.GL_ONE_MINUS_CONSTANT_ALPHA,
                                   gl.GL_GEQUAL, 0.25, gl.GL_XOR, 1.5, -2.0)


def test_the_alpha_reference_is_clamped() -> None:
    """§4.1.4: ref is clamped to [0, 1]; as an integer it maps linearly (§6.1.2), 1.0 to 2^31 - 1."""
    ctx = Context()
    ctx.glAlphaFunc(gl.GL_LESS, 1.5)
    assert ctx.glGetFloatv(gl.GL_ALPHA_TEST_REF) == 1.0
    assert ctx.glGetIntegerv(gl.GL_ALPHA_TEST_REF) == 2**31 - 1
    ctx.glAlphaFunc(gl.GL_LESS, -3.0)
    assert ctx.glGetFloatv(gl.GL_ALPHA_TEST_REF) == 0.0


@pytest.mark.parametrize("call, code", [
    (("glScissor", 0, 0, -1, 4), gl.GL_INVALID_VALUE),
    (("glScissor", 0, 0, 4, -1), gl.GL_INVALID_VALUE),
    (("glBlendFunc", gl.GL_LESS, gl.GL_ONE), gl.GL_INVALID_ENUM),
    (("glBlendFunc", gl.GL_ONE, gl.GL_SRC_ALPHA_SATURATE), gl.GL_INVALID_ENUM),   # source only (§4.1.8)
    (("glAlphaFunc", gl.GL_ONE, 0.5), gl.GL_INVALID_ENUM),
    (("glLogicOp", gl.GL_ONE), gl.GL_INVALID_ENUM),
])
def test_a_bad_call_sets_its_error_and_changes_nothing(call: tuple, code: int) -> None:
    ctx = Context(8, 8)
    pnames = (gl.GL_SCISSOR_BOX, gl.GL_BLEND_SRC, gl.GL_BLEND_DST, gl.GL_ALPHA_TEST_FUNC, gl.GL_LOGIC_OP_MODE)
    before = [ctx.glGetIntegerv(p).tolist() for p in pnames]
    getattr(ctx, call[0])(*call[1:])
    assert ctx.glGetError() == code
    assert [ctx.glGetIntegerv(p).tolist() for p in pnames] == before


def _drawn(setup: list[tuple]) -> Context:
    ctx = Context(4, 4)
    for name, *args in setup:
        getattr(ctx, name)(*args)
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    ctx.glBegin(gl.GL_TRIANGLES)
    for x, y in ((-1, -1), (1, -1), (0, 1)):
        ctx.glVertex2f(x, y)
    ctx.glEnd()
    return ctx


@pytest.mark.parametrize("setup, named", [
    ([("glColorMask", 1, 1, 0, 1)], "glColorMask"),
    ([("glEnable", gl.GL_BLEND), ("glBlendFunc", gl.GL_SRC_ALPHA, gl.GL_ONE)], "GL_BLEND"),
    ([("glEnable", gl.GL_SCISSOR_TEST), ("glScissor", 0, 0, 2, 2)], "GL_SCISSOR_TEST"),
    ([("glEnable", gl.GL_POLYGON_OFFSET_FILL), ("glPolygonOffset", 1.0, 1.0)], "GL_POLYGON_OFFSET_FILL"),
])
def test_a_draw_under_state_the_rasterizer_does_not_apply_is_not_predicted(setup: list, named: str) -> None:
    assert named in _drawn(setup).unmodelled


def test_state_that_is_set_but_not_in_effect_leaves_the_pixels_predicted() -> None:
    """A blend function, scissor box and logic op without their enables change no pixel (§4.1)."""
    ctx = _drawn([("glBlendFunc", gl.GL_SRC_ALPHA, gl.GL_ONE), ("glScissor", 0, 0, 1, 1), ("glLogicOp", gl.GL_XOR),
                  ("glColorMask", 1, 1, 1, 1)])
    assert not ctx.unmodelled
    assert np.all(ctx.glReadPixels(1, 1, 1, 1, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE) == 255)


def test_the_colour_buffer_and_scissor_groups_save_this_state() -> None:
    """§6.2's state tables: alpha test, blending, logic op and the write mask are in the
    color-buffer group, the scissor box in the scissor group, the offset in the polygon group."""
    ctx = Context(8, 8)
    ctx.glPushAttrib(gl.GL_COLOR_BUFFER_BIT | gl.GL_SCISSOR_BIT | gl.GL_POLYGON_BIT)
    ctx.glColorMask(0, 0, 0, 0)
    ctx.glBlendFunc(gl.GL_DST_COLOR, gl.GL_SRC_COLOR)
    ctx.glAlphaFunc(gl.GL_NEVER, 0.5)
    ctx.glLogicOp(gl.GL_NAND)
    ctx.glScissor(1, 1, 1, 1)
    ctx.glPolygonOffset(2.0, 3.0)
    ctx.glPopAttrib()
    assert ctx.glGetBooleanv(gl.GL_COLOR_WRITEMASK).tolist() == [1, 1, 1, 1]
    assert ctx.glGetIntegerv(gl.GL_BLEND_SRC) == gl.GL_ONE
    assert ctx.glGetIntegerv(gl.GL_ALPHA_TEST_FUNC) == gl.GL_ALWAYS
    assert ctx.glGetIntegerv(gl.GL_LOGIC_OP_MODE) == gl.GL_COPY
    assert ctx.glGetIntegerv(gl.GL_SCISSOR_BOX).tolist() == [0, 0, 8, 8]
    assert ctx.glGetFloatv(gl.GL_POLYGON_OFFSET_FACTOR) == 0.0


def test_an_enable_the_model_does_not_apply_still_answers_its_queries() -> None:
    """glIsEnabled and glGet* read an enable the rasterizer ignores as GL does (initially off)."""
    ctx = Context()
    assert ctx.glGetBooleanv(gl.GL_FOG) == 0
    ctx.glEnable(gl.GL_FOG)
    assert ctx.glGetBooleanv(gl.GL_FOG) == 1 and ctx.glIsEnabled(gl.GL_FOG)
    assert ctx.glGetIntegerv(gl.GL_SCISSOR_TEST) == 0
    assert ctx.glGetError() == gl.GL_NO_ERROR


# -- glPolygonMode (§3.5.4) and GL_AUTO_NORMAL (§5.1) ---------------------------------------------

def test_polygon_mode_is_held_queried_and_saved_by_the_polygon_group() -> None:
    """§3.5.4: each face's mode, initially GL_FILL (§6.2, Table 6.12: GL_POLYGON_MODE, front then
    back, in the polygon group); a face of GL_FRONT or GL_BACK sets that face alone."""
    ctx = Context()
    assert ctx.glGetIntegerv(gl.GL_POLYGON_MODE).tolist() == [gl.GL_FILL, gl.GL_FILL]
    ctx.glPushAttrib(gl.GL_POLYGON_BIT)
    ctx.glPolygonMode(gl.GL_BACK, gl.GL_LINE)
    assert ctx.glGetIntegerv(gl.GL_POLYGON_MODE).tolist() == [gl.GL_FILL, gl.GL_LINE]
    ctx.glPolygonMode(gl.GL_FRONT, gl.GL_POINT)
    assert ctx.glGetIntegerv(gl.GL_POLYGON_MODE).tolist() == [gl.GL_POINT, gl.GL_LINE]
    ctx.glPolygonMode(gl.GL_FRONT_AND_BACK, gl.GL_LINE)
    assert ctx.glGetIntegerv(gl.GL_POLYGON_MODE).tolist() == [gl.GL_LINE, gl.GL_LINE]
    assert ctx.glGetError() == gl.GL_NO_ERROR
    ctx.glPopAttrib()
    assert ctx.glGetIntegerv(gl.GL_POLYGON_MODE).tolist() == [gl.GL_FILL, gl.GL_FILL]


@pytest.mark.parametrize("face, mode", [(gl.GL_FRONT_AND_BACK, gl.GL_TRIANGLES), (gl.GL_LEFT, gl.GL_LINE),
                                        (gl.GL_FRONT_AND_BACK, gl.GL_POLYGON)])
def test_a_bad_polygon_mode_is_an_invalid_enum_and_changes_nothing(face: int, mode: int) -> None:
    """§3.5.4: face is FRONT, BACK or FRONT_AND_BACK, mode POINT, LINE or FILL; anything else is
    GL_INVALID_ENUM (§2.5) and the call is ignored."""
    ctx = Context()
    ctx.glPolygonMode(gl.GL_FRONT, gl.GL_LINE)
    ctx.glPolygonMode(face, mode)
    assert ctx.glGetError() == gl.GL_INVALID_ENUM
    assert ctx.glGetIntegerv(gl.GL_POLYGON_MODE).tolist() == [gl.GL_LINE, gl.GL_FILL]


def test_polygon_mode_inside_begin_end_is_an_invalid_operation() -> None:
    ctx = Context()
    ctx.glBegin(gl.GL_TRIANGLES)
    ctx.glPolygonMode(gl.GL_FRONT_AND_BACK, gl.GL_LINE)
    ctx.glEnd()
    assert ctx.glGetError() == gl.GL_INVALID_OPERATION
    assert ctx.glGetIntegerv(gl.GL_POLYGON_MODE).tolist() == [gl.GL_FILL, gl.GL_FILL]


@pytest.mark.parametrize("mode", [gl.GL_POINT, gl.GL_LINE])
def test_a_draw_in_a_polygon_mode_other_than_fill_is_not_predicted(mode: int) -> None:
    """The rasterizer fills polygons only: points or lines at a polygon's vertices or edges
    (§3.5.4) leave the draw's pixels unmodelled, with the mode as the reason."""
    ctx = _drawn([("glPolygonMode", gl.GL_BACK, mode)])
    assert ctx.unmodelled == {f"glPolygonMode {'GL_POINT' if mode == gl.GL_POINT else 'GL_LINE'}"}


def test_fill_mode_and_auto_normal_leave_the_pixels_predicted() -> None:
    """GL_FILL is the default rasterization (§3.5.4); GL_AUTO_NORMAL only makes normals for
    evaluated surfaces (§5.1: EvalMesh2 and EvalPoint2 with MAP2_VERTEX_3/4), so with neither in
    a draw the triangle fills, white with lighting off (the default colour, §2.7)."""
    ctx = _drawn([("glPolygonMode", gl.GL_FRONT_AND_BACK, gl.GL_FILL), ("glEnable", gl.GL_AUTO_NORMAL)])
    assert ctx.glIsEnabled(gl.GL_AUTO_NORMAL) and ctx.glGetError() == gl.GL_NO_ERROR
    assert not ctx.unmodelled
    assert np.all(ctx.glReadPixels(1, 1, 1, 1, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE) == 255)
