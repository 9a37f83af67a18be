"""``Context``: a GL 1.x context you call like GL, answering what GL answers.

Each entry point keeps GL's name and argument order.  It validates first and raises ``GLError``
internally; the ``_entry`` wrapper records the first error (glGetError reads it) and guarantees
that a call which errs changes nothing.  Vertices between glBegin and glEnd are collected and
processed together at glEnd (``pipeline.py``): transformed, lit (``evaluate.py``, from the cached
``plan.py``), assembled, clipped, then written to the feedback buffer or rasterized (``raster/``).
"""

from __future__ import annotations

import functools
import inspect
from array import array as typed_array
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from . import arguments, enums
from . import matrix as mx
from .assembly import PRIMITIVE_MODES
from .attrib import AttribStack
from .errors import GLError, enum_name, invalid_enum, invalid_operation, invalid_value
from .evaluate import Lit
from .feedback import FEEDBACK_TYPES, FeedbackBuffer
from .fragment import DESTINATION_FACTORS, LOGIC_OPS, SOURCE_FACTORS
from .lists import DisplayLists
from .pipeline import (
    CAPS,
    UNSPECIFIED_COLOR,
    UNSPECIFIED_NORMAL,
    Batch,
    Pipeline,
    VertexRecord,
    Vertices,
    material_rows,
)
from .queries import QueryTable, Returned, returned
from .raster import Framebuffer, Rasterizer, rasterizer_of
from .state import (
    GL_MAX_LIGHTS,
    LIGHT_COLORS,
    LIGHT_MODEL_SIZES,
    LIGHT_SCALARS,
    LIGHT_SIZES,
    MATERIAL_COLORS,
    MATERIAL_FACES,
    MATERIAL_SIZES,
    QUERY_FACES,
    ClientArray,
    ColorMaterial,
    Light,
    LightModel,
    Material,
    check_light,
    integer_to_float,
)
from .tiers import Tier, numba_imports, tier_of

F = TypeVar("F", bound=Callable[..., Any])

CLIENT_ARRAYS = (enums.GL_VERTEX_ARRAY, enums.GL_NORMAL_ARRAY, enums.GL_COLOR_ARRAY)
DEPTH_FUNCS = (enums.GL_NEVER, enums.GL_LESS, enums.GL_EQUAL, enums.GL_LEQUAL, enums.GL_GREATER,
               enums.GL_NOTEQUAL, enums.GL_GEQUAL, enums.GL_ALWAYS)
#: The numpy type of each GL array type (integer ones read by np.iinfo).
ARRAY_TYPES: dict[int, Any] = {enums.GL_BYTE: np.int8, enums.GL_UNSIGNED_BYTE: np.uint8, enums.GL_SHORT: np.int16,
               enums.GL_UNSIGNED_SHORT: np.uint16, enums.GL_INT: np.int32,
               enums.GL_UNSIGNED_INT: np.uint32, enums.GL_FLOAT: np.float32,
               enums.GL_DOUBLE: np.float64}
INDEX_TYPES = (enums.GL_UNSIGNED_BYTE, enums.GL_UNSIGNED_SHORT, enums.GL_UNSIGNED_INT)
#: The APIs a Context models (``Context(api=...)``).
APIS = ("gl", "gles1")


def _entry(inside_begin: bool = False, failed: Callable[..., Any] | None = None) -> Callable[[F], F]:
    """Wrap a GL entry point: its arguments checked against its annotations (``arguments.py``:
    a TypeError for what GL's C API could not be given), GL_INVALID_OPERATION between
    glBegin/glEnd unless ``inside_begin``, and a raised GLError recorded (the first one sticks)
    or, under ``Context.raise_errors``, raised, with no state changed either way.

    failed(ctx, *args): what a call that errs returns where GL returns a value (GL_FALSE from
    glIsEnabled, 0 from glRenderMode, the zeros a query's memory was given); None otherwise."""

    def wrap(function: F) -> F:
        kinds = arguments.kinds_of(function)

        @functools.wraps(function)
        def entry(self: Context, *args: Any) -> Any:
            arguments.check(function.__name__, kinds, args)
            try:
                # A command given while a list is being defined goes into it (lists.py, §5.4);
                # under GL_COMPILE it is not executed now.
                if self.lists.compiles(function.__name__) and not self.lists.compile(self, function.__name__, args):
                    return None
                if self._batch is not None and not inside_begin:
                    raise invalid_operation(function.__name__, "not allowed between glBegin and glEnd")
                return function(self, *args)
            except GLError as error:
                if self.raise_errors:
                    raise
                self._record(error)
                return None if failed is None else failed(self, *args)
        return entry  # type: ignore[return-value]
    return wrap


def _floats(values: Any, count: int, function: str) -> np.ndarray:
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    if v.size < count:
        raise TypeError(f"{function}: expected {count} values, got {v.size}")
    return v[:count]


def _f32(v: np.ndarray) -> np.ndarray:
    """Values passed through a GLfloat parameter."""
    return np.asarray(v, dtype=np.float32).astype(np.float64)


#: The GL type of each command suffix and its C name (§2.3, Table 2.1).
SUFFIXES: dict[str, tuple[int, str]] = {
    "b": (enums.GL_BYTE, "GLbyte"), "s": (enums.GL_SHORT, "GLshort"), "i": (enums.GL_INT, "GLint"),
    "f": (enums.GL_FLOAT, "GLfloat"), "d": (enums.GL_DOUBLE, "GLdouble"),
    "ub": (enums.GL_UNSIGNED_BYTE, "GLubyte"), "us": (enums.GL_UNSIGNED_SHORT, "GLushort"),
    "ui": (enums.GL_UNSIGNED_INT, "GLuint"),
}


@dataclass(frozen=True)
class AttributeCommand:
    """An immediate-mode command of §2.7 and the forms GL 1.5 declares for it.

    setter: the Context method every form calls with (values, count, GL type, entry point name).
    counts, suffixes: the component counts and the type suffixes of its forms.
    components: the argument names of the scalar forms (the first ``count`` of them).
    sets: what a call does, for the docstrings.
    """

    setter: str
    counts: tuple[int, ...]
    suffixes: tuple[str, ...]
    components: tuple[str, ...]
    sets: str


#: The commands whose forms ``_attribute_forms`` makes: each ``command + count + suffix`` is an
#: entry point taking the components, and the same name + "v" one taking a sequence of them
#: (§2.7: Vertex[234][sifd][v], TexCoord[1234][sifd][v], Normal3[bsifd][v],
#: Color[34][bsifd ub us ui][v]).
ATTRIBUTE_COMMANDS: dict[str, AttributeCommand] = {
    "glVertex": AttributeCommand("_vertex", (2, 3, 4), ("s", "i", "f", "d"), ("x", "y", "z", "w"),
                                 "a vertex (z 0 and w 1 where not given; integers taken as given)"),
    "glTexCoord": AttributeCommand("_tex_coord", (1, 2, 3, 4), ("s", "i", "f", "d"), ("s", "t", "r", "q"),
                                   "the current texture coordinates (t, r 0 and q 1 where not given; "
                                   "integers taken as given), held and queried only: the model does not texture"),
    "glNormal": AttributeCommand("_normal", (3,), ("b", "s", "i", "f", "d"), ("x", "y", "z"),
                                 "the current normal"),
    "glColor": AttributeCommand("_color", (3, 4), ("b", "s", "i", "f", "d", "ub", "us", "ui"),
                                ("r", "g", "b", "a"), "the current colour (alpha 1 where not given)"),
}

C = TypeVar("C", bound=type)


def _attribute_forms(cls: C) -> C:
    """Class decorator: add every form of ATTRIBUTE_COMMANDS to ``cls`` as an entry point
    allowed between glBegin and glEnd, with its own name, signature and docstring."""
    for command, spec in ATTRIBUTE_COMMANDS.items():
        for count in spec.counts:
            for suffix in spec.suffixes:
                for vector in (False, True):
                    entry = _attribute_form(command, spec, count, suffix, vector)
                    setattr(cls, entry.__name__, entry)
    return cls


def _attribute_form(command: str, spec: AttributeCommand, count: int, suffix: str,
                    vector: bool) -> Callable[..., None]:
    """The entry point ``command + count + suffix`` (+ "v" if ``vector``), e.g. glColor3b."""
    name = f"{command}{count}{suffix}{'v' if vector else ''}"
    gl_type, c_type = SUFFIXES[suffix]
    names = ("v",) if vector else spec.components[:count]
    floats = gl_type in (enums.GL_FLOAT, enums.GL_DOUBLE)
    annotation: Any = (Sequence[float] if floats else Sequence[int]) if vector else (float if floats else int)

    def form(self: Context, *args: Any) -> None:
        if len(args) != len(names):
            raise TypeError(f"{name}({', '.join(names)}): expected {len(names)} arguments, got {len(args)}")
        getattr(self, spec.setter)(args[0] if vector else args, count, gl_type, name)

    given = f"{count} {c_type} components in v" if vector else f"{c_type} components"
    form.__name__, form.__qualname__ = name, f"Context.{name}"
    form.__doc__ = f"{name}({', '.join(names)}): {spec.sets}, from {given}{_conversion(command, gl_type)} (§2.7)."
    form.__annotations__ = {**{n: annotation for n in names}, "return": None}
    form.__signature__ = inspect.Signature(  # type: ignore[attr-defined]
        [inspect.Parameter("self", inspect.Parameter.POSITIONAL_ONLY),
         *(inspect.Parameter(n, inspect.Parameter.POSITIONAL_ONLY, annotation=annotation) for n in names)],
        return_annotation=None)
    return _entry(inside_begin=True)(form)


def _conversion(command: str, gl_type: int) -> str:
    """How ``command`` converts components of ``gl_type``, for its docstring."""
    if gl_type in (enums.GL_FLOAT, enums.GL_DOUBLE) or command in ("glVertex", "glTexCoord"):
        return ""
    info = np.iinfo(ARRAY_TYPES[gl_type])
    formula = f"c/(2^{info.bits} - 1)" if info.min == 0 else f"(2c + 1)/(2^{info.bits} - 1)"
    return f", each converted to {formula} (Table 2.9)"


