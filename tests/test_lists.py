"""Display lists against GL 1.5 §5.4 (and §2.6.3 for what is allowed between glBegin and glEnd).

Every expected value is worked out by hand from the spec: the state a command sets, the window
coordinates of a vertex under an identity projection (x_w = (x + 1) · width / 2, §2.11.1), the
names glCallLists forms (base + offset), and the errors §5.4 names; nothing is read off the
model's own output.
"""

from __future__ import annotations

import numpy as np
import pytest

import glfixed_ref as gl
from glfixed_ref import Context


def color(ctx: Context) -> list[float]:
    return ctx.glGetFloatv(gl.GL_CURRENT_COLOR).tolist()


def list_state(ctx: Context) -> list[int]:
    """GL_LIST_INDEX, GL_LIST_MODE, GL_LIST_BASE."""
    return [int(ctx.glGetIntegerv(p)) for p in (gl.GL_LIST_INDEX, gl.GL_LIST_MODE, gl.GL_LIST_BASE)]


def define(ctx: Context, name: int, *calls: tuple, mode: int = gl.GL_COMPILE) -> None:
    """glNewList(name, mode), each call (entry point name, arguments...), glEndList."""
    ctx.glNewList(name, mode)
    for entry, *args in calls:
        getattr(ctx, entry)(*args)
    ctx.glEndList()


def feedback_x(ctx: Context, draw) -> list[float]:
    """The window x of every vertex ``draw()`` returns in GL_3D feedback (§5.3: a polygon token,
    its vertex count, then x, y, z per vertex)."""
    buf = ctx.glFeedbackBuffer(256, gl.GL_3D)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    draw()
    n = ctx.glRenderMode(gl.GL_RENDER)
    values, xs, i = buf[:n].tolist(), [], 0
    while i < len(values):
        assert values[i] == gl.GL_POLYGON_TOKEN
        count = int(values[i + 1])
        xs += [values[i + 2 + 3 * k] for k in range(count)]
        i += 2 + 3 * count
    return xs


# -- compiling and executing ------------------------------------------------------------------

def test_compile_stores_without_executing() -> None:
    """GL_COMPILE: "commands are merely compiled"; the list's glColor takes effect at glCallList."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glColor3f", 1.0, 0.0, 0.0))
    assert color(ctx) == [1.0, 1.0, 1.0, 1.0]
    ctx.glColor3f(0.0, 0.0, 1.0)
    ctx.glCallList(1)
    assert color(ctx) == [1.0, 0.0, 0.0, 1.0]
    assert ctx.glGetError() == gl.GL_NO_ERROR


def test_compile_and_execute_does_both() -> None:
    """GL_COMPILE_AND_EXECUTE: the commands are executed as they are compiled, and again when called."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glColor3f", 0.0, 1.0, 0.0), mode=gl.GL_COMPILE_AND_EXECUTE)
    assert color(ctx) == [0.0, 1.0, 0.0, 1.0]
    ctx.glColor3f(0.0, 0.0, 1.0)
    ctx.glCallList(1)
    assert color(ctx) == [0.0, 1.0, 0.0, 1.0]


def test_state_changes_of_a_list_remain_and_accumulate() -> None:
    """GL state is not saved across glCallList: a list's glTranslatef applies once per call."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glTranslatef", 0.25, 0.0, 0.0))
    ctx.glCallList(1)
    ctx.glCallList(1)
    assert ctx.glGetFloatv(gl.GL_MODELVIEW_MATRIX)[3, 0] == pytest.approx(0.5)


def test_geometry_in_a_list_drawn_under_two_modelviews() -> None:
    """A triangle compiled once, called under the identity and after glTranslatef(0.5, 0, 0):
    on an 8-pixel-wide viewport x_w = (x + 1) · 4, so x = 0, 0.5 give 4, 6 and then 6, 8."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glBegin", gl.GL_TRIANGLES), ("glVertex2f", 0.0, 0.0), ("glVertex2f", 0.5, 0.0),
           ("glVertex2f", 0.0, 0.5), ("glEnd",))

    def draw() -> None:
        ctx.glCallList(1)
        ctx.glTranslatef(0.5, 0.0, 0.0)
        ctx.glCallList(1)
    assert feedback_x(ctx, draw) == [4.0, 6.0, 4.0, 6.0, 8.0, 6.0]


