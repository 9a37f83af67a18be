"""The model's vertex pipeline against the GL 1.5 specification: feedback (§5.3), clipping (§2.12,
§2.14.8), the viewport and depth range (§2.11.1), matrices and their stacks (§2.11.2), flat
shading (§2.14.7), culling (§3.5.1), vertex arrays (§2.8) and the float32 precision tier.

Expected values are worked by hand in each test; primitives are parsed from the feedback buffer
exactly as an application would.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from fractions import Fraction

import numpy as np
import pytest

import glfixed_ref as gl
from glfixed_ref import Context
from glfixed_ref.assembly import area_error
from glfixed_ref.raster import FACING

#: Values per vertex of each feedback type (§5.3 Table 5.2): coordinates, colour k = 4, texture 4.
VERTEX_SIZE = {gl.GL_2D: 2, gl.GL_3D: 3, gl.GL_3D_COLOR: 7, gl.GL_3D_COLOR_TEXTURE: 11,
               gl.GL_4D_COLOR_TEXTURE: 12}


def feedback(ctx: Context, draw: Callable[[Context], None], kind: int = gl.GL_3D_COLOR,
             size: int = 4096) -> list[tuple[int, np.ndarray]]:
    """Run ``draw`` in feedback mode; return [(token, vertices (n, VERTEX_SIZE[kind]))]."""
    buf = ctx.glFeedbackBuffer(size, kind)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    draw(ctx)
    count = ctx.glRenderMode(gl.GL_RENDER)
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert count >= 0, "feedback buffer overflowed"
    values = buf[:count].astype(np.float64)
    per = VERTEX_SIZE[kind]
    out, i = [], 0
    while i < len(values):
        token = int(values[i])
        if token == gl.GL_PASS_THROUGH_TOKEN:
            out.append((token, values[i + 1:i + 2]))
            i += 2
            continue
        n = {gl.GL_POINT_TOKEN: 1, gl.GL_LINE_TOKEN: 2, gl.GL_LINE_RESET_TOKEN: 2}.get(token)
        start = i + 1
        if token == gl.GL_POLYGON_TOKEN:
            n, start = int(values[i + 1]), i + 2
        assert n is not None, f"unexpected token {token} at {i}"
        out.append((token, values[start:start + n * per].reshape(n, per)))
        i = start + n * per
    return out


def immediate(mode: int, vertices: Sequence[Sequence[float]], colors: Sequence[Sequence[float]] | None = None,
              normals: Sequence[Sequence[float]] | None = None) -> Callable[[Context], None]:
    """A draw function: glBegin(mode), per vertex its colour, normal and position, glEnd."""
    def draw(ctx: Context) -> None:
        ctx.glBegin(mode)
        for k, v in enumerate(vertices):
            if colors is not None:
                ctx.glColor4f(*colors[k])
            if normals is not None:
                ctx.glNormal3f(*normals[k])
            ctx.glVertex4f(*v) if len(v) == 4 else ctx.glVertex3f(*v)
        ctx.glEnd()
    return draw


def f32(values: object) -> object:
    return pytest.approx(np.asarray(values, dtype=np.float64), rel=1e-6, abs=1e-6)


# -- feedback layout (§5.3) -------------------------------------------------------------------

@pytest.mark.parametrize("kind, expected", [
    # One point at the origin, viewport 8x8, depth range [0, 1]: window (4, 4, .5).  Colour is the
    # current colour (.25, .5, .75, 1) (unlit); texture coordinates the default (0, 0, 0, 1).
    (gl.GL_2D, [4, 4]),
    (gl.GL_3D, [4, 4, 0.5]),
    (gl.GL_3D_COLOR, [4, 4, 0.5, 0.25, 0.5, 0.75, 1]),
    (gl.GL_3D_COLOR_TEXTURE, [4, 4, 0.5, 0.25, 0.5, 0.75, 1, 0, 0, 0, 1]),
    # "Feedback vertex coordinates are in window coordinates, except w, which is in clip
    # coordinates" (glFeedbackBuffer reference page): glVertex4f(0, 0, 0, 2) gives clip w 2.
    (gl.GL_4D_COLOR_TEXTURE, [4, 4, 0.5, 2, 0.25, 0.5, 0.75, 1, 0, 0, 0, 1]),
])
def test_feedback_vertex_layout(kind: int, expected: list) -> None:
    ctx = Context(8, 8)
    buf = ctx.glFeedbackBuffer(64, kind)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    ctx.glColor4f(0.25, 0.5, 0.75, 1.0)
    immediate(gl.GL_POINTS, [(0, 0, 0, 2)])(ctx)
    assert ctx.glRenderMode(gl.GL_RENDER) == 1 + len(expected)
    assert buf[0] == gl.GL_POINT_TOKEN
    assert buf[1:1 + len(expected)] == f32(expected)


@pytest.mark.parametrize("size, returned", [(8, 8), (7, -1), (3, -1), (0, -1)])
def test_feedback_overflow(size: int, returned: int) -> None:
    """A GL_3D_COLOR point needs 8 values; with less room glRenderMode returns a negative value
    and the buffer is filled as far as it goes (glFeedbackBuffer reference page, §5.3)."""
    ctx = Context(8, 8)
    buf = ctx.glFeedbackBuffer(size, gl.GL_3D_COLOR)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    immediate(gl.GL_POINTS, [(0, 0, 0)])(ctx)
    assert ctx.glRenderMode(gl.GL_RENDER) == returned
    full = [gl.GL_POINT_TOKEN, 4, 4, 0.5, 1, 1, 1, 1]
    assert buf[:size] == f32(full[:size])


@pytest.mark.parametrize("mode, size", [(gl.GL_POINTS, 20), (gl.GL_LINE_LOOP, 16), (gl.GL_LINE_LOOP, 30),
                                        (gl.GL_TRIANGLE_STRIP, 25), (gl.GL_TRIANGLE_STRIP, 23)])
def test_feedback_overflow_cuts_a_draw_where_the_buffer_ends(mode: int, size: int) -> None:
    """A draw whose primitives are written together stops where the buffer ends, in the middle
    of a primitive, as writing them one at a time would (§5.3): the buffer holds the first
    ``size`` values that a large enough buffer receives, and glRenderMode returns -1."""
    vertices = [(-0.5, -0.5, 0), (0.5, -0.5, 0), (-0.5, 0.5, 0), (0.5, 0.5, 0)]
    full = Context(8, 8)
    whole = full.glFeedbackBuffer(256, gl.GL_3D_COLOR)
    full.glRenderMode(gl.GL_FEEDBACK)
    immediate(mode, vertices)(full)
    assert size < full.glRenderMode(gl.GL_RENDER)
    ctx = Context(8, 8)
    buf = ctx.glFeedbackBuffer(size, gl.GL_3D_COLOR)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    immediate(mode, vertices)(ctx)
    assert ctx.glRenderMode(gl.GL_RENDER) == -1
    assert np.array_equal(buf, whole[:size])


def test_feedback_count_resets_on_reentry() -> None:
    ctx = Context(8, 8)
    ctx.glFeedbackBuffer(64, gl.GL_2D)
    for _ in range(2):
        ctx.glRenderMode(gl.GL_FEEDBACK)
        immediate(gl.GL_POINTS, [(0, 0, 0), (0.5, 0.5, 0)])(ctx)
        assert ctx.glRenderMode(gl.GL_RENDER) == 6
    assert ctx.glRenderMode(gl.GL_RENDER) == 0      # from GL_RENDER: returns 0


def test_pass_through() -> None:
    def draw(ctx: Context) -> None:
        immediate(gl.GL_POINTS, [(0, 0, 0)])(ctx)
        ctx.glPassThrough(7.5)
        immediate(gl.GL_POINTS, [(0.5, 0, 0)])(ctx)
    prims = feedback(Context(8, 8), draw, gl.GL_2D)
    assert [t for t, _ in prims] == [gl.GL_POINT_TOKEN, gl.GL_PASS_THROUGH_TOKEN, gl.GL_POINT_TOKEN]
    assert prims[1][1] == f32([7.5])
    assert prims[2][1] == f32([[6, 4]])


def test_pass_through_outside_feedback_is_ignored() -> None:
    ctx = Context(8, 8)
    ctx.glPassThrough(1.0)
    assert ctx.glGetError() == gl.GL_NO_ERROR


@pytest.mark.parametrize("mode, count, tokens", [
    (gl.GL_POINTS, 3, [gl.GL_POINT_TOKEN] * 3),
    # The line stipple is reset before each independent segment (§3.4.2), so every GL_LINES
    # segment is a LINE_RESET_TOKEN; a strip or loop resets only at its first segment.
    (gl.GL_LINES, 4, [gl.GL_LINE_RESET_TOKEN] * 2),
    (gl.GL_LINES, 5, [gl.GL_LINE_RESET_TOKEN] * 2),      # the odd vertex is dropped
    (gl.GL_LINE_STRIP, 4, [gl.GL_LINE_RESET_TOKEN, gl.GL_LINE_TOKEN, gl.GL_LINE_TOKEN]),
    (gl.GL_LINE_LOOP, 3, [gl.GL_LINE_RESET_TOKEN, gl.GL_LINE_TOKEN, gl.GL_LINE_TOKEN]),
    (gl.GL_LINE_STRIP, 1, []),
])
def test_point_and_line_tokens(mode: int, count: int, tokens: list) -> None:
    vertices = [(0.5 * math.cos(k), 0.5 * math.sin(k), 0) for k in range(count)]
    prims = feedback(Context(8, 8), immediate(mode, vertices), gl.GL_2D)
    assert [t for t, _ in prims] == tokens
    window = [(4 + 4 * x, 4 + 4 * y) for x, y, _ in vertices]
    if mode == gl.GL_LINE_LOOP:      # segments (v0 v1), (v1 v2), and the closing (v2 v0)
        assert prims[2][1] == f32([window[2], window[0]])


# -- clipping (§2.12, §2.14.8) ----------------------------------------------------------------

def _same_polygon(got: np.ndarray, expected: np.ndarray) -> bool:
    """Equal as polygons: the same vertices in the same cyclic order, from any starting vertex
    (the spec does not say which vertex a clipped polygon starts at)."""
    if got.shape != expected.shape:
        return False
    return any(np.allclose(np.roll(got, -k, axis=0), expected, rtol=1e-6, atol=1e-6) for k in range(len(got)))


R, G, B = (1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1)


@pytest.mark.parametrize("vertices, expected", [
    # Crossing x = 1 only.  v0 = (-.5, -.5) R, v1 = (1.5, -.5) G, v2 = (-.5, .5) B.
    # Edge v0 v1: x = -.5 + 2t = 1 at t = .75: (1, -.5), colour .25 R + .75 G.
    # Edge v1 v2: x = 1.5 - 2t = 1 at t = .25: (1, -.25), colour .75 G + .25 B.
    ([(-0.5, -0.5, 0), (1.5, -0.5, 0), (-0.5, 0.5, 0)],
     [((-0.5, -0.5), R), ((1, -0.5), (0.25, 0.75, 0, 1)), ((1, -0.25), (0, 0.75, 0.25, 1)),
      ((-0.5, 0.5), B)]),
    # Crossing x = 1 and y = 1.  v2 = (-.5, 1.5) B.  After x = 1: v0, A = (1, -.5) (.25 R + .75 G),
    # B' = (1, 0) (t = .25 on v1 v2: .75 G + .25 B), v2.  Then y = 1: edge B' v2, y = 1.5 t' = 1 at
    # t' = 2/3: (0, 1), colour .75 G + .25 B + 2/3 (B - that) = .25 G + .75 B; edge v2 v0,
    # y = 1.5 - 2t = 1 at t = .25: (-.5, 1), colour .75 B + .25 R.
    ([(-0.5, -0.5, 0), (1.5, -0.5, 0), (-0.5, 1.5, 0)],
     [((-0.5, -0.5), R), ((1, -0.5), (0.25, 0.75, 0, 1)), ((1, 0), (0, 0.75, 0.25, 1)),
      ((0, 1), (0, 0.25, 0.75, 1)), ((-0.5, 1), (0.25, 0, 0.75, 1))]),
])
def test_clipped_triangle(vertices: list, expected: list) -> None:
    prims = feedback(Context(8, 8), immediate(gl.GL_TRIANGLES, vertices, colors=[R, G, B]))
    assert [t for t, _ in prims] == [gl.GL_POLYGON_TOKEN]
    got = prims[0][1]
    # window x = 4 (x + 1), y = 4 (y + 1), z = .5; then the colour
    want = np.array([[4 * (x + 1), 4 * (y + 1), 0.5, *c] for (x, y), c in expected])
    assert _same_polygon(got, want), got


def test_clipped_line_interpolates_colour() -> None:
    # (-.5, 0) R to (1.5, 0) G: x = 1 at t = .75, colour .25 R + .75 G.
    prims = feedback(Context(8, 8), immediate(gl.GL_LINES, [(-0.5, 0, 0), (1.5, 0, 0)], colors=[R, G]))
    assert prims[0][1] == f32([[2, 4, 0.5, *R], [8, 4, 0.5, 0.25, 0.75, 0, 1]])


@pytest.mark.parametrize("mode, vertices", [
    (gl.GL_POINTS, [(1.5, 0, 0)]),
    (gl.GL_LINES, [(1.5, 0, 0), (1.5, 1, 0)]),
    (gl.GL_TRIANGLES, [(1.5, 0, 0), (2, 0, 0), (2, 1, 0)]),
    (gl.GL_POINTS, [(0, 0, -1.5)]),            # behind the near plane (z < -w)
])
def test_outside_the_volume_gives_nothing(mode: int, vertices: list) -> None:
    assert feedback(Context(8, 8), immediate(mode, vertices)) == []


# -- window coordinates (§2.11.1) -------------------------------------------------------------

def test_viewport_and_depth_range() -> None:
    """x_w = (p_x/2) x_d + o_x with o_x = x + w/2; likewise y; z_w = ((f - n)/2) z_d + (n + f)/2.
    Viewport (2, 4, 16, 8), depth range (.25, .75), vertex (.5, -.5, .5):
    x_w = 8 * .5 + 10 = 14, y_w = 4 * -.5 + 8 = 6, z_w = .25 * .5 + .5 = .625."""
    ctx = Context(32, 32)
    ctx.glViewport(2, 4, 16, 8)
    ctx.glDepthRange(0.25, 0.75)
    prims = feedback(ctx, immediate(gl.GL_POINTS, [(0.5, -0.5, 0.5)]), gl.GL_3D)
    assert prims[0][1] == f32([[14, 6, 0.625]])


def test_perspective_division() -> None:
    """glVertex4f(1, 1, 1, 2): normalised device coordinates (.5, .5, .5); viewport 8x8:
    (4 * 1.5, 4 * 1.5, .75)."""
    prims = feedback(Context(8, 8), immediate(gl.GL_POINTS, [(1, 1, 1, 2)]), gl.GL_3D)
    assert prims[0][1] == f32([[6, 6, 0.75]])


# -- matrices (§2.11.2) -----------------------------------------------------------------------

def column_major(rows: list[list[float]]) -> np.ndarray:
    return np.array(rows, dtype=np.float64).T.reshape(16)


@pytest.mark.parametrize("call, expected_rows", [
    # glOrtho(l, r, b, t, n, f) = [[2/(r-l), 0, 0, -(r+l)/(r-l)], [0, 2/(t-b), 0, -(t+b)/(t-b)],
    #                              [0, 0, -2/(f-n), -(f+n)/(f-n)], [0, 0, 0, 1]]
    (("glOrtho", -1, 3, -2, 2, 1, 5),
     [[0.5, 0, 0, -0.5], [0, 0.5, 0, 0], [0, 0, -0.5, -1.5], [0, 0, 0, 1]]),
    # glFrustum = [[2n/(r-l), 0, (r+l)/(r-l), 0], [0, 2n/(t-b), (t+b)/(t-b), 0],
    #              [0, 0, -(f+n)/(f-n), -2fn/(f-n)], [0, 0, -1, 0]]
    (("glFrustum", -1, 1, -1, 1, 1, 3),
     [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -2, -3], [0, 0, -1, 0]]),
    (("glFrustum", 0, 2, -1, 3, 2, 6),            # 4/2, 4/4, 2/2, 2/4, -8/4, -24/4
     [[2, 0, 1, 0], [0, 1, 0.5, 0], [0, 0, -2, -6], [0, 0, -1, 0]]),
    (("glRotated", 90, 0, 0, 1),                  # x -> y, y -> -x
     [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
    (("glRotated", 120, 1, 1, 1),                 # about the diagonal: x -> y -> z -> x
     [[0, 0, 1, 0], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 1]]),
    (("glRotated", 90, 0, 0, -3),                 # the axis is normalised: x -> -y
     [[0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
    (("glTranslated", 1, 2, 3),
     [[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]),
    (("glScaled", 2, 3, 4),
     [[2, 0, 0, 0], [0, 3, 0, 0], [0, 0, 4, 0], [0, 0, 0, 1]]),
])
@pytest.mark.parametrize("mode, query", [(gl.GL_MODELVIEW, gl.GL_MODELVIEW_MATRIX),
                                         (gl.GL_PROJECTION, gl.GL_PROJECTION_MATRIX)])
def test_matrix(call: tuple, expected_rows: list, mode: int, query: int) -> None:
    ctx = Context()
    ctx.glMatrixMode(mode)
    getattr(ctx, call[0])(*call[1:])
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert ctx.glGetDoublev(query).T == pytest.approx(np.array(expected_rows, dtype=float), abs=1e-15)   # rows: GL's columns


def test_matrices_multiply_on_the_right() -> None:
    """Each command multiplies the current matrix on the right (§2.11.2): T then S gives T S, so
    a vertex is scaled first: (1, 1, 0) scaled by .5 then moved by (.25, 0, 0) is (.75, .5, 0),
    window (4 * 1.75, 4 * 1.5) in an 8x8 viewport."""
    ctx = Context()
    ctx.glTranslated(0.25, 0, 0)
    ctx.glScaled(2, 2, 2)
    rows = [[2, 0, 0, 0.25], [0, 2, 0, 0], [0, 0, 2, 0], [0, 0, 0, 1]]
    assert ctx.glGetDoublev(gl.GL_MODELVIEW_MATRIX).T == pytest.approx(np.array(rows, dtype=float))
    ctx.glLoadMatrixd(column_major(rows))
    ctx.glMultMatrixd(column_major([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]))
    assert ctx.glGetDoublev(gl.GL_MODELVIEW_MATRIX).T == pytest.approx(np.array(rows, dtype=float))
    prims = feedback(Context(8, 8), lambda c: (c.glTranslated(0.25, 0, 0), c.glScaled(0.5, 0.5, 0.5),
                                                   immediate(gl.GL_POINTS, [(1, 1, 0)])(c)), gl.GL_2D)
    assert prims[0][1] == f32([[4 * (1 + 0.75), 4 * (1 + 0.5)]])


@pytest.mark.parametrize("mode, depth_query, max_query, matrix_query", [
    (gl.GL_MODELVIEW, gl.GL_MODELVIEW_STACK_DEPTH, gl.GL_MAX_MODELVIEW_STACK_DEPTH, gl.GL_MODELVIEW_MATRIX),
    (gl.GL_PROJECTION, gl.GL_PROJECTION_STACK_DEPTH, gl.GL_MAX_PROJECTION_STACK_DEPTH, gl.GL_PROJECTION_MATRIX),
    (gl.GL_TEXTURE, gl.GL_TEXTURE_STACK_DEPTH, gl.GL_MAX_TEXTURE_STACK_DEPTH, gl.GL_TEXTURE_MATRIX),
])
def test_matrix_stack(mode: int, depth_query: int, max_query: int, matrix_query: int) -> None:
    ctx = Context()
    ctx.glMatrixMode(mode)
    maximum = int(ctx.glGetIntegerv(max_query))
    assert maximum >= (2 if mode != gl.GL_MODELVIEW else 32)     # §6 minimums: 32, 2, 2
    ctx.glPopMatrix()
    assert ctx.glGetError() == gl.GL_STACK_UNDERFLOW
    ctx.glTranslated(1, 0, 0)
    for _ in range(maximum - 1):
        ctx.glPushMatrix()
    ctx.glScaled(2, 2, 2)
    top = ctx.glGetDoublev(matrix_query)
    ctx.glPushMatrix()
    assert ctx.glGetError() == gl.GL_STACK_OVERFLOW
    assert ctx.glGetIntegerv(depth_query) == maximum
    assert np.array_equal(ctx.glGetDoublev(matrix_query), top)
    for _ in range(maximum - 1):
        ctx.glPopMatrix()
    assert ctx.glGetError() == gl.GL_NO_ERROR
    # the push copied the translated matrix, and popping restored it
    assert ctx.glGetDoublev(matrix_query).T == pytest.approx(
        np.array([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=float))


# -- flat shading (§2.14.7, Table 2.12) -------------------------------------------------------

def _ring(n: int) -> list[tuple[float, float, float]]:
    return [(0.8 * math.cos(2 * math.pi * k / n), 0.8 * math.sin(2 * math.pi * k / n), 0.0) for k in range(n)]


def _zigzag(n: int) -> list[tuple[float, float, float]]:
    return [(-0.8 + 0.4 * (k // 2), -0.4 + 0.8 * (k % 2), 0.0) for k in range(n)]


@pytest.mark.parametrize("mode, vertices, provoking", [
    # Table 2.12, 1-based primitive i: the provoking vertex (0-based indices here).
    (gl.GL_POINTS, _ring(3), [0, 1, 2]),
    (gl.GL_LINES, _ring(6), [1, 3, 5]),                        # 2i
    (gl.GL_LINE_STRIP, _ring(4), [1, 2, 3]),                   # i + 1
    (gl.GL_LINE_LOOP, _ring(4), [1, 2, 3, 0]),                 # i + 1, and vertex 1 for the last
    (gl.GL_TRIANGLES, _ring(6), [2, 5]),                       # 3i
    (gl.GL_TRIANGLE_STRIP, _zigzag(5), [2, 3, 4]),             # i + 2
    (gl.GL_TRIANGLE_FAN, _ring(5), [2, 3, 4]),                 # i + 2
    (gl.GL_QUADS, _ring(8), [3, 7]),                           # 4i
    (gl.GL_QUAD_STRIP, _zigzag(6), [3, 5]),                    # 2i + 2
    (gl.GL_POLYGON, _ring(5), [0]),                            # 1
])
def test_flat_shading_uses_the_provoking_vertex(mode: int, vertices: list, provoking: list) -> None:
    """Under GL_FLAT every vertex of a primitive takes its provoking vertex's colour; vertex k has
    colour (k/16, 1 - k/16, 0, 1).  An implementation may split quads and polygons into triangles
    in feedback; each piece still carries the primitive's one colour."""
    ctx = Context(8, 8)
    ctx.glShadeModel(gl.GL_FLAT)
    colours = [(k / 16, 1 - k / 16, 0, 1) for k in range(len(vertices))]
    prims = feedback(ctx, immediate(mode, vertices, colors=colours))
    assert len(prims) == len(provoking)
    for (_, verts), k in zip(prims, provoking):
        assert verts[:, 3:] == f32(np.tile(colours[k], (len(verts), 1)))


