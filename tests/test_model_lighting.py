"""The model's lighting against the equation of §2.14.1 of the GL 1.5 specification.

    c = e_cm + a_cm a_cs + sum_i att_i spot_i [a_cm a_cli + (n . VP_i) d_cm d_cli
                                              + f_i (n . h_i)^s_rm s_cm s_cli]

Each test isolates terms in a "dark" scene (every colour zero but the ones under test), lights
one point and reads its colour back from feedback (GL_3D_COLOR, §5.3).  Expected values are
worked by hand in the test, or with mpmath at 50 digits where the arithmetic is messy.  The
feedback buffer holds float32, so comparisons allow float32 rounding and nothing more.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import mpmath
import numpy as np
import pytest

import glfixed_ref as gl
from glfixed_ref import Context

mpmath.mp.dps = 50
BLACK = (0.0, 0.0, 0.0, 1.0)


def dark(**light_model: object) -> Context:
    """Lighting and LIGHT0 on, every colour of the equation black: tests turn on what they test."""
    ctx = Context(8, 8)
    ctx.glEnable(gl.GL_LIGHTING)
    ctx.glEnable(gl.GL_LIGHT0)
    ctx.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, BLACK)
    for pname in (gl.GL_AMBIENT, gl.GL_DIFFUSE, gl.GL_SPECULAR, gl.GL_EMISSION):
        ctx.glMaterialfv(gl.GL_FRONT_AND_BACK, pname, BLACK)
    for pname in (gl.GL_AMBIENT, gl.GL_DIFFUSE, gl.GL_SPECULAR):
        ctx.glLightfv(gl.GL_LIGHT0, pname, BLACK)
    assert ctx.glGetError() == gl.GL_NO_ERROR
    return ctx


def lit(ctx: Context, normal: Sequence[float] = (0, 0, 1), vertex: Sequence[float] = (0, 0, 0)) -> np.ndarray:
    """The lit RGBA (4,) of one point, from GL_3D_COLOR feedback: [POINT_TOKEN, x, y, z, r, g, b, a]."""
    buf = ctx.glFeedbackBuffer(64, gl.GL_3D_COLOR)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    ctx.glBegin(gl.GL_POINTS)
    ctx.glNormal3f(*normal)
    ctx.glVertex3f(*vertex)
    ctx.glEnd()
    count = ctx.glRenderMode(gl.GL_RENDER)
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert count == 8 and buf[0] == gl.GL_POINT_TOKEN
    return buf[4:8].astype(np.float64)


def f32(values: Sequence[float] | float) -> object:
    """Equal up to float32 rounding (inputs go through GLfloat, results through a float buffer)."""
    return pytest.approx(np.asarray(values, dtype=np.float64), rel=1e-6, abs=1e-6)


def mp_unit(v: Sequence) -> list:
    norm = mpmath.sqrt(sum(mpmath.mpf(x) ** 2 for x in v))
    return [mpmath.mpf(x) / norm for x in v]


def mp_dot(a: Sequence, b: Sequence) -> mpmath.mpf:
    return sum(mpmath.mpf(x) * mpmath.mpf(y) for x, y in zip(a, b))


def light0(ctx: Context, **params: Sequence[float] | float) -> None:
    for name, value in params.items():
        pname = getattr(gl, "GL_" + name.upper())
        if isinstance(value, (int, float)):
            ctx.glLightf(gl.GL_LIGHT0, pname, value)
        else:
            ctx.glLightfv(gl.GL_LIGHT0, pname, value)


def material(ctx: Context, face: int = gl.GL_FRONT_AND_BACK, **params: Sequence[float] | float) -> None:
    for name, value in params.items():
        pname = getattr(gl, "GL_" + name.upper())
        if isinstance(value, (int, float)):
            ctx.glMaterialf(face, pname, value)
        else:
            ctx.glMaterialfv(face, pname, value)


# -- emission and ambient ---------------------------------------------------------------------

def test_emission_alone() -> None:
    ctx = dark()
    material(ctx, emission=(0.25, 0.5, 0.75, 0.0), diffuse=(0, 0, 0, 0.5))
    # c = e_cm; alpha is the diffuse material's alpha (§2.14.1), not the emission's.
    assert lit(ctx) == f32((0.25, 0.5, 0.75, 0.5))


def test_scene_ambient() -> None:
    ctx = dark()
    ctx.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, (0.5, 0.5, 0.25, 1))
    material(ctx, ambient=(0.5, 0.25, 1.0, 1))
    # a_cm * a_cs = (.5*.5, .25*.5, 1*.25) = (.25, .125, .25)
    assert lit(ctx)[:3] == f32((0.25, 0.125, 0.25))


@pytest.mark.parametrize("enabled", [True, False])
def test_light_ambient(enabled: bool) -> None:
    ctx = dark()
    material(ctx, ambient=(0.5, 0.5, 0.5, 1))
    light0(ctx, ambient=(0.5, 0.25, 0.125, 1))
    if not enabled:
        ctx.glDisable(gl.GL_LIGHT0)
    # a_cm * a_cli = (.25, .125, .0625), independent of the normal; a disabled light adds nothing.
    expected = (0.25, 0.125, 0.0625) if enabled else (0, 0, 0)
    assert lit(ctx, normal=(0, 0, -1))[:3] == f32(expected)


# -- diffuse ----------------------------------------------------------------------------------

@pytest.mark.parametrize("position, normal, n_dot_vp", [
    ((0, 0, 1, 0), (0, 0, 1), 1.0),
    ((0, 0, 2, 0), (0.6, 0, 0.8), 0.8),        # VP is the normalised direction: (0, 0, 1)
    ((3, 0, 4, 0), (0, 0, 1), 0.8),            # VP = (3, 0, 4) / 5
    ((3, 0, 4, 0), (1, 0, 0), 0.6),
    ((0, 0, 1, 0), (0, 0, -1), 0.0),           # n . VP = -1 -> max(., 0) = 0
    ((1, 0, 0, 0), (0, 0, 1), 0.0),            # perpendicular
])
def test_lambert_diffuse(position: tuple, normal: tuple, n_dot_vp: float) -> None:
    ctx = dark()
    material(ctx, diffuse=(0.5, 0.25, 1.0, 1))
    light0(ctx, diffuse=(1.0, 1.0, 0.5, 1), position=position)
    # (n ⊙ VP) d_cm d_cli = n_dot_vp * (.5, .25, .5)
    assert lit(ctx, normal)[:3] == f32(np.array([0.5, 0.25, 0.5]) * n_dot_vp)


# -- specular ---------------------------------------------------------------------------------

@pytest.mark.parametrize("shininess", [0.0, 1.0, 10.0, 128.0])
def test_specular_infinite_viewer(shininess: float) -> None:
    """VP = (3, 0, 4)/5 = (.6, 0, .8); h = VP + (0, 0, 1) = (.6, 0, 1.8); with n = (0, 0, 1),
    (n . h/|h|)^2 = 1.8^2 / (.36 + 3.24) = 3.24 / 3.6 = 0.9, so the specular factor is 0.9^(s/2)."""
    ctx = dark()
    material(ctx, specular=(1.0, 0.5, 0.25, 1), shininess=shininess)
    light0(ctx, specular=(0.5, 1.0, 1.0, 1), position=(3, 0, 4, 0))
    factor = 0.9 ** (shininess / 2)
    assert lit(ctx)[:3] == f32(np.array([0.5, 0.5, 0.25]) * factor)


@pytest.mark.parametrize("vertex", [(0.5, 0.0, -0.5), (-0.25, 0.5, -0.75)])
def test_specular_local_viewer(vertex: tuple) -> None:
    """With GL_LIGHT_MODEL_LOCAL_VIEWER, h = VP + unit(-V) (the eye is at the origin)."""
    ctx = dark()
    ctx.glLightModeli(gl.GL_LIGHT_MODEL_LOCAL_VIEWER, 1)
    material(ctx, specular=(1, 1, 1, 1), shininess=20.0)
    light0(ctx, specular=(1, 1, 1, 1), position=(3, 0, 4, 0))
    vp = mp_unit((3, 0, 4))
    eye = mp_unit([-mpmath.mpf(float(np.float32(c))) for c in vertex])
    h = mp_unit([a + b for a, b in zip(vp, eye)])
    expected = float(mp_dot((0, 0, 1), h) ** 20)
    assert lit(ctx, vertex=vertex)[:3] == f32([expected] * 3)
    # and it differs from the infinite viewer's 0.9^10, so the test can tell them apart
    assert abs(expected - 0.9**10) > 1e-3


@pytest.mark.parametrize("normal, expected", [
    # Light along +x: VP = (1, 0, 0), h = (1, 0, 1)/sqrt(2).
    ((0.28, 0.0, 0.96), ((0.28 + 0.96) / 2**0.5) ** 4),   # n . VP = .28 > 0: f = 1
    ((-0.28, 0.0, 0.96), 0.0),                              # n . VP < 0 though n . h > 0: f = 0
    ((0.0, 0.0, 1.0), 0.0),                                 # n . VP = 0 exactly: f = 0
])
def test_specular_switched_off_where_n_dot_vp_is_not_positive(normal: tuple, expected: float) -> None:
    ctx = dark()
    material(ctx, specular=(1, 1, 1, 1), shininess=4.0)
    light0(ctx, specular=(1, 1, 1, 1), position=(1, 0, 0, 0))
    assert lit(ctx, normal)[:3] == f32([expected] * 3)


# -- positional lights, attenuation, spot -----------------------------------------------------

@pytest.mark.parametrize("position, vertex, n_dot_vp", [
    ((1.5, 0, 2, 0), (0, 0, 0), 0.8),            # directional: VP = (1.5, 0, 2)/2.5
    ((1.5, 0, 2, 0), (0.5, 0, 0), 0.8),          # directional: the vertex does not matter
    ((1.5, 0, 2, 1), (0, 0, 0), 0.8),            # positional: P - V = (1.5, 0, 2), |.| = 2.5
    ((1.5, 0, 2, 1), (0.5, 0, 0), 2 / 5**0.5),   # P - V = (1, 0, 2): n . VP = 2/sqrt(5)
    ((3, 0, 4, 2), (0.5, 0, 0), 2 / 5**0.5),     # w = 2: the point is (1.5, 0, 2)
])
def test_directional_and_positional(position: tuple, vertex: tuple, n_dot_vp: float) -> None:
    ctx = dark()
    material(ctx, diffuse=(1, 1, 1, 1))
    light0(ctx, diffuse=(0.5, 0.5, 0.5, 1), position=position)
    assert lit(ctx, vertex=vertex)[:3] == f32([0.5 * n_dot_vp] * 3)


@pytest.mark.parametrize("k, position, att", [
    ((1, 0, 0), (0, 0, 4, 1), 1.0),
    ((0.5, 0, 0), (0, 0, 4, 1), 2.0 * 0.25),     # 1/0.5 = 2, times the 0.25 of the colours below
    ((0, 1, 0), (0, 0, 4, 1), 1 / 4),            # d = 4: 1/(k1 d)
    ((0, 0, 1), (0, 0, 2, 1), 1 / 4),            # d = 2: 1/(k2 d^2)
    ((1, 0.5, 0.25), (0, 0, 2, 1), 1 / 3),       # 1/(1 + .5*2 + .25*4) = 1/3
    ((1, 0.5, 0.25), (0, 3, 4, 1), 1 / (1 + 2.5 + 6.25)),   # d = 5
    ((2, 1, 1), (0, 0, 4, 0), 1.0),              # directional: no attenuation (att = 1)
])
def test_attenuation(k: tuple, position: tuple, att: float) -> None:
    """att = 1/(k0 + k1 d + k2 d^2) scales the ambient as well as the diffuse term (§2.14.1)."""
    ctx = dark()
    material(ctx, ambient=(0.25, 0.25, 0.25, 1))
    light0(ctx, ambient=(1, 1, 1, 1), position=position, constant_attenuation=k[0],
           linear_attenuation=k[1], quadratic_attenuation=k[2])
    expected = att if k == (0.5, 0, 0) else 0.25 * att
    assert lit(ctx, normal=(0, 0, -1))[:3] == f32([expected] * 3)


@pytest.mark.parametrize("exponent", [0.0, 2.0, 10.0])
@pytest.mark.parametrize("vertex_x, direction, cutoff, inside", [
    (0.0, (0, 0, -1), 20.0, True),     # on the axis: unit(V - P) . s = 1
    (0.5, (0, 0, -1), 20.0, True),     # 2 / sqrt(4.25) = .970 >= cos 20 = .940
    (1.0, (0, 0, -1), 20.0, False),    # 2 / sqrt(5) = .894 < cos 20
    (0.0, (0, 0, 1), 90.0, False),     # behind: the dot is -1 < cos 90 = 0
    (0.0, (0, 0, 1), 180.0, True),     # cutoff 180: spot = 1 whatever the direction and exponent
    (0.5, (0, 0, -2), 20.0, True),     # the spot direction is normalised
])
def test_spot(exponent: float, vertex_x: float, direction: tuple, cutoff: float, inside: bool) -> None:
    """Light at P = (0, 0, 2); vertex V = (x, 0, 0): unit(V - P) = (x, 0, -2)/sqrt(x^2 + 4).
    spot = (unit(V - P) . s)^exponent inside the cone, 0 outside, and it scales the ambient too."""
    ctx = dark()
    material(ctx, ambient=(0.5, 0.5, 0.5, 1))
    light0(ctx, ambient=(1, 1, 1, 1), position=(0, 0, 2, 1), spot_direction=direction,
           spot_cutoff=cutoff, spot_exponent=exponent)
    if cutoff == 180.0:
        spot = 1.0
    elif inside:
        dot = mp_dot(mp_unit((vertex_x, 0, -2)), mp_unit(direction))
        spot = float(dot ** mpmath.mpf(exponent))
    else:
        spot = 0.0
    assert lit(ctx, normal=(0, 0, -1), vertex=(vertex_x, 0, 0))[:3] == f32([0.5 * spot] * 3)


# -- colour control, clamping, two-sided lighting --------------------------------------------

def _render_one_colour(ctx: Context) -> int:
    """Draw a quad over the whole window and read the red byte at its centre."""
    ctx.glDisable(gl.GL_DITHER)
    ctx.glBegin(gl.GL_QUADS)
    ctx.glNormal3f(0, 0, 1)
    for x, y in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        ctx.glVertex3f(x, y, 0)
    ctx.glEnd()
    return int(ctx.glReadPixels(4, 4, 1, 1, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE)[0, 0, 0])


@pytest.mark.parametrize("control", [gl.GL_SINGLE_COLOR, gl.GL_SEPARATE_SPECULAR_COLOR])
def test_separate_specular_sums_to_the_same_pixel_without_texture(control: int) -> None:
    """GL_SEPARATE_SPECULAR_COLOR moves the specular term to the secondary colour, added after
    texturing (§3.9): without texture, diffuse .25 + specular .5 gives 255 * .75 = 191.25 -> 191."""
    ctx = dark()
    ctx.glLightModeli(gl.GL_LIGHT_MODEL_COLOR_CONTROL, control)
    material(ctx, diffuse=(0.25, 0.25, 0.25, 1), specular=(0.5, 0.5, 0.5, 1), shininess=0.0)
    light0(ctx, diffuse=(1, 1, 1, 1), specular=(1, 1, 1, 1), position=(0, 0, 1, 0))
    assert _render_one_colour(ctx) == 191


@pytest.mark.parametrize("emission, expected", [
    ((0.75, 0.5, -0.5, 1), (1.0, 1.0, 0.0)),   # .75 + .5 = 1.25 -> 1; 0.5 + .5 = 1; -.5 + .5 = 0
    ((0.25, -1.0, 2.0, 1), (0.75, 0.0, 1.0)),  # -1 + .5 = -.5 -> 0; 2.5 -> 1
])
def test_clamped_to_zero_one(emission: tuple, expected: tuple) -> None:
    ctx = dark()
    ctx.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, (1, 1, 1, 1))
    material(ctx, emission=emission, ambient=(0.5, 0.5, 0.5, 1), diffuse=(0, 0, 0, 3.0))
    # §2.14.6 clamps every component, the diffuse alpha 3 too.
    assert lit(ctx) == f32((*expected, 1.0))


def _triangle_colours(ctx: Context, clockwise: bool) -> np.ndarray:
    """Feedback colours (3, 4) of one triangle with normal (0, 0, 1), wound as asked."""
    corners = [(-0.5, -0.5), (0.5, -0.5), (0.0, 0.5)]
    if clockwise:
        corners.reverse()
    buf = ctx.glFeedbackBuffer(64, gl.GL_3D_COLOR)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    ctx.glBegin(gl.GL_TRIANGLES)
    ctx.glNormal3f(0, 0, 1)
    for x, y in corners:
        ctx.glVertex3f(x, y, 0)
    ctx.glEnd()
    assert ctx.glRenderMode(gl.GL_RENDER) == 2 + 3 * 7
    assert buf[0] == gl.GL_POLYGON_TOKEN and buf[1] == 3
    return buf[2:23].reshape(3, 7)[:, 3:].astype(np.float64)


@pytest.mark.parametrize("two_side, clockwise, expected", [
    # Light from behind the surface: VP = (0, 0, -1).  Front material diffuse .5, back .25/.5/.75.
    (True, True, (0.25, 0.5, 0.75)),   # back face, two-sided: back material with -n: -n . VP = 1
    (True, False, (0.0, 0.0, 0.0)),    # front face: front material, n . VP = -1 -> 0
    (False, True, (0.0, 0.0, 0.0)),    # one-sided: the front colour on both faces
])
def test_two_sided(two_side: bool, clockwise: bool, expected: tuple) -> None:
    ctx = dark()
    ctx.glLightModeli(gl.GL_LIGHT_MODEL_TWO_SIDE, int(two_side))
    material(ctx, gl.GL_FRONT, diffuse=(0.5, 0.5, 0.5, 1.0), emission=(0, 0, 0, 0))
    material(ctx, gl.GL_BACK, diffuse=(0.25, 0.5, 0.75, 0.5))
    light0(ctx, diffuse=(1, 1, 1, 1), position=(0, 0, -1, 0))
    alpha = 0.5 if two_side and clockwise else 1.0
    colours = _triangle_colours(ctx, clockwise)
    assert colours == f32(np.tile((*expected, alpha), (3, 1)))


# -- colour material (§2.14.3) ----------------------------------------------------------------

FACES = {gl.GL_FRONT: (gl.GL_FRONT,), gl.GL_BACK: (gl.GL_BACK,), gl.GL_FRONT_AND_BACK: (gl.GL_FRONT, gl.GL_BACK)}
MODES = {gl.GL_EMISSION: (gl.GL_EMISSION,), gl.GL_AMBIENT: (gl.GL_AMBIENT,), gl.GL_DIFFUSE: (gl.GL_DIFFUSE,),
         gl.GL_SPECULAR: (gl.GL_SPECULAR,), gl.GL_AMBIENT_AND_DIFFUSE: (gl.GL_AMBIENT, gl.GL_DIFFUSE)}
DEFAULT_MATERIAL = {gl.GL_AMBIENT: (0.2, 0.2, 0.2, 1), gl.GL_DIFFUSE: (0.8, 0.8, 0.8, 1),
                    gl.GL_SPECULAR: (0, 0, 0, 1), gl.GL_EMISSION: (0, 0, 0, 1)}


@pytest.mark.parametrize("face", list(FACES))
@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("how", ["enable-takes-current", "color-after-enable", "material-overridden"])
def test_color_material_tracks(face: int, mode: int, how: str) -> None:
    """While GL_COLOR_MATERIAL is on, the chosen parameters of the chosen faces equal the current
    colour at all times (§2.14.3): from glEnable on, after each glColor, and over a glMaterial of
    a tracked parameter.  The other parameters and faces keep their values."""
    ctx = Context()
    colour = (0.25, 0.5, 0.75, 0.125)
    ctx.glColorMaterial(face, mode)
    if how == "enable-takes-current":
        ctx.glColor4f(*colour)
        ctx.glEnable(gl.GL_COLOR_MATERIAL)
    elif how == "color-after-enable":
        ctx.glEnable(gl.GL_COLOR_MATERIAL)
        ctx.glColor4f(*colour)
    else:
        ctx.glColor4f(*colour)
        ctx.glEnable(gl.GL_COLOR_MATERIAL)
        for pname in MODES[mode]:
            ctx.glMaterialfv(gl.GL_FRONT_AND_BACK, pname, (0.9, 0.9, 0.9, 0.9))
    assert ctx.glGetError() == gl.GL_NO_ERROR
    for f in (gl.GL_FRONT, gl.GL_BACK):
        for pname, default in DEFAULT_MATERIAL.items():
            tracked = f in FACES[face] and pname in MODES[mode]
            if tracked:
                expected = colour
            elif how == "material-overridden" and pname in MODES[mode]:
                expected = (0.9, 0.9, 0.9, 0.9)      # the untracked face took the glMaterial
            else:
                expected = default
            assert ctx.glGetMaterialfv(f, pname) == f32(expected), (f, pname)


def test_color_material_stops_tracking_when_disabled() -> None:
    ctx = Context()
    ctx.glColorMaterial(gl.GL_FRONT, gl.GL_DIFFUSE)
    ctx.glEnable(gl.GL_COLOR_MATERIAL)
    ctx.glColor4f(0.5, 0.5, 0.5, 1)
    ctx.glDisable(gl.GL_COLOR_MATERIAL)
    ctx.glColor4f(0.25, 0, 0, 1)
    assert ctx.glGetMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE) == f32((0.5, 0.5, 0.5, 1))


def test_color_material_lights_each_vertex_with_its_colour() -> None:
    """Two points with different glColor under GL_DIFFUSE tracking: d_cm is each one's colour, and
    so is the alpha (the diffuse alpha)."""
    ctx = dark()
    light0(ctx, diffuse=(1, 1, 1, 1), position=(0, 0, 1, 0))
    ctx.glColorMaterial(gl.GL_FRONT, gl.GL_DIFFUSE)
    ctx.glEnable(gl.GL_COLOR_MATERIAL)
    buf = ctx.glFeedbackBuffer(64, gl.GL_3D_COLOR)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    ctx.glBegin(gl.GL_POINTS)
    ctx.glNormal3f(0, 0, 1)
    ctx.glColor4f(0.25, 0.5, 0.75, 0.5)
    ctx.glVertex3f(0, 0, 0)
    ctx.glColor4f(1.0, 0.0, 0.5, 1.0)
    ctx.glVertex3f(0.5, 0, 0)
    ctx.glEnd()
    assert ctx.glRenderMode(gl.GL_RENDER) == 16
    assert buf[:16].reshape(2, 8)[:, 4:] == f32([(0.25, 0.5, 0.75, 0.5), (1.0, 0.0, 0.5, 1.0)])


def test_material_between_begin_and_end_applies_to_later_vertices() -> None:
    ctx = dark()
    material(ctx, emission=(0.25, 0, 0, 1))
    buf = ctx.glFeedbackBuffer(64, gl.GL_3D_COLOR)
    ctx.glRenderMode(gl.GL_FEEDBACK)
    ctx.glBegin(gl.GL_POINTS)
    ctx.glVertex3f(0, 0, 0)
    ctx.glMaterialfv(gl.GL_FRONT, gl.GL_EMISSION, (0, 0.5, 0, 1))
    ctx.glVertex3f(0.5, 0, 0)
    ctx.glEnd()
    assert ctx.glRenderMode(gl.GL_RENDER) == 16
    assert ctx.glGetError() == gl.GL_NO_ERROR
    assert buf[:16].reshape(2, 8)[:, 4:7] == f32([(0.25, 0, 0), (0, 0.5, 0)])


# -- normals (§2.11.3) ------------------------------------------------------------------------

@pytest.mark.parametrize("scale, normal, light, expected", [
    # Non-uniform scale (2, 1, 1): M^-1 = diag(.5, 1, 1); its third row is (0, 0, 1), so f = 1.
    # n = (1, 0, 0) -> n' = n M^-1 = (.5, 0, 0).
    ((2, 1, 1), (1, 0, 0), (1, 0, 0, 0), {"none": 0.5, "rescale": 0.5, "normalize": 1.0, "both": 1.0}),
    # Non-uniform scale (1, 1, 2): M^-1 third row (0, 0, .5): f = 2; n' = (0, 0, .5) -> rescaled to 1.
    ((1, 1, 2), (0, 0, 1), (0, 0, 1, 0), {"none": 0.5, "rescale": 1.0, "normalize": 1.0, "both": 1.0}),
    # Uniform scale 2: M^-1 = I/2, f = 2: rescale restores the length of (.6, 0, .8).
    ((2, 2, 2), (0.6, 0, 0.8), (0, 0, 1, 0), {"none": 0.4, "rescale": 0.8, "normalize": 0.8, "both": 0.8}),
    # No scale, a normal of length 2: GL uses it as it is unless GL_NORMALIZE (rescale f = 1).
    ((1, 1, 1), (0, 0, 2), (0, 0, 1, 0), {"none": 2.0, "rescale": 2.0, "normalize": 1.0, "both": 1.0}),
])
@pytest.mark.parametrize("mode", ["none", "rescale", "normalize", "both"])
def test_normalize_and_rescale(scale: tuple, normal: tuple, light: tuple, expected: dict, mode: str) -> None:
    ctx = dark()
    material(ctx, diffuse=(0.5, 0.5, 0.5, 1))
    light0(ctx, diffuse=(1, 1, 1, 1), position=light)        # set under the identity modelview
    if mode in ("rescale", "both"):
        ctx.glEnable(gl.GL_RESCALE_NORMAL)
    if mode in ("normalize", "both"):
        ctx.glEnable(gl.GL_NORMALIZE)
    ctx.glScalef(*scale)
    assert lit(ctx, normal)[:3] == f32([0.5 * expected[mode]] * 3)


# -- light positions and directions in eye coordinates (§2.14.2) ------------------------------

def test_position_is_transformed_by_the_modelview_at_call_time() -> None:
    ctx = dark()
    material(ctx, diffuse=(1, 1, 1, 1))
    ctx.glTranslatef(1.5, 0.0, 1.0)
    light0(ctx, diffuse=(1, 1, 1, 1), position=(0, 0, 1, 1))   # eye position (1.5, 0, 2, 1)
    ctx.glLoadIdentity()                                         # later changes do not move it
    assert ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_POSITION) == f32((1.5, 0, 2, 1))
    assert lit(ctx)[:3] == f32([0.8] * 3)                        # VP = (1.5, 0, 2) / 2.5


def test_directional_position_is_rotated() -> None:
    ctx = dark()
    ctx.glRotatef(90.0, 0.0, 1.0, 0.0)     # about y by 90 degrees: (0, 0, 1) -> (1, 0, 0)
    light0(ctx, position=(0, 0, 1, 0))
    assert ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_POSITION) == f32((1, 0, 0, 0))


@pytest.mark.parametrize("transform, direction, expected", [
    (("glRotatef", 90.0, 1.0, 0.0, 0.0), (0, 0, -1), (0, 1, 0)),   # about x: (0, 0, -1) -> (0, 1, 0)
    (("glTranslatef", 5.0, 6.0, 7.0), (0, 0, -1), (0, 0, -1)),       # no translation for directions
    # The GL 2.1 glLight page: "transformed by the upper 3x3 of the modelview matrix" (older pages
    # say "by the inverse ... as if it were a normal"; the two differ only for non-rigid matrices).
    (("glScalef", 2.0, 1.0, 1.0), (1, 0, -1), (2, 0, -1)),
])
def test_spot_direction_is_transformed_by_the_upper_3x3(transform: tuple, direction: tuple, expected: tuple) -> None:
    ctx = dark()
    getattr(ctx, transform[0])(*transform[1:])
    light0(ctx, spot_direction=direction)
    assert ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_SPOT_DIRECTION) == f32(expected)


# -- many lights ------------------------------------------------------------------------------

@pytest.mark.parametrize("disabled", [None, 3])
def test_eight_lights_sum(disabled: int | None) -> None:
    """Light i has ambient (i + 1)/64; with a_cm = 1 the sum over all 8 is 36/64 = .5625."""
    ctx = dark()
    material(ctx, ambient=(1, 1, 1, 1))
    for i in range(8):
        ctx.glEnable(gl.GL_LIGHT0 + i)
        ctx.glLightfv(gl.GL_LIGHT0 + i, gl.GL_AMBIENT, [(i + 1) / 64] * 3 + [1])
    if disabled is not None:
        ctx.glDisable(gl.GL_LIGHT0 + disabled)
    expected = 36 / 64 - (0 if disabled is None else (disabled + 1) / 64)
    assert lit(ctx)[:3] == f32([expected] * 3)


def test_all_terms_together() -> None:
    """One vertex with every term at once, against mpmath: emission + scene ambient + a positional
    spot light with attenuation, diffuse and specular (local viewer)."""
    ctx = dark()
    ctx.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, (0.1, 0.1, 0.1, 1))
    ctx.glLightModeli(gl.GL_LIGHT_MODEL_LOCAL_VIEWER, 1)
    material(ctx, emission=(0.05, 0, 0, 1), ambient=(0.5, 0.5, 0.5, 1), diffuse=(0.6, 0.4, 0.2, 0.7),
             specular=(0.3, 0.3, 0.3, 1), shininess=17.0)
    light0(ctx, ambient=(0.2, 0.2, 0.2, 1), diffuse=(1, 0.5, 1, 1), specular=(1, 1, 0.5, 1),
           position=(1, 2, 3, 1), spot_direction=(-1, -2, -3.5), spot_cutoff=30.0, spot_exponent=3.0,
           constant_attenuation=0.5, linear_attenuation=0.25, quadratic_attenuation=0.125)
    v, n, p = (0.25, 0.125, -0.5), (0.0, 0.6, 0.8), (1, 2, 3)

    def m(x: float) -> mpmath.mpf:          # the value as a GLfloat
        return mpmath.mpf(float(np.float32(x)))

    V, N = [m(x) for x in v], [m(x) for x in n]
    d_vec = [mpmath.mpf(a) - b for a, b in zip(p, V)]
    dist = mpmath.sqrt(mp_dot(d_vec, d_vec))
    VP = [x / dist for x in d_vec]
    att = 1 / (m(0.5) + m(0.25) * dist + m(0.125) * dist**2)
    spot_dot = mp_dot([-x for x in VP], mp_unit([m(-1), m(-2), m(-3.5)]))
    assert spot_dot >= mpmath.cos(mpmath.radians(30))
    spot = spot_dot**3
    n_vp = max(mp_dot(N, VP), 0)
    h = mp_unit([a + b for a, b in zip(VP, mp_unit([-x for x in V]))])
    spec = max(mp_dot(N, h), 0) ** 17 if n_vp > 0 else 0
    mat_a, mat_d, mat_s = [m(0.5)] * 3, [m(0.6), m(0.4), m(0.2)], [m(0.3)] * 3
    expected = [m(e) + mat_a[c] * m(0.1)
                + att * spot * (mat_a[c] * m(0.2) + n_vp * mat_d[c] * m(ld) + spec * mat_s[c] * m(ls))
                for c, (e, ld, ls) in enumerate(zip((0.05, 0, 0), (1, 0.5, 1), (1, 1, 0.5)))]
    assert lit(ctx, n, v) == f32([float(x) for x in expected] + [0.7])


@pytest.mark.parametrize("light, direction, vertex", [
    ((0, 0, 2, 1), (0, 0, -1), (0, 0, 0)),           # straight down onto the vertex
    ((0.25, 0.5, 3, 1), (0, 0, -2), (0.25, 0.5, -1)),  # VP = (0, 0, 4)/4, s_dl = (0, 0, -2)/2: exact
    ((0.5, 0, 0, 1), (-1, 0, 0), (-0.5, 0, 0)),      # along -x
])
def test_a_vertex_exactly_on_the_axis_of_a_cutoff_0_spot_is_inside(light: Sequence[float], direction: Sequence[float],
                                                                     vertex: Sequence[float]) -> None:
    """§2.14.1: spot_i = 0 where -VP_pli . ŝ_dli < cos(c_rli), else (-VP_pli . ŝ_dli)^s_rli.
    Here VP and ŝ_dl are axis vectors, so the dot is exactly 1 = cos 0: the vertex is inside a
    cutoff-0 cone and lit, spot_i = 1^0 = 1.  A unit diffuse light and a material diffuse of
    0.5 with n . VP = 1 give exactly d_cm d_cl = 0.5 (all else black); a vertex beside the axis
    (0.01 off in y) is outside and black."""
    ctx = dark()
    ctx.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, light)
    ctx.glLightfv(gl.GL_LIGHT0, gl.GL_SPOT_DIRECTION, direction)
    ctx.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 0.0)
    ctx.glLightfv(gl.GL_LIGHT0, gl.GL_DIFFUSE, (1, 1, 1, 1))
    ctx.glMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE, (0.5, 0.5, 0.5, 1))
    normal = [-c / np.linalg.norm(direction) for c in direction]
    assert lit(ctx, normal, vertex) == f32([0.5, 0.5, 0.5, 1])
    assert lit(ctx, normal, (vertex[0], vertex[1] + 0.01, vertex[2])) == f32([0, 0, 0, 1])


def test_a_draw_reuses_the_plan_only_while_its_state_is_the_same() -> None:
    """``Pipeline.plan`` keeps the last Plan while ``plan.plan_key`` is equal: every parameter
    ``make_plan`` reads, changed between two draws, gives a new Plan equal to one made afresh;
    a light that is off is not read."""
    from glfixed_ref import enums as E
    from glfixed_ref.plan import make_plan

    ctx = Context(4, 4)
    ctx.glEnable(E.GL_LIGHTING)
    ctx.glEnable(E.GL_LIGHT0)
    first = ctx.pipeline.plan()
    assert ctx.pipeline.plan() is first
    ctx.glLightfv(E.GL_LIGHT3, E.GL_DIFFUSE, [0.5, 0.5, 0.5, 1.0])      # off: not read
    assert ctx.pipeline.plan() is first
    changes = [("glLightfv", E.GL_LIGHT0, E.GL_AMBIENT, [0.1, 0.0, 0.0, 1.0]),
               ("glLightfv", E.GL_LIGHT0, E.GL_DIFFUSE, [0.2, 0.0, 0.0, 1.0]),
               ("glLightfv", E.GL_LIGHT0, E.GL_SPECULAR, [0.3, 0.0, 0.0, 1.0]),
               ("glLightfv", E.GL_LIGHT0, E.GL_POSITION, [1.0, 2.0, 3.0, 1.0]),
               ("glLightfv", E.GL_LIGHT0, E.GL_SPOT_DIRECTION, [0.0, 1.0, 0.0]),
               ("glLightf", E.GL_LIGHT0, E.GL_SPOT_EXPONENT, 3.0),
               ("glLightf", E.GL_LIGHT0, E.GL_SPOT_CUTOFF, 45.0),
               ("glLightf", E.GL_LIGHT0, E.GL_LINEAR_ATTENUATION, 0.5),
               ("glLightModelfv", E.GL_LIGHT_MODEL_AMBIENT, [0.0, 0.3, 0.0, 1.0]),
               ("glLightModeli", E.GL_LIGHT_MODEL_LOCAL_VIEWER, 1),
               ("glLightModeli", E.GL_LIGHT_MODEL_COLOR_CONTROL, E.GL_SEPARATE_SPECULAR_COLOR),
               ("glEnable", E.GL_LIGHT3)]
    for name, *args in changes:
        before = ctx.pipeline.plan()
        getattr(ctx, name)(*args)
        after = ctx.pipeline.plan()
        assert after is not before, name
        fresh = make_plan(ctx.lights, [ctx.is_on(E.GL_LIGHT0 + i) for i in range(len(ctx.lights))], ctx.light_model)
        assert after.program is fresh.program and np.array_equal(after.scene_ambient, fresh.scene_ambient), name
        assert len(after.lights) == len(fresh.lights) and all(
            np.array_equal(getattr(ours, f.name), getattr(theirs, f.name))
            for ours, theirs in zip(after.lights, fresh.lights) for f in dataclasses.fields(ours)), name