def test_material_in_a_list_is_set_when_called() -> None:
    """glMaterialfv compiled into a list changes the material only when the list executes."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glMaterialfv", gl.GL_FRONT, gl.GL_DIFFUSE, [0.5, 0.25, 0.125, 1.0]))
    assert ctx.glGetMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE).tolist() == pytest.approx([0.8, 0.8, 0.8, 1.0])
    ctx.glCallList(1)
    assert ctx.glGetMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE).tolist() == [0.5, 0.25, 0.125, 1.0]


def test_arguments_are_taken_when_compiled() -> None:
    """§5.4: "pointers which are passed as arguments to commands are dereferenced when the
    command is issued": changing the array after compiling does not change the list."""
    ctx = Context(8, 8)
    values = np.array([0.25, 0.5, 0.75, 1.0], dtype=np.float32)
    define(ctx, 1, ("glColor4fv", values))
    values[:] = 0.0
    ctx.glCallList(1)
    assert color(ctx) == [0.25, 0.5, 0.75, 1.0]


# -- commands executed immediately ------------------------------------------------------------

def test_not_compiled_commands_execute_at_once_and_stay_out_of_the_list() -> None:
    """§5.4's commands that "are not compiled into the display list but are executed
    immediately": glGenLists, glIsList, glIsEnabled, glGet*, glEnableClientState,
    glVertexPointer, glFeedbackBuffer, glRenderMode answer during GL_COMPILE, and calling the
    list later does not perform them again."""
    ctx = Context(8, 8)
    ctx.glNewList(10, gl.GL_COMPILE)
    assert ctx.glGenLists(2) == 1
    assert ctx.glIsList(1) and not ctx.glIsList(10)      # list 10 exists only after glEndList
    ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
    assert ctx.glIsEnabled(gl.GL_VERTEX_ARRAY)
    ctx.glVertexPointer(2, gl.GL_FLOAT, 0, [0.0, 0.0])
    assert list_state(ctx) == [10, gl.GL_COMPILE, 0]
    ctx.glFeedbackBuffer(16, gl.GL_2D)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    assert int(ctx.glGetIntegerv(gl.GL_RENDER_MODE)) == gl.GL_FEEDBACK
    ctx.glRenderMode(gl.GL_RENDER)
    ctx.glEndList()
    ctx.glDisableClientState(gl.GL_VERTEX_ARRAY)
    ctx.glCallList(10)
    assert not ctx.glIsEnabled(gl.GL_VERTEX_ARRAY)
    assert ctx.lists.lists[10] == ()
    assert ctx.glGetError() == gl.GL_NO_ERROR