def test_smooth_shading_keeps_each_vertex_colour() -> None:
    colours = [R, G, B]
    prims = feedback(Context(8, 8), immediate(gl.GL_TRIANGLES, _ring(3), colors=colours))
    assert prims[0][1][:, 3:] == f32(colours)


# -- culling (§2.14.1 facing, §3.5.1) ---------------------------------------------------------

@pytest.mark.parametrize("front_face, cull_face, drawn", [
    (gl.GL_CCW, gl.GL_BACK, ["ccw"]),
    (gl.GL_CCW, gl.GL_FRONT, ["cw"]),
    (gl.GL_CCW, gl.GL_FRONT_AND_BACK, []),
    (gl.GL_CW, gl.GL_BACK, ["cw"]),
    (gl.GL_CW, gl.GL_FRONT, ["ccw"]),
    (gl.GL_CCW, None, ["ccw", "cw"]),        # culling disabled
])
def test_culling(front_face: int, cull_face: int | None, drawn: list) -> None:
    """A counter-clockwise triangle (positive window area) then a clockwise one; feedback follows
    culling, so culled polygons are not returned."""
    ctx = Context(8, 8)
    ctx.glFrontFace(front_face)
    if cull_face is not None:
        ctx.glEnable(gl.GL_CULL_FACE)
        ctx.glCullFace(cull_face)
    ccw = [(-0.5, -0.5, 0), (0.5, -0.5, 0), (0, 0.5, 0)]
    colours = {"ccw": R, "cw": G}
    prims = feedback(ctx, lambda c: (immediate(gl.GL_TRIANGLES, ccw, colors=[R] * 3)(c),
                                     immediate(gl.GL_TRIANGLES, ccw[::-1], colors=[G] * 3)(c)))
    assert [p[1][0, 3:].tolist() for p in prims] == [list(colours[d]) for d in drawn]


