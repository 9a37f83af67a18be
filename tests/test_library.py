"""The model as a library next to PyOpenGL: arguments GL's C API could not be given are refused
as ctypes refuses them (a TypeError naming the function, the parameter and what it takes),
errors are reported as GL reports them or, on request, raised as PyOpenGL raises them.

Expected values: what ctypes and PyOpenGL 4.0.0 on OSMesa accept and refuse (measured: a float
for GLint or GLenum, a string for GLfloat are "ArgumentError: wrong type"; an int or a bool for
GLfloat is taken), and §2.5 for the errors.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import glfixed_ref as gl
from glfixed_ref import Context, GLError
from glfixed_ref.state import LIGHT_SIZES, MATERIAL_SIZES

ROOT = Path(__file__).resolve().parent.parent

# -- arguments ------------------------------------------------------------------------------------

REFUSED = [
    (("glLighti", gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 2.5), "glLighti: param takes a 32-bit integer GL type, got 2.5"),
    (("glLightiv", gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, [33.7]), "glLightiv: params takes values of a 32-bit integer GL type"),
    (("glMateriali", gl.GL_FRONT, gl.GL_SHININESS, 2.5), "glMateriali: param takes a 32-bit integer GL type"),
    (("glMaterialiv", gl.GL_FRONT, gl.GL_DIFFUSE, np.array([0.5, 0, 0, 1])), "glMaterialiv: params takes values"),
    (("glLightf", gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, "45"), "glLightf: param takes a real number (GLfloat, GLdouble), got '45' (str)"),
    (("glLightfv", gl.GL_LIGHT0, gl.GL_POSITION, ("1", "1", "1", "1")), "glLightfv: params takes real numbers"),
    (("glLightfv", gl.GL_LIGHT0, gl.GL_POSITION, "abcd"), "glLightfv: params takes real numbers"),
    (("glEnable", gl.GL_LIGHTING + 0.7), "glEnable: cap takes a 32-bit integer GL type, got 2896.7 (float)"),
    (("glEnable", 2**40), "glEnable: cap takes a 32-bit integer GL type"),
    (("glLightfv", gl.GL_LIGHT0, 1.5, (1, 1, 1, 1)), "glLightfv: pname takes a 32-bit integer GL type, got 1.5"),
    (("glLightfv", "GL_LIGHT0", gl.GL_POSITION, (1, 1, 1, 1)),
     "glLightfv: light takes a 32-bit integer GL type, got 'GL_LIGHT0' (str): pass an int in [-2**31, 2**32 - 1] "
     "such as glfixed_ref.GL_LIGHT0"),
    (("glVertexPointer", 3, gl.GL_FLOAT, 0, "abc"), "glVertexPointer: pointer takes real numbers"),
    (("glDrawElements", gl.GL_POINTS, 1, gl.GL_UNSIGNED_BYTE, [0.5]), "glDrawElements: indices takes values"),
    (("glViewport", 0, 0, 1.5, 16), "glViewport: width takes a 32-bit integer GL type"),
    (("glDepthMask", 1.0), "glDepthMask: flag takes a 32-bit integer GL type"),
    (("glColor3f", "1", 0, 0), "glColor3f: r takes a real number"),
    (("glColor3ub", 300, 0, 0), "glColor3ub: expected integers in [0, 255]"),     # the range of GLubyte
]


@pytest.mark.parametrize("call, words", REFUSED, ids=[f"{c[0]}-{i}" for i, (c, _) in enumerate(REFUSED)])
def test_what_the_c_api_could_not_be_given_is_a_type_error_that_changes_nothing(call: tuple, words: str) -> None:
    ctx = Context(4, 4)
    before = (ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF), ctx.glGetMaterialfv(gl.GL_FRONT, gl.GL_SHININESS),
              ctx.glIsEnabled(gl.GL_LIGHTING))
    with pytest.raises(TypeError) as raised:
        getattr(ctx, call[0])(*call[1:])
    assert words in str(raised.value)
    assert (ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF), ctx.glGetMaterialfv(gl.GL_FRONT, gl.GL_SHININESS),
            ctx.glIsEnabled(gl.GL_LIGHTING)) == before
    assert ctx.glGetError() == gl.GL_NO_ERROR       # a malformed call is no GL error


@pytest.mark.parametrize("value", [45, 45.0, np.float32(45), np.int64(45), Fraction(45)])
def test_a_float_parameter_takes_what_ctypes_takes_for_glfloat(value: Any) -> None:
    ctx = Context(4, 4)
    ctx.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, value)
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF) == pytest.approx(45.0)


def test_integer_parameters_take_ints_bools_and_numpy_integers() -> None:
    ctx = Context(4, 4)
    ctx.glEnable(np.int32(gl.GL_LIGHTING))
    ctx.glLightModeli(gl.GL_LIGHT_MODEL_TWO_SIDE, True)          # GL_TRUE as Python writes it
    ctx.glLightiv(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, np.array([30], np.int32))
    ctx.glMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE, np.array([1, 0, 0, 1], np.int64))   # integers are reals
    ctx.glLoadMatrixf(np.eye(4))
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert ctx.glIsEnabled(gl.GL_LIGHTING) and ctx.glGetBooleanv(gl.GL_LIGHT_MODEL_TWO_SIDE)
    assert ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF) == pytest.approx(30.0)


# -- errors ---------------------------------------------------------------------------------------

def test_last_error_message_describes_the_error_gl_get_error_returns() -> None:
    ctx = Context(4, 4)
    assert ctx.last_error_message is None
    ctx.glLightf(gl.GL_LIGHT0, 0x1234, 1.0)                       # the first error sticks (§2.5)
    ctx.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 91.0)
    assert ctx.last_error_message == "GL_INVALID_ENUM in glLightf(pname = 0x1234)"
    assert ctx.glGetError() == gl.GL_INVALID_ENUM
    assert ctx.last_error_message == "GL_INVALID_ENUM in glLightf(pname = 0x1234)"   # explains what it returned
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert ctx.last_error_message is None


def test_raise_errors_raises_the_moment_a_call_errs_and_changes_nothing() -> None:
    ctx = Context(4, 4, raise_errors=True)
    with pytest.raises(GLError) as raised:
        ctx.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 91.0)
    assert raised.value.code == raised.value.err == gl.GL_INVALID_VALUE
    assert str(raised.value).startswith("GL_INVALID_VALUE in glLightf(")
    assert ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF) == pytest.approx(180.0)
    assert ctx.glGetError() == gl.GL_NO_ERROR         # raised, not left pending, as PyOpenGL's check reads it
    ctx.glBegin(gl.GL_TRIANGLES)
    with pytest.raises(GLError, match="GL_INVALID_OPERATION in glEnable: not allowed between glBegin and glEnd"):
        ctx.glEnable(gl.GL_LIGHTING)
    ctx.glEnd()
    assert not ctx.glIsEnabled(gl.GL_LIGHTING)


# -- return values: PyOpenGL's forms ----------------------------------------------------------------

#: Every query form the model answers: (entry point, arguments).
QUERY_FORMS = [
    *((getter, (pname,)) for pname in sorted(Context().queries.table)
      for getter in ("glGetFloatv", "glGetDoublev", "glGetIntegerv", "glGetBooleanv")),
    *((getter, (gl.GL_LIGHT0, pname)) for pname in sorted(LIGHT_SIZES) for getter in ("glGetLightfv", "glGetLightiv")),
    *((getter, (gl.GL_FRONT, pname)) for pname in sorted(set(MATERIAL_SIZES) - {gl.GL_AMBIENT_AND_DIFFUSE})
      for getter in ("glGetMaterialfv", "glGetMaterialiv")),
    ("glIsEnabled", (gl.GL_LIGHTING,)), ("glIsEnabled", (gl.GL_DITHER,)), ("glGetError", ()),
]

_PYOPENGL_FORMS = """
import json, sys
from conformance.backends.osmesa import OSMesaContexts
from OpenGL import GL
OSMesaContexts().create(4, 4)
forms = {}
for name, args in json.loads(sys.stdin.read()):
    value = getattr(GL, name)(*args)
    forms[f"{name}{tuple(args)}"] = [type(value).__name__, str(getattr(value, "dtype", "")), list(getattr(value, "shape", ()))]
    assert GL.glGetError() == 0, name