def test_delete_lists_inside_a_definition_executes_at_once() -> None:
    """glDeleteLists is not compiled: list 1 is gone at once, and calling list 2 deletes nothing."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glColor3f", 1.0, 0.0, 0.0))
    define(ctx, 2, ("glDeleteLists", 1, 1))
    assert not ctx.glIsList(1)
    define(ctx, 1, ("glColor3f", 1.0, 0.0, 0.0))
    ctx.glCallList(2)
    assert ctx.glIsList(1)


def test_array_draws_read_the_arrays_when_compiled() -> None:
    """§5.4: "Vertex array pointers are dereferenced when the commands ArrayElement, DrawArrays,
    DrawElements ... are accumulated into a display list": after the array is overwritten and
    disabled, the list still draws the compiled vertices (x = 0, 0.5, 0 give x_w = 4, 6, 4)."""
    ctx = Context(8, 8)
    vertices = np.array([[0.0, 0.0], [0.5, 0.0], [0.0, 0.5]], dtype=np.float32)
    ctx.glVertexPointer(2, gl.GL_FLOAT, 0, vertices)
    ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
    define(ctx, 1, ("glDrawArrays", gl.GL_TRIANGLES, 0, 3))
    define(ctx, 2, ("glDrawElements", gl.GL_TRIANGLES, 3, gl.GL_UNSIGNED_BYTE, [2, 1, 0]))
    define(ctx, 3, ("glBegin", gl.GL_TRIANGLES), ("glArrayElement", 1), ("glArrayElement", 0),
           ("glArrayElement", 2), ("glEnd",))
    vertices[:] = -1.0
    ctx.glDisableClientState(gl.GL_VERTEX_ARRAY)
    assert feedback_x(ctx, lambda: ctx.glCallList(1)) == [4.0, 6.0, 4.0]
    assert feedback_x(ctx, lambda: ctx.glCallList(2)) == [4.0, 6.0, 4.0]
    assert feedback_x(ctx, lambda: ctx.glCallList(3)) == [6.0, 4.0, 4.0]
    assert not ctx.glIsEnabled(gl.GL_VERTEX_ARRAY)      # the client state is back as it was


# -- errors -----------------------------------------------------------------------------------

def test_errors_of_compiled_commands_come_when_the_list_executes() -> None:
    """A display list is a group of commands and arguments: GL_COMPILE records
    glLightf(GL_SPOT_CUTOFF, 91) without an error; each execution gives GL_INVALID_VALUE and
    leaves the cutoff at 180, and the next command of the list still executes."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glLightf", gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 91.0), ("glColor3f", 0.0, 1.0, 0.0))
    assert ctx.glGetError() == gl.GL_NO_ERROR
    ctx.glCallList(1)
    assert ctx.glGetError() == gl.GL_INVALID_VALUE
    assert ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF) == 180.0
    assert color(ctx) == [0.0, 1.0, 0.0, 1.0]
    ctx.glCallList(1)
    assert ctx.glGetError() == gl.GL_INVALID_VALUE


def test_compile_and_execute_errors_both_times() -> None:
    """GL_COMPILE_AND_EXECUTE executes the bad glEnable at once (GL_INVALID_ENUM) and again when called."""
    ctx = Context(8, 8)
    ctx.glNewList(1, gl.GL_COMPILE_AND_EXECUTE)
    ctx.glEnable(0x9999)
    assert ctx.glGetError() == gl.GL_INVALID_ENUM
    ctx.glEndList()
    assert ctx.glGetError() == gl.GL_NO_ERROR
    ctx.glCallList(1)
    assert ctx.glGetError() == gl.GL_INVALID_ENUM