def test_area_error_worked_by_hand() -> None:
    """assembly.area_error for the triangle (0, 0), (4, 0), (0, 2): the float32 sum's terms
    |x_i y_(i+1)| + |x_(i+1) y_i| add up to 8, so rounding gives 3 * 2^-24 * 8 (half of 2n units
    of 8); each vertex moved by 0.01 adds 0.01 * (6 + 2 + 4) / 2 (the spans of its neighbours)
    and 3 * 0.01^2 for neighbours moved together."""
    window = np.array([(0.0, 0.0), (4.0, 0.0), (0.0, 2.0)])
    assert area_error(window, np.zeros(3)) == 24 * 2.0**-24
    assert area_error(window, np.full(3, 0.01)) == pytest.approx(24 * 2.0**-24 + 0.06 + 3e-4, rel=1e-12)


@pytest.mark.parametrize("ccw", [True, False])
def test_the_facing_kernel_is_the_numpy_facing(ccw: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    """The numba engine of ``assembly.facings`` (``facing_kernel``) gives, bitwise, what numpy
    gives: the facing, ambiguity, coverage and usability of random triangles and quads over
    shared vertices, some on a 1/4 grid (areas exactly 0), slivers, repeated vertices, vertices
    moved far, and non-finite coordinates and slack."""
    pytest.importorskip("numba")
    from glfixed_ref import assembly

    rng = np.random.default_rng(5)
    window = rng.uniform(-50, 300, (500, 3))
    window[:100, :2] = np.round(window[:100, :2] * 4) / 4                            # on a grid
    window[100:110] = window[110:120] + [1e-9, 0, 0]                                 # slivers
    window[120, 0], window[121, 1], window[122, 0] = np.nan, np.inf, -np.inf
    slack = rng.uniform(0, 1e-3, 500) * (rng.random(500) < 0.5)
    slack[130:135], slack[135] = 3.0, np.inf
    clip = np.column_stack([window, np.ones(500)])
    clip[140] = clip[141]                                                             # a repeated vertex
    usable = rng.random(500) < 0.9
    for n in (3, 4):
        indices = rng.integers(0, 150, (2000, n))
        indices[:50, 1] = indices[:50, 0]
        kernel = assembly.facings(window, slack, clip, usable, indices, ccw)
        monkeypatch.setattr(assembly, "numba_imports", lambda: False)
        with np.errstate(invalid="ignore"):
            numpy_answer = assembly.facings(window, slack, clip, usable, indices, ccw)
        monkeypatch.undo()
        for mine, theirs in zip(kernel, numpy_answer):
            assert mine.dtype == theirs.dtype == bool and np.array_equal(mine, theirs)
        front, ambiguous, covers, every = kernel
        assert front.any() and (~front).any() and ambiguous.any() and (~covers).any() and (~every).any()
    # Triangles of their own vertices, each vertex's slack solved so that the area error
    # (n 2^-24 terms + s spans / 2 + n s^2) comes within 1e-15 or 1e-9 of the area: on the
    # threshold, where an operation done otherwise would turn the answer.
    corners = rng.uniform(0, 100, (600, 3, 2))
    x, y = corners[..., 0], corners[..., 1]
    area = np.abs(0.5 * np.sum(x * np.roll(y, -1, 1) - np.roll(x, -1, 1) * y, axis=1))
    terms = np.sum(np.abs(x * np.roll(y, -1, 1)) + np.abs(np.roll(x, -1, 1) * y), axis=1)
    spans = np.sum(np.abs(np.roll(x, -1, 1) - np.roll(x, 1, 1)) + np.abs(np.roll(y, -1, 1) - np.roll(y, 1, 1)), axis=1)
    near = area * (1 + rng.uniform(-1, 1, 600) * np.where(np.arange(600) < 300, 1e-15, 1e-9)) - 3 * 2.0**-24 * terms
    each = (-spans / 2 + np.sqrt(spans**2 / 4 + 12 * near)) / 6
    args = (np.column_stack([corners.reshape(-1, 2), np.zeros(1800)]), np.repeat(each, 3),
            np.column_stack([corners.reshape(-1, 2), np.zeros(1800), np.ones(1800)]), np.ones(1800, bool),
            np.arange(1800).reshape(600, 3), ccw)
    kernel = assembly.facings(*args)
    monkeypatch.setattr(assembly, "numba_imports", lambda: False)
    numpy_answer = assembly.facings(*args)
    monkeypatch.undo()
    assert all(np.array_equal(mine, theirs) for mine, theirs in zip(kernel, numpy_answer))
    assert 100 < np.count_nonzero(kernel[1][:300]) < 200 and 100 < np.count_nonzero(kernel[1][300:]) < 200


#: A sliver 205 px long and 0.003 px high (its apex snaps to 1/256 px above its base) at the
#: window's centre line: window area 0.31 px², within the 0.41 px² that snapping (up to 1/512 px
#: per coordinate, each vertex moving the area by that times its neighbours' span / 2) and
#: float32 rounding may change it by.
SLIVER = [(-0.8, 0.0, 0.0), (0.8, 0.0, 0.0), (0.0, 2.34e-5, 0.0)]


def _sliver_context(cull_face: int) -> Context:
    ctx = Context(256, 256)
    ctx.glEnable(gl.GL_CULL_FACE)
    ctx.glCullFace(cull_face)
    return ctx


@pytest.mark.parametrize("cull_face, predicted, optional", [(gl.GL_BACK, True, False), (gl.GL_FRONT, False, True)])
def test_a_sliver_may_face_either_way(cull_face: int, predicted: bool, optional: bool) -> None:
    """§3.5.1: the facing follows the sign of the window area, which rounding decides for a
    sliver.  Its counter-clockwise winding is front-facing in float64: culling back faces keeps it
    in the prediction, its vertices droppable (GL may find it facing back and cull it); culling
    front faces drops it from the prediction but keeps it as a polygon GL may return."""
    ctx = _sliver_context(cull_face)
    prims = feedback(ctx, immediate(gl.GL_TRIANGLES, SLIVER, colors=[R] * 3))
    assert (len(prims) == 1) == predicted
    assert [r.droppable for r in ctx.feedback_records()] == [True] * 3 * predicted
    assert len(ctx.pipeline.optional_feedback) == optional
    ordinary = _sliver_context(cull_face)
    feedback(ordinary, immediate(gl.GL_TRIANGLES, [(-0.8, 0.0, 0.0), (0.8, 0.0, 0.0), (0.0, 0.01, 0.0)], colors=[R] * 3))
    assert not any(r.droppable for r in ordinary.feedback_records()) and not ordinary.pipeline.optional_feedback


def test_a_sliver_that_may_be_culled_leaves_its_pixels_open() -> None:
    """The sliver of the test above along the row of pixel centres y = 128.5 (drawn at the
    window's centre line, then moved up half a pixel): where the prediction covers a centre, the
    bound admits both the sliver's colour and the clear colour, for the reason FACING."""
    ctx = _sliver_context(gl.GL_BACK)
    ctx.glClearColor(0.0, 0.0, 1.0, 1.0)
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    ctx.glTranslatef(0.0, 0.5 / 128, 0.0)
    immediate(gl.GL_TRIANGLES, SLIVER, colors=[R] * 3)(ctx)
    pixels = ctx.glReadPixels(0, 0, 256, 256, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE)
    lo, hi = ctx.pixel_bounds(0, 0, 256, 256)
    reasons = ctx.framebuffer.reasons(0, 0, 256, 256)
    drawn = np.flatnonzero(np.all(pixels[128] == (255, 0, 0, 255), axis=1))
    assert len(drawn) > 100
    assert np.all(lo[128, drawn] == (0, 0, 0, 255)) and np.all(hi[128, drawn] == (255, 0, 255, 255))
    assert np.all(reasons[128, drawn] & FACING)


# -- vertex arrays (§2.8) ---------------------------------------------------------------------

def _lit_context() -> Context:
    ctx = Context(8, 8)
    ctx.glEnable(gl.GL_LIGHTING)
    ctx.glEnable(gl.GL_LIGHT0)
    ctx.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, (0.3, 0.4, 1.0, 0.0))
    ctx.glMaterialfv(gl.GL_FRONT, gl.GL_SPECULAR, (0.5, 0.5, 0.5, 1.0))
    ctx.glMaterialf(gl.GL_FRONT, gl.GL_SHININESS, 12.0)
    ctx.glColorMaterial(gl.GL_FRONT, gl.GL_DIFFUSE)
    ctx.glEnable(gl.GL_COLOR_MATERIAL)
    return ctx