@dataclass(frozen=True)
class Lighting:
    """What ``Context.light`` returns: N vertices lit under a context's state (§2.14.1).

    front: (N, 4) each vertex's front primary colour, clamped to [0, 1] (§2.14.6): the colour
        that feedback returns for it (a point's, or a front-facing polygon's vertex).
    back: (N, 4) the back colours, lit with the back material and the negated normal, as a
        back-facing polygon's vertices take them; None unless lighting and two-sided lighting
        (GL_LIGHT_MODEL_TWO_SIDE) are on.
    front_secondary, back_secondary: (N, 4) the secondary colours, zero under
        GL_SINGLE_COLOR (§2.14.6; the fragment's colour is the sum, §3.9); back_secondary None
        where back is.
    front_lo, front_hi, back_lo, back_hi: (N, 4) the bounds of front and back, every value a
        conforming implementation may give; None unless asked for (``light(bounds=True)``), the
        back ones also where back is None.
    With lighting off the colours are the vertices' colours, clamped (§2.14.6)."""

    front: np.ndarray
    back: np.ndarray | None
    front_secondary: np.ndarray
    back_secondary: np.ndarray | None
    front_lo: np.ndarray | None = None
    front_hi: np.ndarray | None = None
    back_lo: np.ndarray | None = None
    back_hi: np.ndarray | None = None


def _batch_rows(name: str, values: Any, widths: tuple[int, ...], count: int | None) -> np.ndarray:
    """``Context.light``'s argument ``name`` as float64 rows (N, width), width one of ``widths``,
    N ``count`` where given; a ValueError naming the argument otherwise."""
    shape = f"(N, {' or '.join(map(str, widths))})"
    try:
        rows = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"Context.light: {name} must be numbers in an array of shape {shape}") from None
    if rows.ndim != 2 or rows.shape[1] not in widths or (count is not None and len(rows) != count):
        rows_of = "" if count is None else f" with N = {count}, as many as positions"
        raise ValueError(f"Context.light: {name} has shape {rows.shape}; pass an array of shape {shape}{rows_of}")
    return rows