@pytest.mark.parametrize("call, code", [
    (lambda ctx: ctx.glNewList(0, gl.GL_COMPILE), gl.GL_INVALID_VALUE),
    (lambda ctx: ctx.glNewList(1, gl.GL_RENDER), gl.GL_INVALID_ENUM),
    (lambda ctx: ctx.glEndList(), gl.GL_INVALID_OPERATION),
    (lambda ctx: ctx.glGenLists(-1), gl.GL_INVALID_VALUE),
    (lambda ctx: ctx.glDeleteLists(1, -1), gl.GL_INVALID_VALUE),
    (lambda ctx: ctx.glCallLists(-1, gl.GL_UNSIGNED_BYTE, [1]), gl.GL_INVALID_VALUE),
    (lambda ctx: ctx.glCallLists(1, gl.GL_DOUBLE, [1]), gl.GL_INVALID_ENUM),
])
def test_the_list_commands_errors(call, code) -> None:
    """§5.4's errors of the list commands, each leaving the lists and their state unchanged."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glColor3f", 1.0, 0.0, 0.0))
    call(ctx)
    assert ctx.glGetError() == code
    assert list_state(ctx) == [0, 0, 0]
    assert ctx.glIsList(1) and not ctx.glIsList(2)
    assert color(ctx) == [1.0, 1.0, 1.0, 1.0]


def test_new_list_inside_a_definition() -> None:
    """glNewList while a list is being defined: GL_INVALID_OPERATION, the first definition goes on."""
    ctx = Context(8, 8)
    ctx.glNewList(1, gl.GL_COMPILE)
    ctx.glNewList(2, gl.GL_COMPILE_AND_EXECUTE)
    assert ctx.glGetError() == gl.GL_INVALID_OPERATION
    assert list_state(ctx) == [1, gl.GL_COMPILE, 0]
    ctx.glColor3f(1.0, 0.0, 0.0)
    ctx.glEndList()
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert ctx.glIsList(1) and not ctx.glIsList(2)
    assert color(ctx) == [1.0, 1.0, 1.0, 1.0]


@pytest.mark.parametrize("entry, args", [("glNewList", (1, gl.GL_COMPILE)), ("glEndList", ()),
                                         ("glGenLists", (1,)), ("glDeleteLists", (1, 1)),
                                         ("glIsList", (1,)), ("glListBase", (5,))])
def test_list_commands_between_begin_and_end(entry, args) -> None:
    """§2.6.3 allows only CallList and CallLists of the list commands between glBegin and glEnd."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glColor3f", 1.0, 0.0, 0.0))
    ctx.glBegin(gl.GL_TRIANGLES)
    getattr(ctx, entry)(*args)
    ctx.glEnd()
    assert ctx.glGetError() == gl.GL_INVALID_OPERATION
    assert list_state(ctx) == [0, 0, 0]
    assert ctx.glIsList(1) and not ctx.glIsList(2)


def test_call_list_between_begin_and_end() -> None:
    """glCallList is allowed there; the list's commands are checked as they execute: its
    glMaterialfv is allowed, its glLightf is GL_INVALID_OPERATION (§2.6.3)."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glMaterialfv", gl.GL_FRONT, gl.GL_DIFFUSE, [0.5, 0.25, 0.125, 1.0]))
    define(ctx, 2, ("glLightf", gl.GL_LIGHT0, gl.GL_SPOT_EXPONENT, 3.0))
    ctx.glBegin(gl.GL_TRIANGLES)
    ctx.glCallList(1)
    ctx.glEnd()
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert ctx.glGetMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE).tolist() == [0.5, 0.25, 0.125, 1.0]
    ctx.glBegin(gl.GL_TRIANGLES)
    ctx.glCallList(2)
    ctx.glEnd()
    assert ctx.glGetError() == gl.GL_INVALID_OPERATION
    assert ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_SPOT_EXPONENT) == 0.0


# -- names, replacement, deletion -------------------------------------------------------------

def test_gen_lists_reserves_empty_lists() -> None:
    """glGenLists(s) returns n with n ... n + s - 1 unused, and makes each an empty list; 0 for s = 0."""
    ctx = Context(8, 8)
    assert ctx.glGenLists(3) == 1
    assert ctx.glGenLists(1) == 4
    assert ctx.glGenLists(0) == 0
    assert all(ctx.glIsList(n) for n in (1, 2, 3, 4)) and not ctx.glIsList(5) and not ctx.glIsList(0)
    ctx.glCallList(2)                      # an empty list: nothing happens
    assert ctx.glGetError() == gl.GL_NO_ERROR


def test_new_list_needs_no_generated_name() -> None:
    """Any name but 0 may be given to glNewList, generated or not."""
    ctx = Context(8, 8)
    define(ctx, 4000, ("glColor3f", 0.0, 0.0, 1.0))
    ctx.glCallList(4000)
    assert color(ctx) == [0.0, 0.0, 1.0, 1.0]


def test_a_list_is_replaced_only_at_end_list() -> None:
    """Redefining list 1: until glEndList the old list is still the one called (the calls given
    in between are compiled, so the call must come from another list executing)."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glColor3f", 1.0, 0.0, 0.0))
    ctx.glNewList(1, gl.GL_COMPILE_AND_EXECUTE)
    ctx.glColor3f(0.0, 1.0, 0.0)
    ctx.glCallList(1)                      # executed too: the old list 1 sets red
    assert color(ctx) == [1.0, 0.0, 0.0, 1.0]
    ctx.glEndList()
    ctx.glColor3f(0.0, 0.0, 1.0)
    ctx.glCallList(1)                      # the new list 1: green, then itself (to the nesting limit)
    assert color(ctx) == [0.0, 1.0, 0.0, 1.0]
    assert ctx.glGetError() == gl.GL_NO_ERROR