ARRAY_VERTICES = np.array([(-0.5, -0.5, 0), (0.5, -0.5, 0.1), (0, 0.5, -0.2), (0.6, 0.6, 0.3)], np.float32)
ARRAY_NORMALS = np.array([(0, 0, 1), (0.6, 0, 0.8), (0, 0.6, 0.8), (-0.6, 0, 0.8)], np.float32)
ARRAY_COLOURS = np.array([(1, 0, 0, 1), (0, 1, 0, 0.5), (0, 0, 1, 1), (1, 1, 0, 1)], np.float32)


@pytest.mark.parametrize("call, mode, order", [
    # glDrawArrays(mode, first, count) draws elements first .. first + count - 1.
    ("glDrawArrays", gl.GL_TRIANGLES, [0, 1, 2]),
    ("glDrawArrays", gl.GL_TRIANGLE_STRIP, [0, 1, 2, 3]),
    ("glDrawArrays", gl.GL_LINE_LOOP, [1, 2, 3]),
    ("glDrawArrays", gl.GL_POINTS, [2, 3]),
    ("glDrawElements", gl.GL_TRIANGLES, [2, 0, 1, 1, 3, 2]),
    ("glDrawElements", gl.GL_TRIANGLE_FAN, [3, 0, 1, 2]),
    ("glDrawElements", gl.GL_POINTS, [3, 1, 0]),
    ("glDrawElements", gl.GL_LINE_STRIP, [0, 1, 3]),
])
def test_vertex_arrays_equal_immediate_mode(call: str, mode: int, order: list) -> None:
    """glDrawArrays and glDrawElements draw what glBegin/glEnd with the same normals, colours and
    positions draws (§2.8: as if by glArrayElement of each index in turn)."""
    expected = feedback(_lit_context(), immediate(mode, ARRAY_VERTICES[order], colors=ARRAY_COLOURS[order],
                                                  normals=ARRAY_NORMALS[order]))

    def draw(ctx: Context) -> None:
        _array_pointers(ctx)
        if call == "glDrawArrays":
            ctx.glDrawArrays(mode, order[0], len(order))
        else:
            ctx.glDrawElements(mode, len(order), gl.GL_UNSIGNED_SHORT, np.array(order, np.uint16))

    _assert_same_feedback(feedback(_lit_context(), draw), expected)


def _array_pointers(ctx: Context) -> None:
    """ARRAY_VERTICES, ARRAY_NORMALS and ARRAY_COLOURS as the enabled vertex, normal and colour arrays."""
    ctx.glVertexPointer(3, gl.GL_FLOAT, 0, ARRAY_VERTICES)
    ctx.glNormalPointer(gl.GL_FLOAT, 0, ARRAY_NORMALS)
    ctx.glColorPointer(4, gl.GL_FLOAT, 0, ARRAY_COLOURS)
    for array in (gl.GL_VERTEX_ARRAY, gl.GL_NORMAL_ARRAY, gl.GL_COLOR_ARRAY):
        ctx.glEnableClientState(array)


def _assert_same_feedback(got: list, expected: list) -> None:
    assert got and [t for t, _ in got] == [t for t, _ in expected]
    for (_, a), (_, b) in zip(got, expected):
        assert np.array_equal(a, b)


@pytest.mark.parametrize("face, mode", [(gl.GL_FRONT_AND_BACK, gl.GL_AMBIENT_AND_DIFFUSE), (gl.GL_BACK, gl.GL_SPECULAR),
                                        (gl.GL_FRONT, gl.GL_EMISSION), (gl.GL_FRONT_AND_BACK, gl.GL_AMBIENT)])
def test_colour_material_tracks_a_colour_array_as_immediate_mode(face: int, mode: int) -> None:
    """§2.14.3 with §2.8: a colour array element becomes the current colour, and colour material
    copies it into the tracked parameters of the tracked faces before the vertex is lit, for
    every vertex of the draw, as glColor then glVertex do (two-sided, so the back is seen too)."""
    def lit() -> Context:
        ctx = _lit_context()
        ctx.glColorMaterial(face, mode)
        ctx.glLightModeli(gl.GL_LIGHT_MODEL_TWO_SIDE, 1)
        ctx.glMaterialfv(gl.GL_BACK, gl.GL_SPECULAR, (0.25, 0.5, 0.75, 1.0))
        return ctx

    order = [0, 1, 2, 2, 1, 3]
    expected = feedback(lit(), immediate(gl.GL_TRIANGLES, ARRAY_VERTICES[order], colors=ARRAY_COLOURS[order],
                                         normals=ARRAY_NORMALS[order]))

    def draw(ctx: Context) -> None:
        _array_pointers(ctx)
        ctx.glDrawElements(gl.GL_TRIANGLES, len(order), gl.GL_UNSIGNED_INT, np.array(order, np.uint32))

    assert len(expected) == 2
    _assert_same_feedback(feedback(lit(), draw), expected)


def test_arrays_are_read_when_the_draw_executes() -> None:
    """§2.8: the arrays' elements are read when glDrawArrays executes, not when glVertexPointer is
    called: a point written into the array between the two is drawn where it then is (x 0.5 in a
    16-pixel window: window x 12, pixel column 12)."""
    positions = np.zeros((1, 3), np.float32)
    ctx = Context(16, 16)
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    ctx.glVertexPointer(3, gl.GL_FLOAT, 0, positions)
    ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
    positions[0, 0] = 0.5
    ctx.glDrawArrays(gl.GL_POINTS, 0, 1)
    image = ctx.glReadPixels(0, 0, 16, 16, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE)
    assert np.argwhere(image[..., 0] == 255).tolist() == [[8, 12]]


def test_vertex_array_stride_and_integer_colours() -> None:
    """An interleaved array with a stride, and unsigned-byte colours mapped by c / 255 (Table 2.9)."""
    interleaved = np.array([0.0, 0.0, 0.0, 99.0, 0.5, 0.0, 0.0, 99.0], np.float32)   # stride 16 bytes

    def draw(ctx: Context) -> None:
        ctx.glVertexPointer(3, gl.GL_FLOAT, 16, interleaved)
        ctx.glColorPointer(4, gl.GL_UNSIGNED_BYTE, 0, np.array([255, 0, 51, 255, 0, 255, 0, 102], np.uint8))
        ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
        ctx.glEnableClientState(gl.GL_COLOR_ARRAY)
        ctx.glDrawArrays(gl.GL_POINTS, 0, 2)

    prims = feedback(Context(8, 8), draw)
    assert np.concatenate([v for _, v in prims]) == f32([[4, 4, 0.5, 1, 0, 0.2, 1], [6, 4, 0.5, 0, 1, 0, 0.4]])


@pytest.mark.parametrize("recolour, undefined", [(False, True), (True, False)])
def test_current_colour_after_a_colour_array_is_unspecified(recolour: bool, undefined: bool) -> None:
    """glDrawArrays with GL_COLOR_ARRAY leaves the current colour unspecified ("Vertex
    attributes that are modified by glDrawArrays have an unspecified value after glDrawArrays
    returns"): an unlit point drawn next without glColor may have any colour, until glColor
    sets one again."""
    ctx = Context(8, 8)
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    ctx.glVertexPointer(3, gl.GL_FLOAT, 0, np.array([[0.0, 0.0, 0.0]], np.float32))
    ctx.glColorPointer(4, gl.GL_FLOAT, 0, np.array([[1.0, 0.0, 0.0, 1.0]], np.float32))
    ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
    ctx.glEnableClientState(gl.GL_COLOR_ARRAY)
    ctx.glDrawArrays(gl.GL_POINTS, 0, 1)
    ctx.glDisableClientState(gl.GL_COLOR_ARRAY)
    if recolour:
        ctx.glColor4f(0.0, 1.0, 0.0, 1.0)
    immediate(gl.GL_POINTS, [(0.5625, 0.5625, 0.0)])(ctx)       # window (6.25, 6.25): pixel (6, 6)
    lo, hi = ctx.pixel_bounds(6, 6, 1, 1)
    if undefined:
        assert lo[0, 0].tolist() == [0, 0, 0, 0] and hi[0, 0].tolist() == [255, 255, 255, 255]
    else:
        assert lo[0, 0].tolist() == hi[0, 0].tolist() == [0, 255, 0, 255]


# -- the float32 tier against float64 and its stated bound ------------------------------------