@_attribute_forms
class Context:
    """GL 1.x lighting state with the spec's defaults, a vertex pipeline and a framebuffer.

    width, height: the window in pixels (the default viewport).  precision: "float64" (the
    reference), "float32" or "fast", the tier of the lighting evaluation, or what else
    ``tiers.tier_of`` takes (numpy.float64, numpy.float32, a Tier); ``precision`` holds its name.  rasterizer: the
    implementation choices the pixel prediction follows, a name of ``raster.RASTERIZERS``
    ("llvmpipe", "softpipe") or a ``raster.Rasterizer`` (its sub-pixel snapping, its quad split).  Matrix stack depths are implementation
    dependent; the defaults are Mesa's.  record_terms: keep each light's terms of every feedback
    vertex (the report's breakdown).  bounds: compute every pixel's and feedback vertex's bound
    (``pixel_bounds``); False computes the prediction alone, the same prediction, sooner (for a
    tool that wants the image only; ``pixel_bounds`` then raises).

    shading: a plain attribute, not GL state: "gouraud" (the default: GL's per-vertex lighting,
    colours interpolated) or "phong" (per pixel: with lighting on, the eye position, normal and
    material are interpolated perspective-correctly to each fragment, the normal renormalized,
    and §2.14.1 evaluated there; ``shading.py``).  glShadeModel's FLAT/SMOOTH still applies
    (under FLAT and "phong" the material is the provoking vertex's).

    Errors: a call that errs changes nothing and records its GL error, which glGetError
    returns (the first since the last glGetError sticks, §2.5); ``last_error_message`` says
    what that error was about (the entry point, the parameter, the value), None while no
    error was recorded since glGetError last returned GL_NO_ERROR.  raise_errors=True (also
    settable later as the attribute) is PyOpenGL's habit instead: the call raises
    ``glfixed_ref.GLError`` (``code``, also ``err`` as PyOpenGL names it; its message names the
    entry point and the error) the moment it errs, recording nothing.  Arguments GL's C API
    could not be given (a float for an enum, a string for a float) raise TypeError either way
    (``arguments.py``).
    """

    if TYPE_CHECKING:
        # The glVertex, glTexCoord, glNormal and glColor forms ``_attribute_forms`` adds from
        # ATTRIBUTE_COMMANDS, declared for type checkers (tests/test_forms.py checks they match).
        def glVertex2s(self, x: int, y: int, /) -> None: ...
        def glVertex2sv(self, v: Sequence[int], /) -> None: ...
        def glVertex2i(self, x: int, y: int, /) -> None: ...
        def glVertex2iv(self, v: Sequence[int], /) -> None: ...
        def glVertex2f(self, x: float, y: float, /) -> None: ...
        def glVertex2fv(self, v: Sequence[float], /) -> None: ...
        def glVertex2d(self, x: float, y: float, /) -> None: ...
        def glVertex2dv(self, v: Sequence[float], /) -> None: ...
        def glVertex3s(self, x: int, y: int, z: int, /) -> None: ...
        def glVertex3sv(self, v: Sequence[int], /) -> None: ...
        def glVertex3i(self, x: int, y: int, z: int, /) -> None: ...
        def glVertex3iv(self, v: Sequence[int], /) -> None: ...
        def glVertex3f(self, x: float, y: float, z: float, /) -> None: ...
        def glVertex3fv(self, v: Sequence[float], /) -> None: ...
        def glVertex3d(self, x: float, y: float, z: float, /) -> None: ...
        def glVertex3dv(self, v: Sequence[float], /) -> None: ...
        def glVertex4s(self, x: int, y: int, z: int, w: int, /) -> None: ...
        def glVertex4sv(self, v: Sequence[int], /) -> None: ...
        def glVertex4i(self, x: int, y: int, z: int, w: int, /) -> None: ...
        def glVertex4iv(self, v: Sequence[int], /) -> None: ...
        def glVertex4f(self, x: float, y: float, z: float, w: float, /) -> None: ...
        def glVertex4fv(self, v: Sequence[float], /) -> None: ...
        def glVertex4d(self, x: float, y: float, z: float, w: float, /) -> None: ...
        def glVertex4dv(self, v: Sequence[float], /) -> None: ...
        def glTexCoord1s(self, s: int, /) -> None: ...
        def glTexCoord1sv(self, v: Sequence[int], /) -> None: ...
        def glTexCoord1i(self, s: int, /) -> None: ...
        def glTexCoord1iv(self, v: Sequence[int], /) -> None: ...
        def glTexCoord1f(self, s: float, /) -> None: ...
        def glTexCoord1fv(self, v: Sequence[float], /) -> None: ...
        def glTexCoord1d(self, s: float, /) -> None: ...
        def glTexCoord1dv(self, v: Sequence[float], /) -> None: ...
        def glTexCoord2s(self, s: int, t: int, /) -> None: ...
        def glTexCoord2sv(self, v: Sequence[int], /) -> None: ...
        def glTexCoord2i(self, s: int, t: int, /) -> None: ...
        def glTexCoord2iv(self, v: Sequence[int], /) -> None: ...
        def glTexCoord2f(self, s: float, t: float, /) -> None: ...
        def glTexCoord2fv(self, v: Sequence[float], /) -> None: ...
        def glTexCoord2d(self, s: float, t: float, /) -> None: ...
        def glTexCoord2dv(self, v: Sequence[float], /) -> None: ...
        def glTexCoord3s(self, s: int, t: int, r: int, /) -> None: ...
        def glTexCoord3sv(self, v: Sequence[int], /) -> None: ...
        def glTexCoord3i(self, s: int, t: int, r: int, /) -> None: ...
        def glTexCoord3iv(self, v: Sequence[int], /) -> None: ...
        def glTexCoord3f(self, s: float, t: float, r: float, /) -> None: ...
        def glTexCoord3fv(self, v: Sequence[float], /) -> None: ...
        def glTexCoord3d(self, s: float, t: float, r: float, /) -> None: ...
        def glTexCoord3dv(self, v: Sequence[float], /) -> None: ...
        def glTexCoord4s(self, s: int, t: int, r: int, q: int, /) -> None: ...
        def glTexCoord4sv(self, v: Sequence[int], /) -> None: ...
        def glTexCoord4i(self, s: int, t: int, r: int, q: int, /) -> None: ...
        def glTexCoord4iv(self, v: Sequence[int], /) -> None: ...
        def glTexCoord4f(self, s: float, t: float, r: float, q: float, /) -> None: ...
        def glTexCoord4fv(self, v: Sequence[float], /) -> None: ...
        def glTexCoord4d(self, s: float, t: float, r: float, q: float, /) -> None: ...
        def glTexCoord4dv(self, v: Sequence[float], /) -> None: ...
        def glNormal3b(self, x: int, y: int, z: int, /) -> None: ...
        def glNormal3bv(self, v: Sequence[int], /) -> None: ...
        def glNormal3s(self, x: int, y: int, z: int, /) -> None: ...
        def glNormal3sv(self, v: Sequence[int], /) -> None: ...
        def glNormal3i(self, x: int, y: int, z: int, /) -> None: ...
        def glNormal3iv(self, v: Sequence[int], /) -> None: ...
        def glNormal3f(self, x: float, y: float, z: float, /) -> None: ...
        def glNormal3fv(self, v: Sequence[float], /) -> None: ...
        def glNormal3d(self, x: float, y: float, z: float, /) -> None: ...
        def glNormal3dv(self, v: Sequence[float], /) -> None: ...
        def glColor3b(self, r: int, g: int, b: int, /) -> None: ...
        def glColor3bv(self, v: Sequence[int], /) -> None: ...
        def glColor3s(self, r: int, g: int, b: int, /) -> None: ...
        def glColor3sv(self, v: Sequence[int], /) -> None: ...
        def glColor3i(self, r: int, g: int, b: int, /) -> None: ...
        def glColor3iv(self, v: Sequence[int], /) -> None: ...
        def glColor3f(self, r: float, g: float, b: float, /) -> None: ...
        def glColor3fv(self, v: Sequence[float], /) -> None: ...
        def glColor3d(self, r: float, g: float, b: float, /) -> None: ...
        def glColor3dv(self, v: Sequence[float], /) -> None: ...
        def glColor3ub(self, r: int, g: int, b: int, /) -> None: ...
        def glColor3ubv(self, v: Sequence[int], /) -> None: ...
        def glColor3us(self, r: int, g: int, b: int, /) -> None: ...
        def glColor3usv(self, v: Sequence[int], /) -> None: ...
        def glColor3ui(self, r: int, g: int, b: int, /) -> None: ...
        def glColor3uiv(self, v: Sequence[int], /) -> None: ...
        def glColor4b(self, r: int, g: int, b: int, a: int, /) -> None: ...
        def glColor4bv(self, v: Sequence[int], /) -> None: ...
        def glColor4s(self, r: int, g: int, b: int, a: int, /) -> None: ...
        def glColor4sv(self, v: Sequence[int], /) -> None: ...
        def glColor4i(self, r: int, g: int, b: int, a: int, /) -> None: ...
        def glColor4iv(self, v: Sequence[int], /) -> None: ...
        def glColor4f(self, r: float, g: float, b: float, a: float, /) -> None: ...
        def glColor4fv(self, v: Sequence[float], /) -> None: ...
        def glColor4d(self, r: float, g: float, b: float, a: float, /) -> None: ...
        def glColor4dv(self, v: Sequence[float], /) -> None: ...
        def glColor4ub(self, r: int, g: int, b: int, a: int, /) -> None: ...
        def glColor4ubv(self, v: Sequence[int], /) -> None: ...
        def glColor4us(self, r: int, g: int, b: int, a: int, /) -> None: ...
        def glColor4usv(self, v: Sequence[int], /) -> None: ...
        def glColor4ui(self, r: int, g: int, b: int, a: int, /) -> None: ...
        def glColor4uiv(self, v: Sequence[int], /) -> None: ...

    #: "gl" (OpenGL 1.5, the default) or "gles1" (the ES 1.1 common profile, ``gles1.py``).
    api = "gl"

    def __new__(cls, *args: Any, api: str = "gl", **kwargs: Any) -> Context:
        """``Context(..., api="gles1")`` is a ``gles1.GLES1Context``: the ES 1.1 common profile."""
        if api == "gles1" and cls is Context:
            from .gles1 import GLES1Context
            return super().__new__(GLES1Context)
        return super().__new__(cls)

    def __init__(self, width: int = 64, height: int = 64, precision: str | type | Tier = "float64",
                 rasterizer: str | Rasterizer = "llvmpipe", max_modelview_depth: int = 32,
                 max_projection_depth: int = 32, max_texture_depth: int = 10,
                 record_terms: bool = False, bounds: bool = True, raise_errors: bool = False,
                 api: str = "gl") -> None:
        if api not in APIS:
            raise ValueError(f"Context(api={api!r}): expected one of {', '.join(APIS)}")
        try:
            tier = tier_of(precision)
        except (TypeError, ValueError) as error:
            raise ValueError(f"Context(precision={precision!r}): {error}") from None
        self.width, self.height = int(width), int(height)
        self.precision = tier.name
        self.raise_errors = raise_errors
        self.error = enums.GL_NO_ERROR
        self.last_error_message: str | None = None
        self.lights = [Light.default(i) for i in range(GL_MAX_LIGHTS)]
        self.materials = [Material(), Material()]          # front, back
        self.light_model = LightModel()
        self.color_material = ColorMaterial()
        self.enabled: set[int] = {enums.GL_DITHER}
        self.shade_model = enums.GL_SMOOTH
        self.shading = "gouraud"
        self.front_face = enums.GL_CCW
        self.cull_face_mode = enums.GL_BACK
        self.stacks = {enums.GL_MODELVIEW: mx.MatrixStack(max_modelview_depth),
                       enums.GL_PROJECTION: mx.MatrixStack(max_projection_depth),
                       enums.GL_TEXTURE: mx.MatrixStack(max_texture_depth)}
        self.matrix_mode = enums.GL_MODELVIEW
        self.viewport = np.array([0, 0, self.width, self.height], dtype=np.int64)
        self.depth_range = np.array([0.0, 1.0])
        self.point_size = 1.0
        self.line_width = 1.0
        self.current_color = np.array([1.0, 1.0, 1.0, 1.0])
        self.current_normal = np.array([0.0, 0.0, 1.0])
        self.current_tex_coords = np.array([0.0, 0.0, 0.0, 1.0])
        #: Current values an array draw left unspecified (pipeline.UNSPECIFIED_COLOR | _NORMAL)
        #: until set again: "Vertex attributes that are modified by glDrawArrays have an
        #: unspecified value after glDrawArrays returns" (glDrawArrays, glDrawElements pages).
        self.unspecified = 0
        self.clear_color = np.zeros(4)
        self.clear_depth = 1.0
        self.depth_func = enums.GL_LESS
        self.depth_mask = True
        # Per-fragment state the rasterizer does not apply (fragment.py): held, queried, saved.
        self.scissor_box = np.array([0, 0, self.width, self.height], dtype=np.int64)
        self.color_mask = np.array([True, True, True, True])
        self.blend_func = (enums.GL_ONE, enums.GL_ZERO)
        self.alpha_func = (enums.GL_ALWAYS, 0.0)
        self.logic_op = enums.GL_COPY
        self.polygon_offset = (0.0, 0.0)
        #: glPolygonMode's front and back modes (§3.5.4); the rasterizer fills polygons only.
        self.polygon_mode = (enums.GL_FILL, enums.GL_FILL)
        self.client_enabled: set[int] = set()
        self.arrays: dict[int, ClientArray] = {}
        self.render_mode = enums.GL_RENDER
        self.feedback: FeedbackBuffer | None = None
        #: Whether the bounds are computed (``pixel_bounds``, feedback vertices' ``VertexRecord``):
        #: without them the prediction is the same, sooner.
        self.bounds = bool(bounds)
        self.framebuffer = Framebuffer(self.width, self.height, rasterizer_of(rasterizer), self.bounds)
        #: What was drawn or enabled that the rasterizer does not model (pixels not predicted).
        self.unmodelled: set[str] = set()
        self.pipeline = Pipeline(self, record_terms)
        self.attrib_stack = AttribStack()
        self.lists = DisplayLists()
        self.list_base = 0                                 # GL_LIST_BASE (glListBase)
        self.queries = QueryTable(self)
        self._batch: Batch | None = None

    # -- errors ------------------------------------------------------------------------------

    def _record(self, error: GLError) -> None:
        if self.error == enums.GL_NO_ERROR:       # the first error sticks, and its message (§2.5)
            self.error = error.code
            self.last_error_message = str(error)

    def glGetError(self) -> int:
        """The pending error, then GL_NO_ERROR (§2.5); GL_INVALID_OPERATION inside glBegin/glEnd.

        ``last_error_message`` keeps describing the error returned until another call errs; once
        glGetError returns GL_NO_ERROR it is None."""
        if self._batch is not None:
            error = invalid_operation("glGetError", "not allowed between glBegin and glEnd")
            if self.raise_errors:
                raise error
            self._record(error)
            return enums.GL_NO_ERROR
        code, self.error = self.error, enums.GL_NO_ERROR
        if code == enums.GL_NO_ERROR:
            self.last_error_message = None
        return code

    # -- enable ------------------------------------------------------------------------------

    def _set_cap(self, function: str, cap: int, on: bool) -> None:
        cap = int(cap)
        if cap not in CAPS:
            raise invalid_enum(function, "cap", cap)
        if on:
            self.enabled.add(cap)
        else:
            self.enabled.discard(cap)
        if cap == enums.GL_COLOR_MATERIAL and on:
            self._track_color()        # enabling takes the current colour at once (§2.14.3)

    @_entry()
    def glEnable(self, cap: int) -> None:
        """Turn capability ``cap`` on: GL_LIGHTING, GL_LIGHTi (§2.14.1), GL_NORMALIZE (§2.11.3), GL_CULL_FACE
        (§3.5.1) ...; GL_INVALID_ENUM for one the model does not know."""
        self._set_cap("glEnable", cap, True)

    @_entry()
    def glDisable(self, cap: int) -> None:
        """Turn capability ``cap`` off (as glEnable names them; §2.14.1, §2.11.3, §3.5.1 ...)."""
        self._set_cap("glDisable", cap, False)

    @_entry(failed=lambda ctx, cap: enums.GL_FALSE)
    def glIsEnabled(self, cap: int) -> int:
        """Whether ``cap`` is on (§6.1.3): GL_TRUE or GL_FALSE, an int as PyOpenGL returns it (GL_FALSE where
        the call errs)."""
        cap = int(cap)
        if cap in CLIENT_ARRAYS:
            return int(cap in self.client_enabled)
        if cap not in CAPS:
            raise invalid_enum("glIsEnabled", "cap", cap)
        return int(cap in self.enabled)

    def is_on(self, cap: int) -> bool:
        return cap in self.enabled

    def note_unapplied(self, caps: frozenset[int], drawing: bool = True) -> None:
        """Name in ``unmodelled`` the state of a draw or clear that the rasterizer does not apply:
        those of ``caps`` that are on, a colour mask other than all true (fragment.py) and, for a
        draw, a polygon mode other than GL_FILL (§3.5.4: polygons drawn as points or lines; named
        for any draw, the polygons' facing being the pipeline's to know)."""
        self.unmodelled.update(enum_name(cap) for cap in self.enabled & caps)
        if not self.color_mask.all():
            self.unmodelled.add("glColorMask")
        if drawing:
            self.unmodelled.update(f"glPolygonMode {enum_name(mode)}" for mode in self.polygon_mode
                                   if mode != enums.GL_FILL)

    # -- lights (§2.14.2) ---------------------------------------------------------------------

    def _light(self, function: str, light: int, pname: int, params: Any, vector: bool, integer: bool) -> None:
        index = check_light(function, light)
        pname = int(pname)
        if pname not in LIGHT_SIZES or (not vector and pname not in LIGHT_SCALARS):
            raise invalid_enum(function, "pname", pname)
        values = _floats(params, LIGHT_SIZES[pname], function)
        if integer and pname in LIGHT_COLORS:
            values = integer_to_float(values, 32, signed=True)
        elif not integer:
            values = _f32(values)
        modelview = self.stacks[enums.GL_MODELVIEW].top
        with np.errstate(invalid="ignore", over="ignore"):   # an infinite position is undefined, not an error
            if pname == enums.GL_POSITION:
                values = modelview @ values                 # stored in eye coordinates
            elif pname == enums.GL_SPOT_DIRECTION:
                values = modelview[:3, :3] @ values         # by the upper 3x3 only
        self.lights[index].set(function, pname, values)

    @_entry()
    def glLightf(self, light: int, pname: int, param: float) -> None:
        """Set one scalar parameter of ``light`` (GL_SPOT_EXPONENT, GL_SPOT_CUTOFF, the attenuations; §2.14.2)."""
        self._light("glLightf", light, pname, [param], False, False)

    @_entry()
    def glLighti(self, light: int, pname: int, param: int) -> None:
        """As glLightf, from a GLint (§2.14.2)."""
        self._light("glLighti", light, pname, [param], False, True)

    @_entry()
    def glLightfv(self, light: int, pname: int, params: Sequence[float]) -> None:
        """Set parameter ``pname`` of light ``light`` from ``params``; positions and directions are taken to eye
        coordinates by the current modelview (§2.14.2)."""
        self._light("glLightfv", light, pname, params, True, False)

    @_entry()
    def glLightiv(self, light: int, pname: int, params: Sequence[int]) -> None:
        """As glLightfv, from GLints; colours mapped linearly to [-1, 1] (§2.14.2, Table 2.9)."""
        self._light("glLightiv", light, pname, params, True, True)

    def _get_light(self, function: str, light: int, pname: int) -> np.ndarray:
        index = check_light(function, light)
        if int(pname) not in LIGHT_SIZES:
            raise invalid_enum(function, "pname", pname)
        return self.lights[index].get(int(pname))

    @_entry(failed=lambda ctx, light, pname: returned(np.zeros(LIGHT_SIZES.get(pname, 1)), np.float32))
    def glGetLightfv(self, light: int, pname: int) -> Returned:
        """The light's ``pname`` as PyOpenGL returns it: float32, (4,) or (3,), or a numpy scalar
        for one value (GL_SPOT_CUTOFF); positions and directions in eye coordinates (§6.1.3)."""
        return returned(self._get_light("glGetLightfv", light, pname), np.float32)

    @_entry(failed=lambda ctx, light, pname: returned(np.zeros(LIGHT_SIZES.get(pname, 1)), np.int32))
    def glGetLightiv(self, light: int, pname: int) -> Returned:
        """As glGetLightfv, int32, colours mapped linearly (§6.1.2)."""
        value = self._get_light("glGetLightiv", light, pname)
        return returned(self.queries.to_int(value, color=int(pname) in LIGHT_COLORS), np.int32)

    # -- materials (§2.14.2) ------------------------------------------------------------------

    def _material(self, function: str, face: int, pname: int, params: Any, vector: bool, integer: bool) -> None:
        face, pname = int(face), int(pname)
        if face not in MATERIAL_FACES:
            raise invalid_enum(function, "face", face)
        if pname not in MATERIAL_SIZES or (not vector and pname != enums.GL_SHININESS):
            raise invalid_enum(function, "pname", pname)
        values = _floats(params, MATERIAL_SIZES[pname], function)
        if integer and pname in MATERIAL_COLORS:
            values = integer_to_float(values, 32, signed=True)
        elif not integer:
            values = _f32(values)
        faces = {enums.GL_FRONT: (0,), enums.GL_BACK: (1,), enums.GL_FRONT_AND_BACK: (0, 1)}[face]
        updated = {i: self.materials[i].with_param(function, pname, values) for i in faces}
        for i, material in updated.items():
            self.materials[i] = material
        self._track_color()    # tracked parameters follow the current colour at all times (§2.14.3)

    @_entry(inside_begin=True)
    def glMaterialf(self, face: int, pname: int, param: float) -> None:
        """Set one scalar parameter (GL_SHININESS) of the ``face`` material(s) (§2.14.2)."""
        self._material("glMaterialf", face, pname, [param], False, False)

    @_entry(inside_begin=True)
    def glMateriali(self, face: int, pname: int, param: int) -> None:
        """As glMaterialf, from a GLint (§2.14.2)."""
        self._material("glMateriali", face, pname, [param], False, True)

    @_entry(inside_begin=True)
    def glMaterialfv(self, face: int, pname: int, params: Sequence[float]) -> None:
        """Set parameter ``pname`` of the ``face`` material(s) (GL_FRONT, GL_BACK, GL_FRONT_AND_BACK) from
        ``params`` (§2.14.2)."""
        self._material("glMaterialfv", face, pname, params, True, False)

    @_entry(inside_begin=True)
    def glMaterialiv(self, face: int, pname: int, params: Sequence[int]) -> None:
        """As glMaterialfv, from GLints; colours mapped linearly to [-1, 1] (§2.14.2, Table 2.9)."""
        self._material("glMaterialiv", face, pname, params, True, True)

    def _get_material(self, function: str, face: int, pname: int) -> np.ndarray:
        if int(face) not in QUERY_FACES:
            raise invalid_enum(function, "face", face)
        if int(pname) == enums.GL_AMBIENT_AND_DIFFUSE:
            raise invalid_enum(function, "pname", pname)
        return self.materials[QUERY_FACES.index(int(face))].get(function, int(pname))

    @_entry(failed=lambda ctx, face, pname: returned(np.zeros(MATERIAL_SIZES.get(pname, 1)), np.float32))
    def glGetMaterialfv(self, face: int, pname: int) -> Returned:
        """The material's ``pname`` as PyOpenGL returns it: float32, (4,) or (3,) (GL_COLOR_INDEXES),
        or a numpy scalar for one value (GL_SHININESS; §6.1.3)."""
        return returned(self._get_material("glGetMaterialfv", face, pname), np.float32)

    @_entry(failed=lambda ctx, face, pname: returned(np.zeros(MATERIAL_SIZES.get(pname, 1)), np.int32))
    def glGetMaterialiv(self, face: int, pname: int) -> Returned:
        """As glGetMaterialfv, int32, colours mapped linearly (§6.1.2)."""
        value = self._get_material("glGetMaterialiv", face, pname)
        return returned(self.queries.to_int(value, color=int(pname) in MATERIAL_COLORS), np.int32)

    # -- light model (§2.14.2) ----------------------------------------------------------------

    def _light_model(self, function: str, pname: int, params: Any, vector: bool, integer: bool) -> None:
        pname = int(pname)
        if pname not in LIGHT_MODEL_SIZES or (not vector and pname == enums.GL_LIGHT_MODEL_AMBIENT):
            raise invalid_enum(function, "pname", pname)
        values = _floats(params, LIGHT_MODEL_SIZES[pname], function)
        if integer and pname == enums.GL_LIGHT_MODEL_AMBIENT:
            values = integer_to_float(values, 32, signed=True)
        elif not integer and pname == enums.GL_LIGHT_MODEL_AMBIENT:
            values = _f32(values)
        self.light_model.set(function, pname, values)

    @_entry()
    def glLightModelf(self, pname: int, param: float) -> None:
        """Set one scalar light-model parameter (GL_LIGHT_MODEL_LOCAL_VIEWER, _TWO_SIDE, _COLOR_CONTROL; §2.14.2)."""
        self._light_model("glLightModelf", pname, [param], False, False)

    @_entry()
    def glLightModeli(self, pname: int, param: int) -> None:
        """As glLightModelf, from a GLint (§2.14.2)."""
        self._light_model("glLightModeli", pname, [param], False, True)

    @_entry()
    def glLightModelfv(self, pname: int, params: Sequence[float]) -> None:
        """Set light-model parameter ``pname`` (GL_LIGHT_MODEL_AMBIENT, or a scalar one) from ``params`` (§2.14.2)."""
        self._light_model("glLightModelfv", pname, params, True, False)

    @_entry()
    def glLightModeliv(self, pname: int, params: Sequence[int]) -> None:
        """As glLightModelfv, from GLints; colours mapped linearly to [-1, 1] (§2.14.2, Table 2.9)."""
        self._light_model("glLightModeliv", pname, params, True, True)

    # -- colour material (§2.14.3) ------------------------------------------------------------

    @_entry()
    def glColorMaterial(self, face: int, mode: int) -> None:
        """Which material parameters of which faces track the current colour under GL_COLOR_MATERIAL (§2.14.3)."""
        self.color_material.set("glColorMaterial", int(face), int(mode))
        self._track_color()

    def _track_color(self) -> None:
        """Copy the current colour into the tracked material parameters, if tracking is on."""
        if not self.is_on(enums.GL_COLOR_MATERIAL):
            return
        for i in self.color_material.faces():
            self.materials[i] = self.materials[i].with_param(
                "glColorMaterial", self.color_material.mode, self.current_color)

    # -- shading, facing, culling ------------------------------------------------------------

    @_entry()
    def glShadeModel(self, mode: int) -> None:
        """GL_SMOOTH (colours interpolated) or GL_FLAT (the provoking vertex's colour, §2.14.7)."""
        if int(mode) not in (enums.GL_FLAT, enums.GL_SMOOTH):
            raise invalid_enum("glShadeModel", "mode", mode)
        self.shade_model = int(mode)

    @_entry()
    def glFrontFace(self, mode: int) -> None:
        """Which winding in window coordinates faces front, GL_CCW or GL_CW (§2.14.1)."""
        if int(mode) not in (enums.GL_CW, enums.GL_CCW):
            raise invalid_enum("glFrontFace", "mode", mode)
        self.front_face = int(mode)

    @_entry()
    def glCullFace(self, mode: int) -> None:
        """Which faces culling discards while GL_CULL_FACE is on: GL_FRONT, GL_BACK or GL_FRONT_AND_BACK (§3.5.1)."""
        if int(mode) not in MATERIAL_FACES:
            raise invalid_enum("glCullFace", "mode", mode)
        self.cull_face_mode = int(mode)

    # -- matrices (§2.11.2) -------------------------------------------------------------------

    @property
    def current_stack(self) -> mx.MatrixStack:
        return self.stacks[self.matrix_mode]

    @property
    def modelview(self) -> np.ndarray:
        return self.stacks[enums.GL_MODELVIEW].top

    @property
    def projection(self) -> np.ndarray:
        return self.stacks[enums.GL_PROJECTION].top

    @_entry()
    def glMatrixMode(self, mode: int) -> None:
        """Which matrix stack the matrix commands act on: GL_MODELVIEW, GL_PROJECTION or GL_TEXTURE (§2.11.2)."""
        if int(mode) not in self.stacks:
            raise invalid_enum("glMatrixMode", "mode", mode)
        self.matrix_mode = int(mode)

    @_entry()
    def glLoadIdentity(self) -> None:
        """Replace the current matrix with the identity (§2.11.2)."""
        self.current_stack.top = np.eye(4)

    def _load(self, m: Any, function: str, single: bool) -> None:
        values = _floats(m, 16, function)
        self.current_stack.top = mx.from_gl(_f32(values) if single else values)

    def _mult(self, matrix: np.ndarray) -> None:
        self.current_stack.top = self.current_stack.top @ matrix

    @_entry()
    def glLoadMatrixf(self, m: Sequence[float]) -> None:
        """Replace the current matrix with ``m``, 16 GLfloats in column-major order (§2.11.2)."""
        self._load(m, "glLoadMatrixf", True)

    @_entry()
    def glLoadMatrixd(self, m: Sequence[float]) -> None:
        """Replace the current matrix with ``m``, 16 GLdoubles in column-major order (§2.11.2)."""
        self._load(m, "glLoadMatrixd", False)

    @_entry()
    def glMultMatrixf(self, m: Sequence[float]) -> None:
        """Multiply the current matrix on the right by ``m``, 16 GLfloats in column-major order (§2.11.2)."""
        self._mult(mx.from_gl(_f32(_floats(m, 16, "glMultMatrixf"))))

    @_entry()
    def glMultMatrixd(self, m: Sequence[float]) -> None:
        """Multiply the current matrix on the right by ``m``, 16 GLdoubles in column-major order (§2.11.2)."""
        self._mult(mx.from_gl(_floats(m, 16, "glMultMatrixd")))

    @_entry()
    def glPushMatrix(self) -> None:
        """Push a copy of the current matrix on its stack; GL_STACK_OVERFLOW when the stack is full (§2.11.2)."""
        self.current_stack.push("glPushMatrix")

    @_entry()
    def glPopMatrix(self) -> None:
        """Pop the current matrix stack; GL_STACK_UNDERFLOW when it holds one matrix (§2.11.2)."""
        self.current_stack.pop("glPopMatrix")

    def _args(self, args: Sequence[float], single: bool) -> list[float]:
        return [float(a) for a in (_f32(np.asarray(args, dtype=np.float64)) if single else args)]

    @_entry()
    def glTranslatef(self, x: float, y: float, z: float) -> None:
        """Multiply the current matrix by a translation by (x, y, z), GLfloats (§2.11.2)."""
        self._mult(mx.translate(*self._args((x, y, z), True)))

    @_entry()
    def glTranslated(self, x: float, y: float, z: float) -> None:
        """Multiply the current matrix by a translation by (x, y, z), GLdoubles (§2.11.2)."""
        self._mult(mx.translate(*self._args((x, y, z), False)))

    @_entry()
    def glScalef(self, x: float, y: float, z: float) -> None:
        """Multiply the current matrix by a scaling by (x, y, z), GLfloats (§2.11.2)."""
        self._mult(mx.scale(*self._args((x, y, z), True)))

    @_entry()
    def glScaled(self, x: float, y: float, z: float) -> None:
        """Multiply the current matrix by a scaling by (x, y, z), GLdoubles (§2.11.2)."""
        self._mult(mx.scale(*self._args((x, y, z), False)))

    @_entry()
    def glRotatef(self, angle: float, x: float, y: float, z: float) -> None:
        """Multiply the current matrix by a rotation of ``angle`` degrees about (x, y, z), GLfloats (§2.11.2)."""
        self._mult(mx.rotate(*self._args((angle, x, y, z), True)))

    @_entry()
    def glRotated(self, angle: float, x: float, y: float, z: float) -> None:
        """Multiply the current matrix by a rotation of ``angle`` degrees about (x, y, z), GLdoubles (§2.11.2)."""
        self._mult(mx.rotate(*self._args((angle, x, y, z), False)))

    @_entry()
    def glOrtho(self, left: float, right: float, bottom: float, top: float, near: float, far: float) -> None:
        """Multiply the current matrix by a parallel projection of the given box, eye coordinates (§2.11.2)."""
        if left == right or bottom == top or near == far:
            raise invalid_value("glOrtho", "left == right, bottom == top or near == far")
        self._mult(mx.ortho(left, right, bottom, top, near, far))

    @_entry()
    def glFrustum(self, left: float, right: float, bottom: float, top: float, near: float, far: float) -> None:
        """Multiply the current matrix by a perspective projection of the given frustum (near, far > 0; §2.11.2)."""
        if near <= 0 or far <= 0 or left == right or bottom == top or near == far:
            raise invalid_value("glFrustum", "near or far <= 0, or left == right, bottom == top, near == far")
        self._mult(mx.frustum(left, right, bottom, top, near, far))

    # -- the attribute stack (§6.1.14) --------------------------------------------------------

    @_entry()
    def glPushAttrib(self, mask: int) -> None:
        """Save the attribute groups of ``mask`` (GL_LIGHTING_BIT, ...) on the server attribute stack (§6.1.14)."""
        self.attrib_stack.push(self, int(mask))

    @_entry()
    def glPopAttrib(self) -> None:
        """Restore the groups the matching glPushAttrib saved (§6.1.14)."""
        self.attrib_stack.pop(self)
        self._track_color()    # tracked parameters follow the current colour at all times (§2.14.3)

    # -- display lists (§5.4; lists.py) -------------------------------------------------------

    @_entry()
    def glNewList(self, list: int, mode: int) -> None:
        """Begin display list ``list``: GL_COMPILE stores the commands that follow, GL_COMPILE_AND_EXECUTE
        also runs them (§5.4)."""
        self.lists.new_list(int(list), int(mode))

    @_entry()
    def glEndList(self) -> None:
        """End the display list glNewList began (§5.4)."""
        self.lists.end_list()

    @_entry(inside_begin=True)      # §2.6.3: CallList and CallLists are allowed between Begin and End
    def glCallList(self, list: int) -> None:
        """Execute display list ``list`` (one not defined does nothing; §5.4)."""
        self.lists.call(self, int(list))

    @_entry(inside_begin=True)
    def glCallLists(self, n: int, type: int, lists: Any) -> None:
        """The lists GL_LIST_BASE + each of the n offsets in ``lists`` (n values of ``type``; n
        times 2, 3 or 4 bytes for GL_2_BYTES ...) names, in order (§5.4)."""
        for name in self.lists.names(int(n), int(type), lists, self.list_base):
            self.lists.call(self, name)

    @_entry()
    def glListBase(self, base: int) -> None:
        """Set GL_LIST_BASE, the offset glCallLists adds to each name (§5.4)."""
        self.list_base = int(base)

    @_entry()
    def glGenLists(self, range: int) -> int:
        """Reserve ``range`` consecutive unused list names and return the first (0 if there are not; §5.4)."""
        return self.lists.gen(int(range))

    @_entry()
    def glDeleteLists(self, list: int, range: int) -> None:
        """Delete the display lists ``list`` to ``list + range - 1`` (§5.4)."""
        self.lists.delete(int(list), int(range))

    @_entry()
    def glIsList(self, list: int) -> bool:
        """Whether ``list`` names a display list (§5.4)."""
        return self.lists.is_list(int(list))

    # -- viewport (§2.11.1) -------------------------------------------------------------------

    @_entry()
    def glViewport(self, x: int, y: int, width: int, height: int) -> None:
        """Set the viewport, the window rectangle normalized device coordinates map to (§2.11.1)."""
        if width < 0 or height < 0:
            raise invalid_value("glViewport", f"negative width or height ({width}, {height})")
        max_dim = self.queries.MAX_VIEWPORT_DIMS
        self.viewport = np.array([int(x), int(y), min(int(width), max_dim), min(int(height), max_dim)])

    @_entry()
    def glDepthRange(self, near: float, far: float) -> None:
        """Set the window depth range [near, far] normalized device z maps to, each clamped to [0, 1] (§2.11.1)."""
        self.depth_range = np.clip(np.array([near, far], dtype=np.float64), 0.0, 1.0)

    @_entry()
    def glPointSize(self, size: float) -> None:
        """Set the point diameter in pixels (> 0; §3.3)."""
        if not size > 0:
            raise invalid_value("glPointSize", f"size {size} <= 0")
        self.point_size = float(np.float32(size))

    @_entry()
    def glLineWidth(self, width: float) -> None:
        """§3.4.2: the width of non-antialiased lines, rounded to the nearest integer when drawn
        (the rasterizer draws width 1; a draw of wider lines leaves its pixels unmodelled)."""
        if not width > 0:
            raise invalid_value("glLineWidth", f"width {width} <= 0")
        self.line_width = float(np.float32(width))

    # -- current values and vertices (§2.7) --------------------------------------------------
    # The glVertex, glNormal and glColor forms are made from ATTRIBUTE_COMMANDS (the
    # ``_attribute_forms`` decorator); each calls one of these three with its GL type.

    def _color(self, values: Any, count: int, gl_type: int, function: str) -> None:
        # GL_FLOAT's parameters are a new array already rounded as a GLfloat holds them.
        params = _parameters(values, count, gl_type, function)
        rgba = params if gl_type == enums.GL_FLOAT else _normalized(params, gl_type)
        self.current_color = np.append(rgba, 1.0) if count == 3 else rgba
        self.unspecified &= ~UNSPECIFIED_COLOR
        self._track_color()

    def _normal(self, values: Any, count: int, gl_type: int, function: str) -> None:
        params = _parameters(values, count, gl_type, function)
        self.current_normal = params if gl_type == enums.GL_FLOAT else _normalized(params, gl_type)
        self.unspecified &= ~UNSPECIFIED_NORMAL

    def _tex_coord(self, values: Any, count: int, gl_type: int, function: str) -> None:
        coords = np.array([0.0, 0.0, 0.0, 1.0])
        coords[:count] = _parameters(values, count, gl_type, function)   # integers as given
        self.current_tex_coords = coords

    def _vertex(self, values: Any, count: int, gl_type: int, function: str) -> None:
        position = np.array([0.0, 0.0, 0.0, 1.0])
        position[:count] = _parameters(values, count, gl_type, function)   # integers as given
        if self._batch is None:
            return        # outside glBegin/glEnd a vertex does nothing (§2.6.3)
        self._batch.add(position, self.current_normal, self.current_color, self.materials, self.unspecified)

    @_entry()
    def glBegin(self, mode: int) -> None:
        """Begin a primitive of ``mode`` (GL_POINTS ... GL_POLYGON); the vertices until glEnd make it (§2.6.1)."""
        if int(mode) not in PRIMITIVE_MODES:
            raise invalid_enum("glBegin", "mode", mode)
        self._batch = Batch(int(mode))

    @_entry(inside_begin=True)
    def glEnd(self) -> None:
        """End the primitive glBegin began: its vertices are lit, assembled, clipped and drawn or fed back (§2.6.1)."""
        if self._batch is None:
            raise invalid_operation("glEnd", "no glBegin")
        batch, self._batch = self._batch, None
        self.pipeline.run(batch)

    # -- vertex arrays (§2.8) -----------------------------------------------------------------

    def _client_state(self, function: str, array: int, on: bool) -> None:
        if int(array) not in CLIENT_ARRAYS:
            raise invalid_enum(function, "array", array)
        (self.client_enabled.add if on else self.client_enabled.discard)(int(array))

    @_entry()
    def glEnableClientState(self, array: int) -> None:
        """Enable client array ``array`` (GL_VERTEX_ARRAY, GL_NORMAL_ARRAY, GL_COLOR_ARRAY) for the draws (§2.8)."""
        self._client_state("glEnableClientState", array, True)

    @_entry()
    def glDisableClientState(self, array: int) -> None:
        """Disable client array ``array`` (§2.8)."""
        self._client_state("glDisableClientState", array, False)

    def _pointer(self, function: str, array: int, size: int, gl_type: int, stride: int, data: Any,
                 sizes: tuple[int, ...], types: tuple[int, ...]) -> None:
        if size not in sizes:
            raise invalid_value(function, f"size {size} not one of {sizes}")
        if int(gl_type) not in types:
            raise invalid_enum(function, "type", gl_type)
        if stride < 0:
            raise invalid_value(function, f"stride {stride} < 0")
        dtype = np.dtype(ARRAY_TYPES[int(gl_type)])
        if stride % dtype.itemsize:
            raise invalid_value(function, f"stride {stride} is not a multiple of the type's size")
        # GL reads the array's memory when it draws (§2.8): an ndarray of the type is kept by
        # reference, as PyOpenGL passes its memory; anything else is converted now, as PyOpenGL
        # converts a list or an array of another type to a buffer of its own.
        held = data if isinstance(data, np.ndarray) and data.dtype == dtype else np.asarray(data).astype(dtype)
        self.arrays[array] = ClientArray(size, int(gl_type), stride // dtype.itemsize or size, held)

    @_entry()
    def glVertexPointer(self, size: int, type: int, stride: int, pointer: Sequence[float]) -> None:
        """Point GL_VERTEX_ARRAY at ``pointer``: ``size`` components of ``type`` per element, ``stride`` bytes apart
        (0: packed); read when a draw executes (§2.8)."""
        self._pointer("glVertexPointer", enums.GL_VERTEX_ARRAY, int(size), type, int(stride), pointer,
                      (2, 3, 4), (enums.GL_SHORT, enums.GL_INT, enums.GL_FLOAT, enums.GL_DOUBLE))

    @_entry()
    def glNormalPointer(self, type: int, stride: int, pointer: Sequence[float]) -> None:
        """Point GL_NORMAL_ARRAY at ``pointer``: 3 components of ``type`` an element, ``stride`` bytes apart (§2.8)."""
        self._pointer("glNormalPointer", enums.GL_NORMAL_ARRAY, 3, type, int(stride), pointer, (3,),
                      (enums.GL_BYTE, enums.GL_SHORT, enums.GL_INT, enums.GL_FLOAT, enums.GL_DOUBLE))

    @_entry()
    def glColorPointer(self, size: int, type: int, stride: int, pointer: Sequence[float]) -> None:
        """Point GL_COLOR_ARRAY at ``pointer``: ``size`` components of ``type`` an element, ``stride`` bytes
        apart (§2.8)."""
        self._pointer("glColorPointer", enums.GL_COLOR_ARRAY, int(size), type, int(stride), pointer,
                      (3, 4), tuple(ARRAY_TYPES))

    def _enabled_arrays(self) -> dict[int, ClientArray]:
        """The client arrays that a draw reads: enabled and given a pointer."""
        return {array: self.arrays[array] for array in CLIENT_ARRAYS
                if array in self.client_enabled and array in self.arrays}

    def _array_element(self, i: int) -> None:
        """What glArrayElement(i) does (§2.8): set the enabled arrays' current values, then a vertex."""
        arrays = self._enabled_arrays()
        if enums.GL_NORMAL_ARRAY in arrays:
            normal = arrays[enums.GL_NORMAL_ARRAY]
            self.current_normal = _normalized(normal.rows()[i], normal.gl_type)
        if enums.GL_COLOR_ARRAY in arrays:
            color = arrays[enums.GL_COLOR_ARRAY]
            rgba = _normalized(color.rows()[i], color.gl_type)
            self.current_color = np.append(rgba, 1.0) if color.size == 3 else rgba
            self._track_color()
        if enums.GL_VERTEX_ARRAY in arrays:
            vertex = arrays[enums.GL_VERTEX_ARRAY]
            position = np.array([0.0, 0.0, 0.0, 1.0])
            position[:vertex.size] = vertex.rows()[i]
            if self._batch is not None:      # outside glBegin/glEnd a vertex does nothing (§2.6.3)
                self._batch.add(position, self.current_normal, self.current_color, self.materials,
                                self.unspecified & ~self._array_values())

    def _array_values(self) -> int:
        """The UNSPECIFIED_* bits of the current values that enabled arrays supply."""
        supplied = {enums.GL_COLOR_ARRAY: UNSPECIFIED_COLOR, enums.GL_NORMAL_ARRAY: UNSPECIFIED_NORMAL}
        return sum(supplied.get(array, 0) for array in self._enabled_arrays())

    @_entry(inside_begin=True)
    def glArrayElement(self, i: int) -> None:
        """Element i of the enabled arrays (§2.8): their normal and colour become current (no
        longer unspecified), then, with GL_VERTEX_ARRAY enabled, a vertex as glVertex makes one.

        GL 1.5 names no error for any i (later reference pages allow GL_INVALID_VALUE for a
        negative one).  An i outside an enabled array's elements reads memory the arrays do not
        hold, which GL leaves undefined; the model refuses it as glDrawArrays does past the end."""
        i = int(i)
        for array in self._enabled_arrays().values():
            if not 0 <= i < array.count():
                raise invalid_value("glArrayElement", f"index {i} outside an array of {array.count()} "
                                                      f"elements (GL would read out of bounds)")
        self.unspecified &= ~self._array_values()
        self._array_element(i)

    def _array_vertices(self, indices: np.ndarray | slice) -> Vertices:
        """The vertices that glArrayElement of each of ``indices`` (M,) in turn makes (§2.8), all
        at once: each enabled array's elements and the current values for the others
        (``_vertices``).  ``indices`` may be a slice (glDrawArrays's consecutive elements, read
        without gathering).  GL_VERTEX_ARRAY is enabled."""
        arrays = self._enabled_arrays()
        vertex, normal = arrays[enums.GL_VERTEX_ARRAY], arrays.get(enums.GL_NORMAL_ARRAY)
        coordinates = vertex.rows()[indices]
        normals = colors = None
        floats = (enums.GL_FLOAT, enums.GL_DOUBLE)
        if numba_imports() and vertex.gl_type in floats and (normal is None or normal.gl_type in floats):
            from . import array_kernel  # GLfloat and GLdouble values as they are, in one pass

            positions, normals = array_kernel.read(coordinates, None if normal is None else normal.rows()[indices])
        else:
            positions = np.empty((len(coordinates), 4))
            for axis in range(4):               # a column at a time: quicker in numpy
                positions[:, axis] = coordinates[:, axis] if axis < vertex.size else (0.0, 0.0, 0.0, 1.0)[axis]
            if normal is not None:
                normals = _normalized(normal.rows()[indices], normal.gl_type)
        if enums.GL_COLOR_ARRAY in arrays:
            color = arrays[enums.GL_COLOR_ARRAY]
            colors = np.ones((len(coordinates), 4))
            colors[:, :color.size] = _normalized(color.rows()[indices], color.gl_type)
        return self._vertices(positions, normals, colors, self.unspecified & ~self._array_values())

    def _vertices(self, positions: np.ndarray, normals: np.ndarray | None, colors: np.ndarray | None,
                  unspecified: int) -> Vertices:
        """The pipeline's Vertices at ``positions`` (N, 4) object coordinates with ``normals``
        (N, 3) and ``colors`` (N, 4), the current normal and colour where None, and each face's
        material, with the parameters that colour material tracks (§2.14.3) taken from each
        vertex's colour where ``colors`` gives it (without, the materials track the current
        colour already); ``unspecified``: the UNSPECIFIED_* bits of every vertex."""
        count = len(positions)
        tracked: tuple[int, ...] = ()
        if colors is None:
            colors = np.broadcast_to(self.current_color, (count, 4))
        elif self.is_on(enums.GL_COLOR_MATERIAL):
            tracked = self.color_material.faces()
        if normals is None:
            normals = np.broadcast_to(self.current_normal, (count, 3))
        front, back = (material_rows(self.materials[face], count, colors if face in tracked else None,
                                     self.color_material.mode) for face in (0, 1))
        # Read-only from here on: float64 arrays (and the current values' broadcast views) as they are.
        return Vertices(positions, np.asarray(normals, np.float64), np.asarray(colors, np.float64), front, back,
                        np.broadcast_to(np.int64(unspecified), (count,)))

    def _draw(self, function: str, mode: int, indices: np.ndarray, elements: bool = False) -> None:
        if int(mode) not in PRIMITIVE_MODES:
            raise invalid_enum(function, "mode", mode)
        arrays = self._enabled_arrays()
        lowest, highest = (int(indices.min()), int(indices.max())) if indices.size and arrays else (0, -1)
        for array in arrays.values():
            if highest >= array.count():
                raise invalid_value(function, f"index {highest} past the end of an array "
                                              f"of {array.count()} elements (GL would read out of bounds)")
            if lowest < 0:
                raise invalid_value(function, f"index {lowest} before the start of an array "
                                              "(GL would read out of bounds)")
        batch = Batch(int(mode), elements=elements)
        if len(indices) and enums.GL_VERTEX_ARRAY in arrays:
            if elements:       # each distinct element once (Batch.shared)
                distinct, shared = np.unique(indices, return_inverse=True)
                batch.extend(self._array_vertices(distinct), shared.reshape(-1))
            else:               # glDrawArrays: consecutive elements
                batch.extend(self._array_vertices(slice(int(indices[0]), int(indices[-1]) + 1)))
        if len(indices):
            # The spec leaves the current values the arrays supplied unspecified (the bounds of
            # the vertices that use them are open); the prediction takes Mesa's: the values
            # from before the draw, which tracking colour material follows again.
            self.unspecified |= self._array_values()
            self._track_color()
        self.pipeline.run(batch)

    @_entry()
    def glDrawArrays(self, mode: int, first: int, count: int) -> None:
        """Draw a primitive of ``mode`` from elements ``first`` .. ``first + count - 1`` of the enabled arrays
        (§2.8)."""
        if count < 0:
            raise invalid_value("glDrawArrays", f"count {count} < 0")
        self._draw("glDrawArrays", mode, np.arange(int(first), int(first) + int(count)))

    @_entry()
    def glDrawElements(self, mode: int, count: int, type: int, indices: Sequence[int]) -> None:
        """Draw a primitive of ``mode`` from the elements named by ``count`` ``indices`` of ``type`` (§2.8)."""
        if count < 0:
            raise invalid_value("glDrawElements", f"count {count} < 0")
        if int(type) not in INDEX_TYPES:
            raise invalid_enum("glDrawElements", "type", type)
        index_array = np.asarray(indices).reshape(-1).astype(ARRAY_TYPES[int(type)])[: int(count)]
        self._draw("glDrawElements", mode, index_array.astype(np.int64), elements=True)

    # -- feedback (§5.3) ----------------------------------------------------------------------

    @_entry()
    def glFeedbackBuffer(self, size: int, type: int) -> np.ndarray:
        """Returns the float32 buffer (size,) that feedback mode fills, with values of ``type`` (§5.3)."""
        if self.render_mode == enums.GL_FEEDBACK:
            raise invalid_operation("glFeedbackBuffer", "called in feedback mode")
        if int(type) not in FEEDBACK_TYPES:
            raise invalid_enum("glFeedbackBuffer", "type", type)
        if size < 0:
            raise invalid_value("glFeedbackBuffer", f"size {size} < 0")
        self.feedback = FeedbackBuffer(int(size), int(type))
        return self.feedback.values

    @_entry(failed=lambda ctx, mode: 0)
    def glRenderMode(self, mode: int) -> int:
        """Switch GL_RENDER / GL_FEEDBACK; leaving feedback returns the values written, or -1 on
        overflow (§5.3)."""
        mode = int(mode)
        if mode not in (enums.GL_RENDER, enums.GL_FEEDBACK, enums.GL_SELECT):
            raise invalid_enum("glRenderMode", "mode", mode)
        if mode == enums.GL_SELECT:
            raise invalid_enum("glRenderMode", "mode (selection is not modelled)", mode)
        if mode == enums.GL_FEEDBACK and self.feedback is None:
            raise invalid_operation("glRenderMode", "GL_FEEDBACK without a glFeedbackBuffer")
        result = 0
        if self.render_mode == enums.GL_FEEDBACK and self.feedback is not None:
            result = -1 if self.feedback.overflow else self.feedback.count
        if mode == enums.GL_FEEDBACK and self.feedback is not None:
            self.feedback.reset()
            self.pipeline.begin_feedback()
        self.render_mode = mode
        return result

    @_entry()
    def glPassThrough(self, token: float) -> None:
        """In feedback mode, write GL_PASS_THROUGH_TOKEN and ``token`` to the feedback buffer (§5.3)."""
        if self.render_mode == enums.GL_FEEDBACK and self.feedback is not None:
            self.feedback.pass_through(token)
            self.pipeline.feedback_sources.append(None)

    @_entry()
    def glFlush(self) -> None:
        """Nothing to wait for: the model executes each command when called (§5.5)."""
        pass

    @_entry()
    def glFinish(self) -> None:
        """Nothing to wait for: the model executes each command when called (§5.5)."""
        pass

    @_entry()
    def glHint(self, target: int, mode: int) -> None:
        """Accepted and ignored, as GL may (§5.6); GL_INVALID_ENUM for a ``mode`` not one of the three."""
        if int(mode) not in (enums.GL_FASTEST, enums.GL_NICEST, enums.GL_DONT_CARE):
            raise invalid_enum("glHint", "mode", mode)

    # -- framebuffer (§4.2.3, §4.3.1) ---------------------------------------------------------

    @_entry()
    def glClearColor(self, red: float, green: float, blue: float, alpha: float) -> None:
        """Set the colour glClear writes, each component clamped to [0, 1] (§4.2.3)."""
        self.clear_color = np.clip(_f32(np.array([red, green, blue, alpha], dtype=np.float64)), 0, 1)

    @_entry()
    def glClearDepth(self, depth: float) -> None:
        """Set the depth glClear writes, clamped to [0, 1] (§4.2.3)."""
        self.clear_depth = float(np.clip(depth, 0.0, 1.0))

    @_entry()
    def glDepthFunc(self, func: int) -> None:
        """Set the depth test's comparison (GL_LESS ...), applied while GL_DEPTH_TEST is on (§4.1.6)."""
        if int(func) not in DEPTH_FUNCS:
            raise invalid_enum("glDepthFunc", "func", func)
        self.depth_func = int(func)

    @_entry()
    def glDepthMask(self, flag: int) -> None:
        """Whether fragments and glClear write the depth buffer (§4.2.2)."""
        self.depth_mask = bool(flag)

    # -- per-fragment state, held but not applied (fragment.py) ---------------------------------

    @_entry()
    def glScissor(self, x: int, y: int, width: int, height: int) -> None:
        """Set the scissor box; held and queried, the rasterizer does not apply the test (§4.1.2)."""
        if width < 0 or height < 0:
            raise invalid_value("glScissor", f"negative width or height ({width}, {height})")
        self.scissor_box = np.array([int(x), int(y), int(width), int(height)], dtype=np.int64)

    @_entry()
    def glColorMask(self, red: int, green: int, blue: int, alpha: int) -> None:
        """Which colour components are written; held, and anything but all true leaves pixels unmodelled (§4.2.2)."""
        self.color_mask = np.array([bool(red), bool(green), bool(blue), bool(alpha)])

    @_entry()
    def glBlendFunc(self, sfactor: int, dfactor: int) -> None:
        """Set the blend factors; held and queried, the rasterizer does not blend (§4.1.8)."""
        if int(sfactor) not in SOURCE_FACTORS:
            raise invalid_enum("glBlendFunc", "sfactor", sfactor)
        if int(dfactor) not in DESTINATION_FACTORS:
            raise invalid_enum("glBlendFunc", "dfactor", dfactor)
        self.blend_func = (int(sfactor), int(dfactor))

    @_entry()
    def glAlphaFunc(self, func: int, ref: float) -> None:
        """Set the alpha test's comparison and reference (clamped to [0, 1]); held, not applied (§4.1.4)."""
        if int(func) not in DEPTH_FUNCS:
            raise invalid_enum("glAlphaFunc", "func", func)
        self.alpha_func = (int(func), float(np.clip(np.float32(ref), 0.0, 1.0)))   # §4.1.4: clamped

    @_entry()
    def glLogicOp(self, opcode: int) -> None:
        """Set the logic operation; held and queried, not applied (§4.1.10)."""
        if int(opcode) not in LOGIC_OPS:
            raise invalid_enum("glLogicOp", "opcode", opcode)
        self.logic_op = int(opcode)

    @_entry()
    def glPolygonOffset(self, factor: float, units: float) -> None:
        """Set the polygon offset factor and units; held and queried, not applied (§3.5.5)."""
        self.polygon_offset = (float(np.float32(factor)), float(np.float32(units)))

    @_entry()
    def glPolygonMode(self, face: int, mode: int) -> None:
        """§3.5.4: the mode of front, back or both faces' polygons; GL_FILL is what the model
        rasterizes, GL_POINT and GL_LINE are held and leave a draw's pixels unmodelled."""
        if int(face) not in (enums.GL_FRONT, enums.GL_BACK, enums.GL_FRONT_AND_BACK):
            raise invalid_enum("glPolygonMode", "face", face)
        if int(mode) not in (enums.GL_POINT, enums.GL_LINE, enums.GL_FILL):
            raise invalid_enum("glPolygonMode", "mode", mode)
        front, back = self.polygon_mode
        self.polygon_mode = (front if int(face) == enums.GL_BACK else int(mode),
                             back if int(face) == enums.GL_FRONT else int(mode))

    @_entry()
    def glClear(self, mask: int) -> None:
        """Clear the buffers of ``mask`` (colour, depth) to the clear values, the depth mask applying (§4.2.3)."""
        known = enums.GL_COLOR_BUFFER_BIT | enums.GL_DEPTH_BUFFER_BIT | enums.GL_STENCIL_BUFFER_BIT \
            | enums.GL_ACCUM_BUFFER_BIT
        if int(mask) & ~known:
            raise invalid_value("glClear", f"mask 0x{int(mask):X} has unknown bits")
        if self.render_mode != enums.GL_RENDER:
            return
        # The scissor test and the colour mask apply to clearing (§4.2.3); the model applies neither.
        self.note_unapplied(frozenset({enums.GL_SCISSOR_TEST}), drawing=False)
        # The depth mask applies to clearing too (§4.2.3).
        self.framebuffer.clear(bool(mask & enums.GL_COLOR_BUFFER_BIT),
                               bool(mask & enums.GL_DEPTH_BUFFER_BIT) and self.depth_mask,
                               self.clear_color, self.clear_depth)

    @_entry()
    def glReadPixels(self, x: int, y: int, width: int, height: int, format: int, type: int) -> np.ndarray:
        """The predicted pixels, (height, width, 4) uint8, row 0 at the bottom (GL_RGBA/GL_UNSIGNED_BYTE; §4.3.2)."""
        if int(format) != enums.GL_RGBA or int(type) != enums.GL_UNSIGNED_BYTE:
            raise invalid_enum("glReadPixels", "format/type (the model reads GL_RGBA, GL_UNSIGNED_BYTE)", format)
        if width < 0 or height < 0:
            raise invalid_value("glReadPixels", "negative width or height")
        return self.framebuffer.read(int(x), int(y), int(width), int(height))

    def pixel_bounds(self, x: int, y: int, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi): (height, width, 4) uint8, every value a conforming implementation may produce."""
        return self.framebuffer.bounds(int(x), int(y), int(width), int(height))

    # -- the model's own calls: batch lighting and what it knows of feedback and pixels ----------

    def light(self, positions: Any, normals: Any, colors: Any = None, bounds: bool = False) -> Lighting:
        """Light N vertices under the current state, as a draw of them lights them (§2.14.1).

        positions: (N, 3) or (N, 4) object coordinates (w 1 where not given).  normals: (N, 3)
        object-space normals, transformed by the modelview's inverse transpose and normalized or
        rescaled as GL_NORMALIZE and GL_RESCALE_NORMAL say (§2.11.3).  colors: (N, 4) the
        vertices' colours, which colour material applies where GL_COLOR_MATERIAL is on
        (§2.14.3); None takes the current colour for all.  bounds: also compute the colours'
        bounds (``Lighting.front_lo`` ...), whether or not the context computes its own.
        The lights, materials, light model, colour material and the modelview are the
        context's; the colours equal, bit for bit, those its feedback (§5.3) returns for the
        same vertices drawn with the same normals and colours.  Returns a ``Lighting``.

            ctx = glfixed_ref.Context(); ctx.glEnable(GL_LIGHTING); ctx.glEnable(GL_LIGHT0)
            lit = ctx.light(positions, normals)        # lit.front: (N, 4)
        """
        points = _batch_rows("positions", positions, (3, 4), None)
        rows = np.hstack([points, np.ones((len(points), 1))]) if points.shape[1] == 3 else points
        normal_rows = _batch_rows("normals", normals, (3,), len(rows))
        color_rows = None if colors is None else _batch_rows("colors", colors, (4,), len(rows))
        given = UNSPECIFIED_NORMAL | (0 if color_rows is None else UNSPECIFIED_COLOR)
        vertices = self._vertices(rows, normal_rows, color_rows, self.unspecified & ~given)
        front, back = self.pipeline.light(vertices, bounds=bool(bounds))
        def of(lit: Lit | None, name: str, wanted: bool = True) -> np.ndarray | None:
            return getattr(lit, name) if lit is not None and wanted else None
        return Lighting(front.primary, of(back, "primary"), front.secondary, of(back, "secondary"),
                        of(front, "primary_lo", bounds), of(front, "primary_hi", bounds),
                        of(back, "primary_lo", bounds), of(back, "primary_hi", bounds))

    def feedback_records(self) -> list[VertexRecord | None]:
        """What the model knows of each value group of the feedback buffer since
        glRenderMode(GL_FEEDBACK), in buffer order: a ``pipeline.VertexRecord`` per vertex (its
        colour's bounds, REASON_* flags, lit terms), None per glPassThrough token."""
        return self.pipeline.feedback_records()

    def optional_feedback(self) -> list[tuple[np.ndarray, np.ndarray, list[VertexRecord]]]:
        """The polygons of the feedback since glRenderMode(GL_FEEDBACK) that the prediction culls
        but GL may return, finding them facing the other way (their signed area within rounding
        of 0, §2.14.1): each as its window coordinates (n, 3), colours (n, 4) and vertex records."""
        return list(self.pipeline.optional_feedback)

    def pixel_reasons(self, x: int, y: int, width: int, height: int) -> np.ndarray:
        """Why each pixel's ``pixel_bounds`` are wide: (height, width) uint8 of the flags of
        ``raster.REASON_NAMES`` (edge, split, tie, vertex, depth, facing), 0 where lo == hi."""
        return self.framebuffer.reasons(int(x), int(y), int(width), int(height))

    # -- state queries (§6.1) -----------------------------------------------------------------

    # Each returns what PyOpenGL returns (``queries.returned``): a numpy scalar for one value,
    # (4, 4) for a matrix, (n,) otherwise; zeros of that form where the call errs.

    @_entry(failed=lambda ctx, pname: ctx.queries.zeros(pname, np.float32))
    def glGetFloatv(self, pname: int) -> Returned:
        """``pname``'s value, float32, as PyOpenGL returns it (§6.1.2)."""
        return returned(self.queries.get("glGetFloatv", int(pname)), np.float32)

    @_entry(failed=lambda ctx, pname: ctx.queries.zeros(pname, np.float64))
    def glGetDoublev(self, pname: int) -> Returned:
        """``pname``'s value, float64, as PyOpenGL returns it (§6.1.2)."""
        return returned(self.queries.get("glGetDoublev", int(pname)), np.float64)

    @_entry(failed=lambda ctx, pname: ctx.queries.zeros(pname, np.int32))
    def glGetIntegerv(self, pname: int) -> Returned:
        """``pname``'s value, int32: colours, normals and depths mapped linearly (§6.1.2)."""
        return returned(self.queries.get_integer(int(pname)), np.int32)

    @_entry(failed=lambda ctx, pname: ctx.queries.zeros(pname, np.uint8))
    def glGetBooleanv(self, pname: int) -> Returned:
        """``pname``'s value, uint8 GL_TRUE or GL_FALSE (non-zero is GL_TRUE, §6.1.2)."""
        return returned(self.queries.get("glGetBooleanv", int(pname)) != 0, np.uint8)


def _normalized(row: np.ndarray, gl_type: int) -> np.ndarray:
    """Colour and normal components (an array element's, or a glColor/glNormal call's) to floats:
    integers map linearly to [0, 1] (unsigned, c/(2^b - 1)) or [-1, 1] (signed, (2c + 1)/(2^b - 1))
    by Table 2.9 (§2.7, §2.8); floats as a GLfloat or GLdouble holds them.  Always a new array
    (never a view of a client array's memory: GL reads it when the command executes)."""
    values = np.array(row, dtype=np.float64)
    if gl_type in (enums.GL_FLOAT, enums.GL_DOUBLE):
        # A float32 array's elements (a GL_FLOAT client array's) are GLfloat values already.
        return values if gl_type == enums.GL_DOUBLE or getattr(row, "dtype", None) == np.float32 else _f32(values)
    info = np.iinfo(ARRAY_TYPES[gl_type])
    return integer_to_float(values, info.bits, signed=info.min < 0)


def _parameters(values: Any, count: int, gl_type: int, function: str) -> np.ndarray:
    """The first ``count`` of ``values`` as parameters of ``gl_type`` hold them: (count,) float64.

    GL_FLOAT rounds to float32 and GL_DOUBLE keeps them; an integer type (its values integers,
    as the entry point's annotations ask, ``arguments.py``) takes those in its range only
    (Table 2.2), anything else being a malformed call (TypeError naming the range)."""
    if gl_type == enums.GL_FLOAT and type(values) is tuple and len(values) == count:
        # The scalar forms' common case (glVertex3f ...), without numpy's per-call cost: the C
        # float conversion of ``array.array`` rounds as numpy's float32 does (inf beyond its range).
        return np.array(typed_array("f", values).tolist())
    v = _floats(values, count, function)
    if gl_type == enums.GL_FLOAT:
        return _f32(v)
    if gl_type == enums.GL_DOUBLE:
        return v
    info = np.iinfo(ARRAY_TYPES[gl_type])
    if not np.all((v >= info.min) & (v <= info.max)):
        raise TypeError(f"{function}: expected integers in [{info.min}, {info.max}], got {v.tolist()}")
    return v