def test_deleted_lists_do_nothing_when_called() -> None:
    """glDeleteLists(1, 2) deletes lists 1 and 2 (3 stays); calling a deleted list or a name
    that never was one is ignored, without error; names that are not lists are ignored."""
    ctx = Context(8, 8)
    for n, rgb in ((1, (1.0, 0.0, 0.0)), (2, (0.0, 1.0, 0.0)), (3, (0.0, 0.0, 1.0))):
        define(ctx, n, ("glColor3f", *rgb))
    ctx.glDeleteLists(1, 2)
    ctx.glDeleteLists(100, 50)
    ctx.glCallList(1)
    ctx.glCallList(2)
    ctx.glCallList(77)
    assert color(ctx) == [1.0, 1.0, 1.0, 1.0]
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert [ctx.glIsList(n) for n in (1, 2, 3)] == [False, False, True]
    ctx.glCallList(3)
    assert color(ctx) == [0.0, 0.0, 1.0, 1.0]


# -- nesting and glCallLists ------------------------------------------------------------------

def test_nested_calls() -> None:
    """A list may call another; the callee's definition at execution time is the one used."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glCallList", 2), ("glTranslatef", 1.0, 0.0, 0.0))
    define(ctx, 2, ("glTranslatef", 0.0, 2.0, 0.0))
    ctx.glCallList(1)
    m = ctx.glGetFloatv(gl.GL_MODELVIEW_MATRIX)
    assert (m[3, 0], m[3, 1]) == (1.0, 2.0)


@pytest.mark.parametrize("depth, translated", [(64, 1.0), (65, 0.0)])
def test_nesting_is_bounded_by_max_list_nesting(depth, translated) -> None:
    """GL_MAX_LIST_NESTING is 64 (at least 64, Mesa's 64): a chain of 64 lists, each calling the
    next, executes the last one's glTranslatef; one more level and the deepest call is ignored."""
    ctx = Context(8, 8)
    assert ctx.glGetIntegerv(gl.GL_MAX_LIST_NESTING) == 64
    for n in range(1, depth):
        define(ctx, n, ("glCallList", n + 1))
    define(ctx, depth, ("glTranslatef", 1.0, 0.0, 0.0))
    ctx.glCallList(1)
    assert ctx.glGetFloatv(gl.GL_MODELVIEW_MATRIX)[3, 0] == translated
    assert ctx.glGetError() == gl.GL_NO_ERROR


def test_a_list_calling_itself_stops_at_the_nesting_limit() -> None:
    """A list that calls itself runs 64 times (nesting), then the call is ignored."""
    ctx = Context(8, 8)
    define(ctx, 1, ("glTranslatef", 1.0, 0.0, 0.0), ("glCallList", 1))
    ctx.glCallList(1)
    assert ctx.glGetFloatv(gl.GL_MODELVIEW_MATRIX)[3, 0] == 64.0


def translations(ctx: Context) -> None:
    """Lists 10 ... 13: list 10 + k translates x by 2^k."""
    for k in range(4):
        define(ctx, 10 + k, ("glTranslatef", float(2 ** k), 0.0, 0.0))


@pytest.mark.parametrize("gl_type, offsets", [
    (gl.GL_UNSIGNED_BYTE, [0, 2]), (gl.GL_UNSIGNED_SHORT, [0, 2]), (gl.GL_UNSIGNED_INT, [0, 2]),
    (gl.GL_INT, [0, 2]), (gl.GL_BYTE, [0, 2]), (gl.GL_SHORT, [0, 2]), (gl.GL_FLOAT, [0.0, 2.75]),
    (gl.GL_2_BYTES, [0, 0, 0, 2]), (gl.GL_3_BYTES, [0, 0, 0, 0, 0, 2]),
    (gl.GL_4_BYTES, [0, 0, 0, 0, 0, 0, 0, 2]),
])
def test_call_lists_adds_the_base_to_each_offset(gl_type, offsets) -> None:
    """glListBase(10), glCallLists(2, type, offsets 0 and 2): lists 10 and 12 run, x moves 1 + 4
    (a float offset 2.75 is list 12, as C truncates it)."""
    ctx = Context(8, 8)
    translations(ctx)
    ctx.glListBase(10)
    ctx.glCallLists(2, gl_type, offsets)
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert ctx.glGetFloatv(gl.GL_MODELVIEW_MATRIX)[3, 0] == 5.0


def test_call_lists_negative_offset_and_undefined_names() -> None:
    """GL_INT offset -1 with base 13 names list 12; names that are no list are skipped."""
    ctx = Context(8, 8)
    translations(ctx)
    ctx.glListBase(13)
    ctx.glCallLists(3, gl.GL_INT, [-1, 500, 0])
    assert ctx.glGetFloatv(gl.GL_MODELVIEW_MATRIX)[3, 0] == 4.0 + 8.0


def test_call_lists_compiled_uses_the_base_at_execution() -> None:
    """glCallLists compiled into a list reads GL_LIST_BASE when the list executes; a compiled
    glCallLists(-1, ...) gives its GL_INVALID_VALUE only then."""
    ctx = Context(8, 8)
    translations(ctx)
    define(ctx, 1, ("glCallLists", 1, gl.GL_UNSIGNED_BYTE, [1]))
    define(ctx, 2, ("glCallLists", -1, gl.GL_UNSIGNED_BYTE, [1]))
    assert ctx.glGetError() == gl.GL_NO_ERROR
    ctx.glListBase(12)
    ctx.glCallList(1)                       # list 13: x by 8
    assert ctx.glGetFloatv(gl.GL_MODELVIEW_MATRIX)[3, 0] == 8.0
    ctx.glCallList(2)
    assert ctx.glGetError() == gl.GL_INVALID_VALUE


# -- the list state ---------------------------------------------------------------------------

def test_list_queries() -> None:
    """GL_LIST_INDEX and GL_LIST_MODE name the list being defined, 0 and 0 otherwise; GL_LIST_BASE
    starts at 0 and is set by glListBase (executed when compiled or called, like any command)."""
    ctx = Context(8, 8)
    assert list_state(ctx) == [0, 0, 0]
    ctx.glNewList(7, gl.GL_COMPILE_AND_EXECUTE)
    assert list_state(ctx) == [7, gl.GL_COMPILE_AND_EXECUTE, 0]
    ctx.glListBase(3)
    assert list_state(ctx) == [7, gl.GL_COMPILE_AND_EXECUTE, 3]
    ctx.glEndList()
    ctx.glListBase(0)
    ctx.glCallList(7)
    assert list_state(ctx) == [0, 0, 3]


def test_list_bit_saves_the_list_base() -> None:
    """GL_LIST_BIT's group is GL_LIST_BASE (§6.2): popped back; other groups leave it alone."""
    ctx = Context(8, 8)
    ctx.glListBase(7)
    ctx.glPushAttrib(gl.GL_LIST_BIT)
    ctx.glListBase(9)
    ctx.glPopAttrib()
    assert list_state(ctx)[2] == 7
    ctx.glPushAttrib(gl.GL_LIGHTING_BIT)
    ctx.glListBase(9)
    ctx.glPopAttrib()
    assert list_state(ctx)[2] == 9