def _random_scene(precision: str, seed: int) -> tuple[Context, list[tuple[int, np.ndarray]]]:
    rng = np.random.default_rng(seed)
    ctx = Context(16, 16, precision=precision)
    ctx.glEnable(gl.GL_LIGHTING)
    ctx.glLightModeli(gl.GL_LIGHT_MODEL_TWO_SIDE, 1)
    ctx.glLightModeli(gl.GL_LIGHT_MODEL_LOCAL_VIEWER, int(seed % 2))
    for i in range(3):
        light = gl.GL_LIGHT0 + i
        ctx.glEnable(light)
        ctx.glLightfv(light, gl.GL_POSITION, (*rng.uniform(-2, 2, 3), float(i != 0)))
        for pname in (gl.GL_AMBIENT, gl.GL_DIFFUSE, gl.GL_SPECULAR):
            ctx.glLightfv(light, pname, (*rng.uniform(0, 0.6, 3), 1))
        if i == 2:
            ctx.glLightfv(light, gl.GL_SPOT_DIRECTION, rng.uniform(-1, 1, 3))
            ctx.glLightf(light, gl.GL_SPOT_CUTOFF, 60.0)
            ctx.glLightf(light, gl.GL_SPOT_EXPONENT, 5.0)
            ctx.glLightf(light, gl.GL_QUADRATIC_ATTENUATION, 0.3)
    ctx.glMaterialfv(gl.GL_FRONT_AND_BACK, gl.GL_SPECULAR, (0.7, 0.7, 0.7, 1))
    ctx.glMaterialf(gl.GL_FRONT_AND_BACK, gl.GL_SHININESS, 33.0)
    ctx.glEnable(gl.GL_NORMALIZE)
    vertices = rng.uniform(-0.9, 0.9, (60, 3))
    normals = rng.normal(size=(60, 3))
    return ctx, feedback(ctx, immediate(gl.GL_TRIANGLES, vertices, normals=normals))


@pytest.mark.parametrize("seed", [1, 2])
def test_float32_within_the_float64_bound(seed: int) -> None:
    """The float32 tier's feedback colours lie inside the [lo, hi] bound the float64 reference
    states for each vertex (evaluate.py: any implementation with float32-like arithmetic)."""
    ctx64, ref = _random_scene("float64", seed)
    ctx32, low = _random_scene("float32", seed)
    colours64 = np.concatenate([v[:, 3:] for _, v in ref])
    colours32 = np.concatenate([v[:, 3:] for _, v in low])
    records = ctx64.feedback_records()
    assert len(records) == len(colours64) == len(colours32) > 0
    # Rounding to float32 (the feedback buffer) is monotonic: x in [lo, hi] -> f32(x) in [f32(lo), f32(hi)].
    lo = np.array([r.lo for r in records]).astype(np.float32)
    hi = np.array([r.hi for r in records]).astype(np.float32)
    assert np.all(lo <= colours64) and np.all(colours64 <= hi)
    assert np.all(lo <= colours32) and np.all(colours32 <= hi)
    assert np.max(np.abs(colours32 - colours64)) < 1e-5


# -- how quads are split for the pixels (§3.5.1, §2.12) ---------------------------------------
#
# A 4x4 window, identity matrices: NDC (-1, -1)..(1, 1) maps to window (0, 0)..(4, 4).  Unlit
# red is 1 at v0 and 0 at v1..v3, so a pixel's red is v0's barycentric weight in the triangle
# holding its centre (ortho: w = 1, no perspective correction), then times 255, rounded.

def _red_quad(ctx: Context, corners: Sequence[tuple[float, float]]) -> tuple[int, int, int]:
    """Draw the quad; return (predicted, lo, hi) red of pixel (2, 0), centre (2.5, 0.5)."""
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    ctx.glBegin(gl.GL_QUADS)
    for k, (x, y) in enumerate(corners):
        ctx.glColor4f(1.0 if k == 0 else 0.0, 0.0, 0.0, 1.0)
        ctx.glVertex2f(x, y)
    ctx.glEnd()
    lo, hi = ctx.pixel_bounds(2, 0, 1, 1)
    return int(ctx.glReadPixels(2, 0, 1, 1, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE)[0, 0, 0]), int(lo[0, 0, 0]), int(hi[0, 0, 0])


SQUARE = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]


@pytest.mark.parametrize("rasterizer, predicted", [
    # llvmpipe: v0-v2, so the centre is in (v0, v1, v2) = ((0,0), (4,0), (4,4)): twice the area of
    # (p, v1, v2) is 1.5 * 3.5 + 0.5 * 1.5 = 6, of the triangle 16: weight 3/8, 95.625 -> 96.
    ("llvmpipe", 96),
    # softpipe: v1-v3, the centre is in (v1, v3, v0): 1.5 * 3.5 - 0.5 * 2.5 = 4 over 16: 1/4, 63.75 -> 64.
    ("softpipe", 64),
])
def test_quad_split_follows_the_rasterizer_and_the_bound_admits_both(rasterizer: str, predicted: int) -> None:
    assert _red_quad(Context(4, 4, rasterizer=rasterizer), SQUARE) == (predicted, 64, 96)


def test_clipped_quad_is_split_before_clipping_and_the_bound_admits_clipping_first() -> None:
    """The quad (-1,-1)..(3,3) (window (0,0)..(8,8)) reaches past x = 1 and y = 1.

    Split first along v1-v3 (llvmpipe, in a draw that clips): the centre is in (v1, v3, v0) =
    ((8,0), (0,8), (0,0)): 5.5 * 7.5 - 0.5 * 2.5 = 40 over 64, 0.625 -> 159.375 -> 159.  Split
    along v0-v2 first: (v0, v1, v2): 5.5 * 7.5 + 0.5 * 5.5 = 44 over 64, 0.6875 -> 175.3 -> 175.
    Clipped first (each new vertex halfway along an edge), the polygon is (0,0) red 1, (4,0) 1/2,
    (4,4) 1/4, (0,4) 1/2; split v0-v2 the centre has weights (3/8, 1/2, 1/8): 0.65625 -> 167;
    split v1-v3, (v0, v1, v3) with weights (1/4, 5/8, 1/8): 0.625 -> 159.  The bound is the
    hull: [159, 175].
    """
    assert _red_quad(Context(4, 4), [(-1.0, -1.0), (3.0, -1.0), (3.0, 3.0), (-1.0, 3.0)]) == (159, 159, 175)


def test_rasterizer_name_is_checked() -> None:
    with pytest.raises(ValueError, match="rasterizer 'swrast'"):
        Context(4, 4, rasterizer="swrast")


# -- nonconvex polygons (§2.6.1) --------------------------------------------------------------

@pytest.mark.parametrize("xy, convex", [
    ([(0, 0), (4, 0), (4, 4), (0, 4)], True),                       # a square
    ([(0, 0), (2, 0), (4, 0), (4, 4), (0, 4)], True),               # a straight vertex on an edge
    ([(0, 0), (4, 0), (4, 4), (0, 4)][::-1], True),                 # clockwise
    ([(0, 0), (4, 4), (4, 0), (0, 4)], False),                      # a bow tie: the turns alternate
    ([(0, 0), (4, 0), (1, 1), (0, 4)], False),                      # a dart: one turn the other way
    ([(math.cos(4 * math.pi * k / 5), math.sin(4 * math.pi * k / 5)) for k in range(5)], False),  # a star: twice around
])
def test_is_convex(xy: list, convex: bool) -> None:
    assert gl.assembly.is_convex(np.array(xy, float)) is convex


def test_is_planar() -> None:
    square = np.array([[0, 0, 0, 1], [1, 0, 0, 1], [1, 1, 0, 1], [0, 1, 0, 1]], float)
    assert gl.assembly.is_planar(square)
    assert gl.assembly.is_planar(square * np.array([[2.0], [3.0], [0.5], [1.0]]))   # homogeneous scale: the same points
    lifted = square.copy()
    lifted[2, 2] = 0.5
    assert not gl.assembly.is_planar(lifted)


def test_nonconvex_quad_leaves_its_box_open_and_the_rest_alone() -> None:
    """A bow tie over window x, y in [1, 5] of an 8x8 buffer: §2.6.1 only keeps it inside its
    vertices' convex hull, so every pixel of the box (one pixel of margin) may take any value;
    the pixels beyond it keep the clear colour exactly."""
    ctx = Context(8, 8)
    ctx.glClearColor(0.0, 0.0, 1.0, 1.0)
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    immediate(gl.GL_QUADS, [(-0.75, -0.75, 0), (0.25, 0.25, 0), (0.25, -0.75, 0), (-0.75, 0.25, 0)],
              colors=[(1, 0, 0, 1)] * 4)(ctx)
    lo, hi = ctx.pixel_bounds(0, 0, 8, 8)
    box = (slice(0, 7), slice(0, 7))                                # pixels 0..6: [1, 5] with a margin
    assert np.all(lo[box] == 0) and np.all(hi[box] == 255)
    assert lo[7, 7].tolist() == hi[7, 7].tolist() == [0, 0, 255, 255]


def test_primitives_drawn_in_order_across_clipped_and_unclipped() -> None:
    """§2.6.1 and §4.1: without the depth test, a draw's later triangle overwrites an earlier one
    where both cover a pixel, whether clipping cuts it or not (the model draws the triangles
    that need no clipping together and the clipped ones one by one): red A, green B reaching
    past x = -1 (clipped), blue C, unlit, in a 16-pixel window.  The centre (8.5, 6.5) (NDC
    (0.0625, -0.1875)) lies in all three: blue; (11.5, 6.5) (NDC (0.4375, -0.1875)) in A and B
    only: green; (4.5, 2.5) (NDC (-0.4375, -0.6875)) in A only: red."""
    ctx = Context(16, 16)
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    ctx.glBegin(gl.GL_TRIANGLES)
    for colour, corners in (((1, 0, 0), [(-0.9, -0.9), (0.9, -0.9), (0.0, 0.9)]),
                            ((0, 1, 0), [(-2.0, -0.5), (0.5, -0.5), (0.5, 0.5)]),
                            ((0, 0, 1), [(-0.2, -0.3), (0.3, -0.3), (0.05, 0.3)])):
        ctx.glColor3f(*colour)
        for x, y in corners:
            ctx.glVertex2f(x, y)
    ctx.glEnd()
    image = ctx.glReadPixels(0, 0, 16, 16, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE)
    assert image[6, 8].tolist() == [0, 0, 255, 255]
    assert image[6, 11].tolist() == [0, 255, 0, 255]
    assert image[2, 4].tolist() == [255, 0, 0, 255]