print(json.dumps(forms))
"""


def form(value: Any) -> list:
    return [type(value).__name__, str(getattr(value, "dtype", "")), list(getattr(value, "shape", ()))]


@pytest.mark.gl
def test_every_query_returns_what_pyopengl_returns_on_osmesa() -> None:
    """Measured on PyOpenGL 4.0.0, OSMesa llvmpipe: a numpy scalar for one value, (4, 4) for a
    matrix, (n,) otherwise; float32, float64, int32, uint8 by the entry point; glIsEnabled and
    glGetError a Python int."""
    env = {**os.environ, "PYOPENGL_PLATFORM": "osmesa", "PYTHONPATH": str(ROOT)}
    run = subprocess.run([sys.executable, "-c", _PYOPENGL_FORMS], input=json.dumps(QUERY_FORMS), env=env,
                         capture_output=True, text=True, timeout=120, check=True)
    pyopengl = json.loads(run.stdout)
    ctx = Context(4, 4)
    model = {f"{name}{tuple(args)}": form(getattr(ctx, name)(*args)) for name, args in QUERY_FORMS}
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert {k: v for k, v in model.items() if v != pyopengl[k]} == {}


@pytest.mark.parametrize("call, expected", [
    (("glGetFloatv", 0x1234), [["float32", "float32", []], 0.0]),
    (("glGetIntegerv", gl.GL_VIEWPORT), [["ndarray", "int32", [4]], [0, 0, 0, 0]]),
    (("glGetLightfv", gl.GL_LIGHT0 + 8, gl.GL_POSITION), [["ndarray", "float32", [4]], [0, 0, 0, 0]]),
    (("glGetMaterialiv", gl.GL_FRONT_AND_BACK, gl.GL_SHININESS), [["int32", "int32", []], 0]),
    (("glIsEnabled", 0x1234), [["int", "", []], 0]),
])
def test_a_query_that_errs_returns_zeros_in_its_form(call: tuple, expected: list) -> None:
    """GL writes nothing where a query errs (§2.5): PyOpenGL (error checking off) returns the zeros
    it gave GL; glIsEnabled returns GL_FALSE."""
    ctx = Context(4, 4)
    if call[0] == "glGetIntegerv":
        ctx.glBegin(gl.GL_POINTS)            # not allowed between glBegin and glEnd
    value = getattr(ctx, call[0])(*call[1:])
    if call[0] == "glGetIntegerv":
        ctx.glEnd()
    assert ctx.glGetError() != gl.GL_NO_ERROR
    assert [form(value), np.asarray(value).tolist()] == expected


# -- the package surface ------------------------------------------------------------------------------

def test_star_import_gives_the_gl_constants_as_pyopengl_does() -> None:
    names: dict[str, Any] = {}
    exec("from glfixed_ref import *", names)
    assert names["GL_LIGHT0"] == 0x4000 and names["GL_SPOT_CUTOFF"] == 0x1206     # Khronos values
    assert names["Context"] is Context and names["GLError"] is GLError


def test_submodules_are_attributes_before_they_are_imported() -> None:
    code = "import glfixed_ref, sys; assert 'glfixed_ref.glsl' not in sys.modules; print(glfixed_ref.glsl.emit.__name__)"
    run = subprocess.run([sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": str(ROOT)},
                         capture_output=True, text=True, timeout=120, check=True)
    assert run.stdout.strip() == "emit"
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        gl.nothing  # noqa: B018


def test_version_comes_from_the_installed_package() -> None:
    from importlib import metadata
    try:
        expected = metadata.version("glfixed")
    except metadata.PackageNotFoundError:
        expected = "0+unknown"
    assert gl.__version__ == expected


@pytest.mark.parametrize("precision, name", [(np.float32, "float32"), (np.float64, "float64"), ("fast", "fast"),
                                             (np.dtype("float32"), "float32")])
def test_precision_takes_what_tier_of_takes(precision: Any, name: str) -> None:
    assert Context(4, 4, precision=precision).precision == name


def test_precision_refuses_other_types() -> None:
    with pytest.raises(ValueError, match=r"Context\(precision=<class 'numpy.int32'>\): precision dtype int32"):
        Context(4, 4, precision=np.int32)


def test_the_conformance_command_without_its_extra_says_what_to_install(monkeypatch: pytest.MonkeyPatch,
                                                                          capsys: pytest.CaptureFixture) -> None:
    import importlib.util

    from conformance import cli
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "tqdm" else find_spec(name, *a))
    assert cli.main(["list"]) == 2
    assert capsys.readouterr().err == ("conformance: needs tqdm, of the package's conformance extra: "
                                       "pip install 'glfixed[conformance]'\n")