def test_a_vertex_the_program_repeats_keeps_its_colour() -> None:
    """§2.6.1, §3.5.1: a quad v0 v1 v2 v3 whose v1 and v2 are at one place (a cone's apex with two
    normals) is a triangle, drawn as the implementation splits the quad.  Split v0-v2 (as
    llvmpipe's glBegin quads, the prediction's profile) it is (v0, v1, v2), of no area, and
    (v0, v2, v3): v1's red reaches no pixel, and a centre's colour is the barycentric
    combination of v0 (blue), v2 (green) and v3 (white) (eq. 3.4 with w = 1).  Split v1-v3 it
    is (v1, v3, v0), red at the apex: the bound holds that too."""
    ctx = Context(32, 32)
    ctx.glDisable(gl.GL_DITHER)
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    corners = [((0, 0, 1), (-0.8, -0.8)), ((1, 0, 0), (0.8, -0.8)), ((0, 1, 0), (0.8, -0.8)), ((1, 1, 1), (0.0, 0.8))]
    ctx.glBegin(gl.GL_QUADS)
    for colour, xy in corners:
        ctx.glColor3f(*colour)
        ctx.glVertex2f(*xy)
    ctx.glEnd()
    image = ctx.glReadPixels(0, 0, 32, 32, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE)
    lo, hi = ctx.pixel_bounds(0, 0, 32, 32)
    window = (np.array([xy for _, xy in corners], np.float32).astype(np.float64) + 1) * 16
    a, b, c = window[0], window[2], window[3]
    centre = np.array([24.5, 5.5])
    weights = np.linalg.solve(np.array([[a[0], b[0], c[0]], [a[1], b[1], c[1]], [1, 1, 1]]), [*centre, 1])
    expected = np.floor(255 * (weights @ np.array([(0, 0, 1), (0, 1, 0), (1, 1, 1)])) + 0.5)
    assert image[5, 24, :3].tolist() == expected.tolist()
    assert hi[5, 24, 0] > 100 >= expected[0]          # the other split's red is possible


def _line_frame(shade: int = gl.GL_SMOOTH) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A red-to-blue unlit segment from window (2.2, 8.3) to (13.6, 8.3) in a 16-pixel window."""
    ctx = Context(16, 16)
    ctx.glDisable(gl.GL_DITHER)
    ctx.glShadeModel(shade)
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    ctx.glBegin(gl.GL_LINES)
    ctx.glColor3f(1, 0, 0)
    ctx.glVertex2f(2.2 / 8 - 1, 8.3 / 8 - 1)
    ctx.glColor3f(0, 0, 1)
    ctx.glVertex2f(13.6 / 8 - 1, 8.3 / 8 - 1)
    ctx.glEnd()
    return (ctx.glReadPixels(0, 0, 16, 16, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE), *ctx.pixel_bounds(0, 0, 16, 16))


def test_a_line_is_drawn_by_the_diamond_exit_rule() -> None:
    """§3.4.1: the segment meets the diamond |x - x_f| + |y - y_f| < 1/2 of the centres
    (c + 1/2, 8.5) for c + 1/2 in [2.2, 13.6] (L1 distance 0.2), and of no other; p_b = (13.6,
    8.3) lies in column 13's diamond (0.1 + 0.2), which the rule leaves out: columns 2 to 12 of
    row 8.  Each colour is interpolated at t = (x_f - 2.2) / 11.4 (column 5: t = 3.3 / 11.4)."""
    image, _, _ = _line_frame()
    drawn = np.argwhere(np.any(image[..., :3] > 0, axis=-1))
    assert drawn.tolist() == [[8, c] for c in range(2, 13)]
    t = 3.3 / 11.4
    expected = np.floor(255 * np.array([1 - t, 0, t]) + 0.5)
    assert np.abs(image[8, 5, :3].astype(float) - expected).max() <= 1     # float32 t, rounding


def test_a_line_pixel_is_never_certain_and_a_unit_away_is_possible() -> None:
    """§3.4.1 lets an implementation move each fragment a unit in x and y, and produce one more
    or fewer: every pixel of rows 7 to 9, columns 1 to 14 may take the line's colour (hi above
    the black background), none surely (lo 0); two rows away nothing may.  A fragment a unit
    from column 2 may take t a unit beyond: red up to 255 at the start, blue from 0."""
    _, lo, hi = _line_frame()
    maybe = np.any(hi[..., :3] > 0, axis=-1)
    assert maybe[7:10, 1:15].all() and not maybe[:6].any() and not maybe[11:].any()
    assert (lo[..., :3] == 0).all()
    assert hi[8, 2, 0] == 255


def test_line_width_is_state_and_a_wide_line_leaves_its_pixels_unmodelled() -> None:
    """§3.4.2: glLineWidth sets a width that rounds to the nearest integer when drawn (0 rounding
    to 1); width <= 0 is GL_INVALID_VALUE and changes nothing; GL_LINE_WIDTH reads it and
    GL_LINE_BIT saves it.  The rasterizer draws width 1 (1.4 rounds to it); a wider line's draw
    leaves the pixel layer unmodelled, with that reason."""
    ctx = Context(8, 8)
    ctx.glLineWidth(0.0)
    assert ctx.glGetError() == gl.GL_INVALID_VALUE and ctx.glGetFloatv(gl.GL_LINE_WIDTH) == 1.0
    ctx.glLineWidth(1.4)
    ctx.glPushAttrib(gl.GL_LINE_BIT)
    ctx.glLineWidth(3.0)
    assert ctx.glGetFloatv(gl.GL_LINE_WIDTH) == 3.0
    ctx.glPopAttrib()
    assert ctx.glGetFloatv(gl.GL_LINE_WIDTH) == np.float32(1.4)
    immediate(gl.GL_LINES, [(-0.5, 0, 0), (0.5, 0, 0)])(ctx)
    assert not ctx.unmodelled
    ctx.glLineWidth(2.0)
    immediate(gl.GL_LINES, [(-0.5, 0, 0), (0.5, 0, 0)])(ctx)
    assert ctx.unmodelled == {"lines wider than 1 (glLineWidth)"}


def test_a_sloped_line_admits_both_ways_of_taking_t() -> None:
    """§3.4.1 takes t as the projection of the centre on the segment, t = (p - p_a).d / |d|^2;
    llvmpipe takes it along the major axis, (x - x_a) / d_x, and the prediction follows it.  On
    the segment (2.2, 3.1)-(13.6, 9.7), red to blue, the pixel that column 7 produces (row
    floor(3.1 + 0.579 * 5.3) = 6) has both colours inside its bound."""
    ctx = Context(16, 16)
    ctx.glDisable(gl.GL_DITHER)
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    a, b = np.array([2.2, 3.1]), np.array([13.6, 9.7])
    ctx.glBegin(gl.GL_LINES)
    for colour, (x, y) in (((1, 0, 0), a), ((0, 0, 1), b)):
        ctx.glColor3f(*colour)
        ctx.glVertex2f(x / 8 - 1, y / 8 - 1)
    ctx.glEnd()
    image = ctx.glReadPixels(0, 0, 16, 16, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE)
    lo, hi = ctx.pixel_bounds(0, 0, 16, 16)
    centre, d = np.array([7.5, 6.5]), b - a
    assert image[6, 7, :3].any()
    for t in ((centre - a) @ d / (d @ d), (centre[0] - a[0]) / d[0]):
        byte = np.floor(255 * np.array([1 - t, 0, t]) + 0.5)
        assert np.all((lo[6, 7, :3] <= byte) & (byte <= hi[6, 7, :3])), t
    major = (centre[0] - a[0]) / d[0]
    assert np.abs(image[6, 7, :3] - np.floor(255 * np.array([1 - major, 0, major]) + 0.5)).max() <= 1


def test_a_vertex_clipping_makes_keeps_its_colour_inside_the_bound_under_float32_clipping() -> None:
    """§2.12, §2.14.8: the colour of a vertex clipping makes is interpolated at t = d_a / (d_a -
    d_b).  Far from the origin (clip w 3600) a float32 implementation's t, from clip coordinates
    each within their rounding error, may sit far enough from the model's to move a steep colour
    past a bound that took t exact (hard/far-geometry-translated-back on llvmpipe).  Every
    float32 evaluation of the cut, its inputs moved within the stated errors, stays inside the
    widened bound, and some fall outside the unwidened one."""
    from glfixed_ref.clip import clip_line

    u = 2.0**-24
    a = np.array([3000.0, 0.0, 0.0, 3600.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    b = np.array([4200.0, 0.0, 0.0, 3600.5, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0])
    for row in (a, b):
        row[6:10] = 8 * u * np.abs(row[:4])                       # the clip coordinates' error
    widening = (((slice(4, 5), slice(5, 6)),), slice(6, 10))
    exact = clip_line(np.stack([a, b]))[1]
    widened = clip_line(np.stack([a, b]), widening)[1]
    rng = np.random.default_rng(3)
    colours = []
    for _ in range(2000):
        xa, wa, xb, wb = (np.float32(v + rng.uniform(-1, 1) * e)
                          for v, e in ((a[0], a[6]), (a[3], a[9]), (b[0], b[6]), (b[3], b[9])))
        da, db = wa - xa, wb - xb
        t = da / (da - db)                                        # float32 throughout
        colours.append(float(np.float32(0.0) + t * np.float32(1.0)))
    colours = np.array(colours)
    assert np.all((widened[4] <= colours) & (colours <= widened[5]))
    assert np.any((colours < exact[4]) | (colours > exact[5]))


@pytest.mark.parametrize("mode, n", [(gl.GL_POINTS, 1), (gl.GL_LINES, 2), (gl.GL_TRIANGLES, 3), (gl.GL_QUADS, 4)])
@pytest.mark.parametrize("shade", [gl.GL_SMOOTH, gl.GL_FLAT])
def test_feedback_of_one_draw_is_that_of_a_draw_per_primitive(mode: int, n: int, shade: int) -> None:
    """§5.3 writes a draw's primitives in order.  The pipeline writes those that need no clipping
    together and the rest (here, those reaching outside the view volume) one by one between
    them: one draw of many primitives must give the feedback buffer, and the vertex records,
    that a draw per primitive gives (of which each is the only one of its draw)."""
    rng = np.random.default_rng(7 + n)
    count = 40
    centres = rng.uniform(-1.3, 1.3, (count, 1, 2))          # some reach outside the volume
    offsets = rng.uniform(-0.3, 0.3, (count, n, 2))
    if n == 4:     # convex quads, either winding: corners of a rotated rectangle
        angle = rng.uniform(0, np.pi, (count, 1))
        corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * 0.2
        cos, sin = np.cos(angle)[..., None], np.sin(angle)[..., None]
        offsets = np.concatenate([cos * corners[None, :, :1] - sin * corners[None, :, 1:],
                                  sin * corners[None, :, :1] + cos * corners[None, :, 1:]], axis=2)
        offsets[::2] = offsets[::2, ::-1]
    xy = (centres + offsets).reshape(-1, 2)
    positions = np.hstack([xy, rng.uniform(-0.5, 0.5, (len(xy), 1))]).astype(np.float32)
    normals = rng.normal(size=(len(xy), 3)).astype(np.float32)

    def context() -> Context:
        ctx = Context(32, 32)
        ctx.glEnable(gl.GL_LIGHTING)
        ctx.glEnable(gl.GL_LIGHT0)
        ctx.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, (0.3, 0.5, 1.0, 0.0))
        ctx.glLightModeli(gl.GL_LIGHT_MODEL_TWO_SIDE, 1)
        ctx.glMaterialfv(gl.GL_BACK, gl.GL_DIFFUSE, (0.2, 0.9, 0.4, 1.0))
        ctx.glEnable(gl.GL_CULL_FACE)
        ctx.glCullFace(gl.GL_FRONT)
        ctx.glShadeModel(shade)
        ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
        ctx.glEnableClientState(gl.GL_NORMAL_ARRAY)
        ctx.glVertexPointer(3, gl.GL_FLOAT, 0, positions)
        ctx.glNormalPointer(gl.GL_FLOAT, 0, normals)
        return ctx

    one, each = context(), context()
    whole = feedback(one, lambda c: c.glDrawArrays(mode, 0, len(xy)), size=1 << 16)
    apart = feedback(each, lambda c: [c.glDrawArrays(mode, n * k, n) for k in range(count)], size=1 << 16)
    assert len(whole) == len(apart) > 0
    assert 0 < sum(len(v) for _, v in whole) < count * n or mode == gl.GL_POINTS   # some culled or clipped
    for (token, values), (other_token, other_values) in zip(whole, apart):
        assert token == other_token and np.array_equal(values, other_values)
    fields = ("lo", "hi", "reasons", "unflat", "unflat_lo", "unflat_hi", "droppable", "opposite_lo",
              "opposite_hi", "opposite_unflat_lo", "opposite_unflat_hi", "flat")
    records, apart_records = one.feedback_records(), each.feedback_records()
    assert len(records) == len(apart_records) == sum(len(v) for _, v in whole)
    for record, other in zip(records, apart_records):
        assert (record.batch_vertex is None) == (other.batch_vertex is None)
        if record.batch_vertex is not None:
            assert record.batch_vertex % n == other.batch_vertex
        for name in fields:
            a, b = getattr(record, name), getattr(other, name)
            assert (a is None and b is None) or np.array_equal(a, b), name


@pytest.mark.parametrize("mode", [gl.GL_TRIANGLES, gl.GL_TRIANGLE_STRIP, gl.GL_QUADS])
def test_drawing_elements_that_repeat_is_drawing_their_vertices(mode: int) -> None:
    """§2.8: glDrawElements is glArrayElement of each index in turn, so a mesh whose triangles
    share vertices (each lit once by the model) draws what glDrawArrays of the same vertices
    written out one a corner draws: the same image, bounds and reasons, with two-sided lighting,
    FLAT and SMOOTH, some triangles reaching outside the view volume."""
    from conformance import frames
    points, indices = frames.sphere(300)
    if mode == gl.GL_QUADS:         # each pair of triangles (a, a+1, b), (a+1, b+1, b): the quad a, a+1, b+1, b
        pairs = indices.reshape(-1, 6)
        indices = np.stack([pairs[:, 0], pairs[:, 1], pairs[:, 4], pairs[:, 2]], axis=1).reshape(-1)
    elif mode == gl.GL_TRIANGLE_STRIP:
        indices = np.arange(len(points), dtype=np.uint32)[::-1].repeat(2)[:200]
    for shade in (gl.GL_SMOOTH, gl.GL_FLAT):
        images = []
        for elements in (True, False):
            ctx = Context(48, 48)
            for name, *args in frames.setup("smooth"):
                getattr(ctx, name)(*args)
            ctx.glShadeModel(shade)
            # Partly outside the view volume (so llvmpipe's profile splits the quads of both draws
            # from v1, Rasterizer.quad_from_v1).
            ctx.glTranslatef(0.5, 0.0, 0.6)
            ctx.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
            ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
            ctx.glEnableClientState(gl.GL_NORMAL_ARRAY)
            if elements:
                ctx.glVertexPointer(3, gl.GL_FLOAT, 0, points)
                ctx.glNormalPointer(gl.GL_FLOAT, 0, points)
                ctx.glDrawElements(mode, len(indices), gl.GL_UNSIGNED_INT, indices)
            else:
                corners = np.ascontiguousarray(points[indices])
                ctx.glVertexPointer(3, gl.GL_FLOAT, 0, corners)
                ctx.glNormalPointer(gl.GL_FLOAT, 0, corners)
                ctx.glDrawArrays(mode, 0, len(indices))
            assert ctx.glGetError() == gl.GL_NO_ERROR
            images.append((ctx.glReadPixels(0, 0, 48, 48, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE),
                           *ctx.pixel_bounds(0, 0, 48, 48), ctx.pixel_reasons(0, 0, 48, 48)))
        assert np.count_nonzero(images[0][0][..., :3] != 25) > 100            # the sphere is drawn
        for shared, written_out in zip(*images):
            assert np.array_equal(shared, written_out)


def test_a_glbegin_vertex_repeated_bitwise_is_lit_once_and_any_other_apart() -> None:
    """``Batch.distinct``: a glBegin/glEnd's vertices are one where position, normal, colour,
    both materials and the unspecified values are bitwise the same (transformation and lighting
    make the same of them); a vertex that differs in any of them, or only in the sign of a zero,
    stays a vertex of its own."""
    from glfixed_ref.pipeline import Batch
    from glfixed_ref.state import Material

    red, green = Material(), Material().with_param("glMaterialfv", gl.GL_DIFFUSE, [0.0, 1.0, 0.0, 1.0])
    batch = Batch(gl.GL_TRIANGLES)
    normal, colour = np.array([0.0, 0.0, 1.0]), np.array([1.0, 1.0, 1.0, 1.0])
    at = [np.array([x, 0.0, 0.0, 1.0]) for x in (0.0, 1.0, -0.0)]
    rows = [(at[0], normal, colour, red), (at[1], normal, colour, red), (at[0], normal, colour, red),  # 0 1 0
            (at[2], normal, colour, red),                                                              # -0.0
            (at[0], np.array([0.0, 1.0, 0.0]), colour, red), (at[0], normal, colour * 0.5, red),         # normal, colour
            (at[0], normal, colour, green), (at[1], normal, colour, red), (at[0], normal, colour, red)]  # material
    for position, n, c, material in rows:
        batch.add(position, n, c, (material, Material()))
    vertices, shared = batch.distinct()
    assert shared is not None and len(vertices.positions) == 6
    assert shared[0] == shared[2] == shared[8] and shared[1] == shared[7]
    assert len(set(shared[[0, 1, 3, 4, 5, 6]].tolist())) == 6
    assert np.array_equal(vertices.take(shared).front.diffuse, batch.vertices().front.diffuse)


def test_a_clipped_triangle_on_a_guard_band_profile_admits_the_driver_s_own_vertices() -> None:
    """swiftshader rasterizes a triangle the view volume cuts in x from its own vertices, snapped
    to 1/16 px (its profile's guard_band).  The triangle (-1, -1), (1.5075, -1), (-1, 1) (window
    (0, 0), (10.03, 0), (0, 8) in an 8 x 8 window) is clipped at x = 8 by the model; the driver
    snaps v1 to x = 10 (160.48 sixteenths -> 160).  Red is 1 at v1 only: at centre (x, 0.5) red is
    lambda_1 = x / 10 under the driver's snapping, as exact fractions."""
    ctx = Context(8, 8, rasterizer="swiftshader")
    ctx.glClear(gl.GL_COLOR_BUFFER_BIT)
    ctx.glShadeModel(gl.GL_SMOOTH)
    ctx.glBegin(gl.GL_TRIANGLES)
    for x, y, red in ((-1.0, -1.0, 0.0), (1.5075, -1.0, 1.0), (-1.0, 1.0, 0.0)):
        ctx.glColor4f(red, 0.0, 0.0, 1.0)
        ctx.glVertex2f(x, y)
    ctx.glEnd()
    lo, hi = ctx.pixel_bounds(0, 0, 8, 1)
    for i in range(7):
        driver = round(255 * Fraction(2 * i + 1, 2) / 10)
        assert lo[0, i, 0] <= driver <= hi[0, i, 0], (i, driver, lo[0, i, 0], hi[0, i, 0])
    # Where the model's own 6.5 / 10.03 (165.25) and the driver's 6.5 / 10 (165.75) round apart.
    assert round(255 * Fraction(650, 1003)) == 165 and round(255 * Fraction(13, 20)) == 166


#: Clip coordinates that test the vertex kernels' edge cases: on the planes, outside each, w of
#: 0 and -0, negative w, infinities and NaN.
EDGE_CLIPS = np.array([[0.5, -0.5, 0.25, 1.0], [1.0, -1.0, 1.0, 1.0], [1.0000001, 0, 0, 1.0], [0, 0, -1.5, 1.0],
                       [0.3, 0.2, 0.1, 0.0], [0.3, 0.2, 0.1, -0.0], [0.0, 0.0, 0.0, 0.0], [-0.3, 0.2, 0.1, -0.5],
                       [np.inf, 0, 0, 1.0], [0, 0, 0, np.inf], [np.nan, 0, 0, 1.0], [0, 0, 0, np.nan],
                       [1e300, -1e300, 1e-308, 2.0]])


def _engines_agree(answers: Callable[[], list[np.ndarray]], monkeypatch: pytest.MonkeyPatch, kernel_module: object,
                   minimum: int, engine_module: object) -> list[np.ndarray]:
    """Asserts the numba engine's ``answers()``, whole and with ``kernel_module.ROWS_MINIMUM`` set
    to ``minimum`` (cut into every thread's range), each bitwise the numpy engine's
    (``engine_module.numba_imports`` False); returns the numba engine's whole answers."""
    kernel = answers()
    monkeypatch.setattr(kernel_module, "ROWS_MINIMUM", minimum)
    cut = answers()
    monkeypatch.setattr(engine_module, "numba_imports", lambda: False)
    numpy_answer = answers()
    assert len(kernel) == len(cut) == len(numpy_answer)
    for got, expected in [*zip(kernel, numpy_answer), *zip(cut, numpy_answer)]:
        assert got.dtype == expected.dtype and got.shape == expected.shape
        assert np.array_equal(got.view(np.uint8), expected.view(np.uint8))
    return kernel


def test_the_vertex_kernels_are_the_numpy_passes(monkeypatch: pytest.MonkeyPatch) -> None:
    """The numba engine of the view-volume test and the window coordinates (``vertex_kernel``:
    ``Pipeline.viewport``'s one pass, and ``Pipeline.window``) gives, bitwise, what the numpy
    passes give, whole or cut into ranges: random clip coordinates, in and out of the volume, and
    the edge cases, under a viewport and depth range that are not the defaults."""
    pytest.importorskip("numba")
    from glfixed_ref import pipeline, vertex_kernel

    rng = np.random.default_rng(16)
    clip = np.vstack([rng.normal(scale=1.5, size=(500, 4)), EDGE_CLIPS])
    ctx = Context(40, 30)
    ctx.glViewport(3, -5, 37, 21)
    ctx.glDepthRange(0.25, 0.9)
    kernel = _engines_agree(lambda: [*ctx.pipeline.viewport(clip), ctx.pipeline.window(clip)], monkeypatch,
                            vertex_kernel, 7, pipeline)
    inside, _, usable, _ = kernel
    assert 0 < np.count_nonzero(usable) < np.count_nonzero(inside) < len(clip)


@pytest.mark.parametrize("precision", ["float64", "float32"])
@pytest.mark.parametrize("kind", sorted(VERTEX_SIZE))
def test_the_feedback_kernel_writes_what_numpy_writes(kind: int, precision: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """The numba engine of feedback's buffer write (``feedback_kernel``), with the vertex kernels,
    writes, bitwise, the buffer the numpy path writes, and the same records (float64 and float32
    colours): points, line strips
    and loops (reset tokens), two-sided triangles facing both ways under GL_FLAT, and quads, some
    vertices outside the view volume or at w = 0; and a buffer that ends inside a primitive; the
    kernels whole and cut into ranges."""
    pytest.importorskip("numba")
    from conformance import frames
    from glfixed_ref import feedback as feedback_module
    from glfixed_ref import pipeline

    rng = np.random.default_rng(kind)
    points = rng.uniform(-1.2, 1.2, (60, 4)).astype(np.float32)
    points[:, 3] = rng.choice([1.0, 1.0, 0.5, 0.0], size=60)
    normals = rng.normal(size=(60, 3)).astype(np.float32)

    def run(size: int) -> tuple[np.ndarray, int, list]:
        ctx = Context(16, 12, precision=precision)
        for name, *args in frames.setup("smooth"):
            getattr(ctx, name)(*args)
        ctx.glShadeModel(gl.GL_FLAT)
        ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
        ctx.glEnableClientState(gl.GL_NORMAL_ARRAY)
        ctx.glVertexPointer(4, gl.GL_FLOAT, 0, points)
        ctx.glNormalPointer(gl.GL_FLOAT, 0, normals)
        buffer = ctx.glFeedbackBuffer(size, kind)
        ctx.glRenderMode(gl.GL_FEEDBACK)
        for mode in (gl.GL_POINTS, gl.GL_LINE_STRIP, gl.GL_LINE_LOOP, gl.GL_LINES, gl.GL_TRIANGLES, gl.GL_QUADS):
            ctx.glDrawArrays(mode, 0, 60)
        count = ctx.glRenderMode(gl.GL_RENDER)
        return buffer.copy(), count, ctx.feedback_records()

    from glfixed_ref import feedback_kernel, vertex_kernel
    kernel = [run(size) for size in (1 << 14, 301)]
    monkeypatch.setattr(feedback_kernel, "PRIMITIVES_MINIMUM", 5)     # cut into every thread's range
    monkeypatch.setattr(vertex_kernel, "ROWS_MINIMUM", 7)
    kernel += [run(size) for size in (1 << 14, 301)]
    for module in (pipeline, feedback_module):
        monkeypatch.setattr(module, "numba_imports", lambda: False)
    for (buffer, count, records), (numpy_buffer, numpy_count, numpy_records) in zip(kernel, [run(1 << 14), run(301)] * 2):
        assert count == numpy_count and np.array_equal(buffer.view(np.uint32), numpy_buffer.view(np.uint32))
        assert len(records) == len(numpy_records)
        for record, other in zip(records, numpy_records):
            assert (record is None) == (other is None)
            assert record is None or (record.batch_vertex == other.batch_vertex and np.array_equal(record.lo, other.lo)
                                      and np.array_equal(record.hi, other.hi) and record.reasons == other.reasons)
    assert kernel[0][1] > 1000 and kernel[1][1] == -1


def test_products_a_block_of_rows_at_a_time_are_the_whole_product() -> None:
    """``matrix.transformed`` (products of PRODUCT_ROWS rows, each on the calling thread) gives,
    bitwise, the whole product ``rows @ M.T``: 4 x 4 and 3 x 3 matrices, row counts around the
    blocks' ends (a block of one row would differ: numpy takes it as a vector), coordinates over
    twenty orders of magnitude, float32 rows; and the eye normals (``matrix.normal_rows``, with
    and without GL_NORMALIZE and GL_RESCALE_NORMAL) a block at a time, those of the whole."""
    from glfixed_ref import matrix

    rng = np.random.default_rng(11)
    block = matrix.PRODUCT_ROWS
    for count in (0, 1, 2, 5, 63, 64, block - 3, block, block + 1, block + 2, block + 63, block + 64,
                  2 * block + 1, 2 * block + 7, 100_003):
        for k in (4, 3):
            rows = rng.normal(size=(count, k)) * 10.0 ** rng.integers(-10, 10, size=(count, 1))
            m = rng.normal(size=(k, k))
            for given in (rows, rows.astype(np.float32)):
                got, whole = matrix.transformed(given, m), given @ m.T
                assert got.dtype == whole.dtype and np.array_equal(got.view(np.uint64), whole.view(np.uint64))
        # The eye normals (§2.11.3) a block at a time (``Pipeline.transform``): those of the whole.
        normals, modelview = rows[:, :3] if k == 4 else rows, rng.normal(size=(4, 4))
        for normalize, rescale in itertools.product((False, True), repeat=2):
            whole, got, inverse_t = np.empty((count, 3)), np.empty((count, 3)), matrix.normal_matrix(modelview)
            matrix.normal_rows(normals, inverse_t, normalize, rescale, whole)
            for start, end in matrix.blocks(count):
                matrix.normal_rows(normals[start:end], inverse_t, normalize, rescale, got[start:end])
            assert np.array_equal(got.view(np.uint64), whole.view(np.uint64))


def test_the_transform_kernel_is_numpys_products(monkeypatch: pytest.MonkeyPatch) -> None:
    """``Pipeline.transform`` by the numba engine (``transform_kernel``) gives, bitwise, the eye and
    clip coordinates and eye normals numpy's products give (``matrix.in_blocks``), with and
    without GL_NORMALIZE and GL_RESCALE_NORMAL, for rows over the whole range of exponents with
    zeros of both signs, subnormals, infinities and NaN, whole and cut into ranges, and for a
    normal broadcast to every vertex (which numpy multiplies in a loop of its own); and
    ``matches_blas`` says no for products summed in another order."""
    pytest.importorskip("numba")
    from glfixed_ref import pipeline, transform_kernel
    from glfixed_ref.pipeline import Vertices

    assert transform_kernel.matches_blas(), "this machine's BLAS sums as the module docstring says"
    rng = np.random.default_rng(2)
    count = 3000
    positions = rng.normal(size=(count, 4)) * 10.0 ** rng.integers(-200, 200, size=(count, 4))
    normals = rng.normal(size=(count, 3)) * 10.0 ** rng.integers(-200, 200, size=(count, 3))
    special = np.array([0.0, -0.0, 5e-324, -1e-310, np.inf, -np.inf, np.nan])
    for rows in (positions, normals):
        chosen = rng.random(rows.shape) < 0.05
        rows[chosen] = rng.choice(special, size=int(chosen.sum()))
        rows[:500] = rng.choice(special[:4], size=(500, rows.shape[1]))      # products round to zeros of either sign
    ctx = Context(8, 8)
    ctx.glMatrixMode(gl.GL_MODELVIEW)
    ctx.glLoadMatrixd(rng.normal(size=16))
    ctx.glMatrixMode(gl.GL_PROJECTION)
    ctx.glLoadMatrixd(rng.normal(size=16))
    ctx.glEnable(gl.GL_LIGHTING)

    def answers() -> list[np.ndarray]:
        out = []
        for given in (normals, np.broadcast_to(normals[0], normals.shape)):
            vertices = Vertices(positions, given, np.zeros((count, 4)), None, None, np.zeros(count, np.int64))  # type: ignore[arg-type]
            for switches in ((), (gl.GL_NORMALIZE,), (gl.GL_RESCALE_NORMAL,)):
                for cap in switches:
                    ctx.glEnable(cap)
                t = ctx.pipeline.transform(vertices)
                assert t.normals is not None
                out += [t.eye, t.clip, t.normals]
                for cap in switches:
                    ctx.glDisable(cap)
        return out

    _engines_agree(answers, monkeypatch, transform_kernel, 7, pipeline)

    def another_order(rows: np.ndarray, matrix: np.ndarray, out: np.ndarray) -> None:
        out[...] = np.einsum("ij,kj->ki", matrix, rows)      # no fused multiply-adds
    monkeypatch.setattr(transform_kernel, "_products", another_order)
    assert not transform_kernel.matches_blas.__wrapped__()


@pytest.mark.parametrize("gl_type", [gl.GL_FLOAT, gl.GL_DOUBLE])
def test_the_array_kernel_reads_what_numpy_reads(gl_type: int, monkeypatch: pytest.MonkeyPatch) -> None:
    """The numba engine of a draw's reading of float client arrays (``array_kernel``) gives,
    bitwise, the positions and normals numpy's columns give: 2, 3 and 4 coordinates, packed and
    strided arrays, glDrawArrays from an offset and glDrawElements, infinities and NaN among the
    values, whole and cut into ranges."""
    pytest.importorskip("numba")
    from glfixed_ref import array_kernel, context

    rng = np.random.default_rng(9)
    dtype = np.float32 if gl_type == gl.GL_FLOAT else np.float64
    data = rng.normal(size=(40, 6)).astype(dtype) * 1e3
    data[3, 1], data[7, 0], data[9, 2] = np.nan, np.inf, -0.0
    captured: list[tuple[np.ndarray, np.ndarray]] = []

    def reads() -> list[np.ndarray]:
        out = []
        for size in (2, 3, 4):
            for stride in (0, 6 * data.itemsize):
                ctx = Context(4, 4)
                ctx.pipeline.run = lambda batch: captured.append((batch.vertices().positions, batch.vertices().normals))  # type: ignore[method-assign]
                ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
                ctx.glEnableClientState(gl.GL_NORMAL_ARRAY)
                ctx.glVertexPointer(size, gl_type, stride, data if stride else np.ascontiguousarray(data[:, :size]))
                ctx.glNormalPointer(gl_type, stride, data.reshape(-1)[3:] if stride else np.ascontiguousarray(data[:, 3:]))
                assert ctx.glGetError() == gl.GL_NO_ERROR
                ctx.glDrawArrays(gl.GL_POINTS, 5, 30)
                ctx.glDrawElements(gl.GL_POINTS, 6, gl.GL_UNSIGNED_INT, [9, 3, 3, 0, 7, 38])
                assert ctx.glGetError() == gl.GL_NO_ERROR
                out += [array for pair in captured for array in pair]
                captured.clear()
        return out

    kernel = _engines_agree(reads, monkeypatch, array_kernel, 4, context)
    assert len(kernel) == 24 and all(array.dtype == np.float64 for array in kernel)
