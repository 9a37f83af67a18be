"""OpenGL ES 1.1: the model's ES profile, the ES form of GL scenes, the point scene
that reads vertex colours back without feedback, and the two ES backends on a small slice.

Expected values: the fixed-point conversion of OES_fixed_point (x stands for x / 2^16); the ES
profile's errors as both ES drivers on this machine give them (scenes-gles1/errors.json, run
below on each); the rest by comparison with the GL 1.5 profile, which the ES one must equal
wherever ES can say what GL says.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import glfixed_ref as gl
from conformance import catalogue, expectations
from conformance.backends import BACKENDS
from conformance.gles1 import points_scene, to_gles1
from conformance.model import run_model
from conformance.runner import evaluate_case, select
from conformance.scene import Case, decode, load_scene
from conformance.worker import Worker
from glfixed_ref.gles1 import GLES1Context, from_fixed, to_fixed

ES_SCENES = Path(__file__).resolve().parent.parent / "conformance" / "scenes-gles1"
ES_BACKENDS = ("egl-llvmpipe-gles1", "angle-swiftshader")


# -- the model's ES profile ---------------------------------------------------------------

def test_gles1_context_is_the_es_profile_and_gl_stays_the_default() -> None:
    es, desktop = gl.Context(8, 8, api="gles1"), gl.Context(8, 8)
    assert isinstance(es, GLES1Context) and es.api == "gles1"
    assert type(desktop) is gl.Context and desktop.api == "gl"
    assert not hasattr(es, "glBegin") and not hasattr(es, "glColorMaterial") and not hasattr(es, "glRenderMode")
    assert hasattr(es, "glLightxv") and not hasattr(desktop, "glLightxv")
    with pytest.raises(ValueError):
        gl.Context(8, 8, api="gles2")


@pytest.mark.parametrize("call, error", [
    (("glMaterialfv", gl.GL_FRONT, gl.GL_DIFFUSE, [1, 0, 0, 1]), gl.GL_INVALID_ENUM),
    (("glMaterialf", gl.GL_BACK, gl.GL_SHININESS, 10.0), gl.GL_INVALID_ENUM),
    (("glLightModelf", gl.GL_LIGHT_MODEL_LOCAL_VIEWER, 1.0), gl.GL_INVALID_ENUM),
    (("glLightModelfv", gl.GL_LIGHT_MODEL_COLOR_CONTROL, [gl.GL_SEPARATE_SPECULAR_COLOR]), gl.GL_INVALID_ENUM),
    (("glEnable", gl.GL_AUTO_NORMAL), gl.GL_INVALID_ENUM),
    (("glColorPointer", 3, gl.GL_FLOAT, 0, [[1.0, 0.0, 0.0]]), gl.GL_INVALID_VALUE),
    (("glVertexPointer", 3, gl.GL_INT, 0, [[0, 0, 0]]), gl.GL_INVALID_ENUM),
    (("glDrawArrays", gl.GL_QUADS, 0, 0), gl.GL_INVALID_ENUM),
    (("glGetFloatv", gl.GL_LIGHT_MODEL_LOCAL_VIEWER), gl.GL_INVALID_ENUM),
    (("glMaterialfv", gl.GL_FRONT_AND_BACK, gl.GL_DIFFUSE, [1, 0, 0, 1]), gl.GL_NO_ERROR),
    (("glLightModelf", gl.GL_LIGHT_MODEL_TWO_SIDE, 1.0), gl.GL_NO_ERROR),
])
def test_es_errors(call: tuple[Any, ...], error: int) -> None:
    ctx = gl.Context(4, 4, api="gles1")
    getattr(ctx, call[0])(*call[1:])
    assert ctx.glGetError() == error


def test_fixed_forms_equal_the_float_forms_of_x_over_65536() -> None:
    fixed, floats = gl.Context(4, 4, api="gles1"), gl.Context(4, 4, api="gles1")
    fixed.glLightxv(gl.GL_LIGHT0, gl.GL_DIFFUSE, [32768, 49152, 16384, 65536])
    floats.glLightfv(gl.GL_LIGHT0, gl.GL_DIFFUSE, [0.5, 0.75, 0.25, 1.0])
    fixed.glLightx(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 45 * 65536)
    floats.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 45.0)
    fixed.glMaterialx(gl.GL_FRONT_AND_BACK, gl.GL_SHININESS, 8 * 65536 + 32768)
    floats.glMaterialf(gl.GL_FRONT_AND_BACK, gl.GL_SHININESS, 8.5)
    fixed.glNormal3x(0, 39322, 52429)
    floats.glNormal3f(0.0, 39322 / 65536, 52429 / 65536)
    for pname in (gl.GL_DIFFUSE, gl.GL_SPOT_CUTOFF):
        np.testing.assert_array_equal(fixed.glGetLightfv(gl.GL_LIGHT0, pname), floats.glGetLightfv(gl.GL_LIGHT0, pname))
    assert fixed.glGetMaterialfv(gl.GL_FRONT, gl.GL_SHININESS) == 8.5
    np.testing.assert_array_equal(fixed.glGetFloatv(gl.GL_CURRENT_NORMAL), floats.glGetFloatv(gl.GL_CURRENT_NORMAL))
    # Colours in fixed point are not normalized: 0x10000 is 1.0, as glLightxv's diffuse above.
    np.testing.assert_array_equal(fixed.glGetLightxv(gl.GL_LIGHT0, gl.GL_DIFFUSE), [32768, 49152, 16384, 65536])
    assert fixed.glGetError() == gl.GL_NO_ERROR


def test_fixed_conversion_hard_cases() -> None:
    # 0x7fffffff = 32767.99998 is no GLfloat: it rounds to 32768, which no GLfixed holds.
    assert from_fixed(0x7FFFFFFF) == 32768.0 and from_fixed(1) == 2.0**-16 and from_fixed(-1) == -2.0**-16
    np.testing.assert_array_equal(to_fixed([32768.0, -32768.0, 0.5, 2.0**-17, -1.5 * 2.0**-16]),
                                  [0x7FFFFFFF, -0x80000000, 32768, 0, -2])
    ctx = gl.Context(4, 4, api="gles1")
    assert ctx.glGetFixedv(gl.GL_MAX_LIGHTS) == 8 * 65536
    np.testing.assert_array_equal(ctx.glGetFixedv(gl.GL_LIGHT_MODEL_AMBIENT), to_fixed([0.2, 0.2, 0.2, 1.0]))


def test_fixed_arrays_draw_as_float_arrays() -> None:
    """A GL_FIXED vertex and normal array draws the pixels of the GL_FLOAT arrays of x / 2^16."""
    vertices = [[-52429, -52429, 0], [52429, -52429, 0], [0, 52429, 0]]
    normals = [[0, 0, 65536], [23170, 0, 61855], [0, 23170, 61855]]
    images = []
    for gl_type, scale in ((gl.GL_FIXED, 1.0), (gl.GL_FLOAT, 65536.0)):
        ctx = gl.Context(16, 16, api="gles1")
        ctx.glEnable(gl.GL_LIGHTING)
        ctx.glEnable(gl.GL_LIGHT0)
        ctx.glEnableClientState(gl.GL_VERTEX_ARRAY)
        ctx.glEnableClientState(gl.GL_NORMAL_ARRAY)
        ctx.glVertexPointer(3, gl_type, 0, (np.array(vertices) / scale).tolist())
        ctx.glNormalPointer(gl_type, 0, (np.array(normals) / scale).tolist())
        ctx.glDrawArrays(gl.GL_TRIANGLES, 0, 3)
        assert ctx.glGetError() == gl.GL_NO_ERROR
        images.append(ctx.glReadPixels(0, 0, 16, 16, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE))
    np.testing.assert_array_equal(*images)
    assert images[0][8, 8, 0] > 100


# -- the ES form of GL scenes, and the point scene --------------------------------------------

def _case(case_id: str) -> Case:
    (case,) = select(catalogue.all_cases(), [case_id])
    return case


ARRAY_FORMS = ["light/ambient-default-smooth", "primitive/strips-immediate-perspective-smooth",
               "primitive/fans-immediate-ortho-smooth", "primitive/lines-immediate-ortho-smooth",
               "primitive/line-loops-immediate-perspective-flat", "primitive/points-immediate-perspective-smooth",
               "spot/cutoff-40-smooth"]


@pytest.mark.parametrize("case_id", ARRAY_FORMS)
def test_es_form_draws_what_the_gl_scene_draws(case_id: str) -> None:
    """The ES form (arrays for glBegin/glEnd, glOrthof, GL_FRONT_AND_BACK materials) through the
    ES profile: the GL 1.5 scene's pixels, bounds, errors and queries (but for those left out)."""
    case = _case(case_id)
    es, why = to_gles1(case.scene)
    assert es is not None, why
    desktop = run_model(decode(case.scene, case.id), ("pixels",), rasterizer="generic")
    model = run_model(decode(es, case.id), ("pixels",), rasterizer="generic", api="gles1")
    np.testing.assert_array_equal(model.observation.pixels, desktop.observation.pixels)
    np.testing.assert_array_equal(model.pixel_lo, desktop.pixel_lo)
    np.testing.assert_array_equal(model.pixel_hi, desktop.pixel_hi)
    assert set(model.observation.errors) <= {gl.GL_NO_ERROR} | set(desktop.observation.errors)


@pytest.mark.parametrize("scene, reason", [
    ({"draw": [["glBegin", "GL_QUADS"], ["glEnd"]]}, "GL_QUADS"),
    ({"setup": [["glLightModeli", "GL_LIGHT_MODEL_LOCAL_VIEWER", 1]]}, "GL_LIGHT_MODEL_LOCAL_VIEWER"),
    ({"setup": [["glNewList", 1, "GL_COMPILE"], ["glEndList"]]}, "glNewList"),
    ({"setup": [["glLightModeli", "GL_LIGHT_MODEL_TWO_SIDE", 1],
                ["glMaterialfv", "GL_FRONT", "GL_DIFFUSE", [1, 0, 0, 1]]]}, "one material for both faces"),
    ({"setup": [["glColorMaterial", "GL_FRONT", "GL_EMISSION"]]}, "glColorMaterial"),
    ({"setup": [["glLightiv", "GL_LIGHT0", "GL_DIFFUSE", [1, 1, 1, 1]]]}, "integer colours"),
])
def test_inexpressible_scenes_say_why(scene: dict[str, Any], reason: str) -> None:
    full = {"name": "x", "size": [4, 4], "tags": ["x"], "setup": [], "queries": [], "draw": [], **scene}
    converted, why = to_gles1(full)
    assert converted is None and reason in why and why.startswith("not expressible in OpenGL ES 1.1")


def test_front_material_becomes_front_and_back_only_where_the_back_is_never_used() -> None:
    scene = {"name": "x", "size": [4, 4], "tags": ["x"], "queries": [], "draw": [],
             "setup": [["glMaterialfv", "GL_FRONT", "GL_DIFFUSE", [1, 0, 0, 1]]]}
    converted, _ = to_gles1(scene)
    assert converted is not None and converted["setup"] == [["glMaterialfv", "GL_FRONT_AND_BACK", "GL_DIFFUSE",
                                                             [1, 0, 0, 1]]]


def test_points_scene_reads_each_vertex_lit_colour() -> None:
    """Pixel k of the point scene holds vertex k's lit colour, as GL 1.5 feedback gives it for
    the same draw (a SMOOTH triangle strip inside the window, nothing clipped or culled), and a
    vertex's colour does not depend on the projection that moved it."""
    case = _case("spot/cutoff-40-smooth")
    es, _ = to_gles1(case.scene)
    assert es is not None
    points, why = points_scene(es)
    assert points is not None, why
    feedback = run_model(decode(case.scene, case.id), ("feedback",))
    colours = [v[3:] for item in feedback.observation.feedback or [] for v in item.vertices]
    model = run_model(decode(points, case.id), ("pixels",), api="gles1")
    width = points["size"][0]
    pixels = model.observation.pixels
    seen = 0
    draws = [c for c in es["draw"] if c[0] == "glDrawArrays"]
    (draw,) = draws
    assert draw[1] == "GL_TRIANGLES"
    for k, colour in enumerate(colours[: draw[3]]):
        expected = np.floor(np.clip(colour, 0, 1) * 255 + 0.5)
        got = pixels[k // width, k % width]
        assert np.abs(got.astype(float) - expected).max() <= 1, (k, got, expected)
        seen += 1
    assert seen == len(colours[: draw[3]]) > 0
    assert (pixels[(draw[3] + width) // width:].sum()) == 0          # nothing beyond the points


# -- the ES backends on real libraries (a small slice; the whole run is `conformance run`) -------

@pytest.fixture(scope="module", params=ES_BACKENDS)
def es_backend(request: pytest.FixtureRequest) -> str:
    available, reason = BACKENDS[request.param].available()
    if not available:
        pytest.skip(reason)
    return str(request.param)


def _evaluate(case: Case, backend: str) -> dict[str, Any]:
    with Worker(backend, timeout_s=60.0) as worker:
        return evaluate_case(case, backend, worker.run, expectations.load(backend)).record


SLICE = ["light/ambient-default-flat", "primitive/fans-immediate-ortho-flat", "spot/cutoff-40-flat"]


def test_es_backend_runs_a_catalogue_slice(es_backend: str) -> None:
    cases = select(catalogue.all_cases(), SLICE)
    assert cases
    for case in cases:
        record = _evaluate(case, es_backend)
        assert record["verdict"] in ("pass", "ambiguous", "xfail"), (case.id, record["reason"])
        assert record["layers"]["vertices"]["verdict"] in ("pass", "ambiguous"), record["layers"]["vertices"]
        assert record["info"]["renderer"] and "1.1" in record["info"]["version"]


def test_es_backend_skips_what_es_cannot_express(es_backend: str) -> None:
    case = Case.of({"name": "quads", "size": [8, 8], "tags": ["x"], "setup": [], "queries": [],
                    "draw": [["glBegin", "GL_QUADS"], ["glEnd"]]}, "x/quads")
    record = _evaluate(case, es_backend)
    assert record["verdict"] == "skip" and "GL_QUADS" in record["reason"]


def test_es_errors_equal_the_drivers(es_backend: str) -> None:
    """The ES profile's errors and queries on scenes-gles1/errors.json equal both drivers'."""
    case = load_scene(ES_SCENES / "errors.json")
    record = _evaluate(case, es_backend)
    assert record["layers"]["errors"]["verdict"] == "pass", record["layers"]["errors"]
    assert record["layers"]["queries"]["verdict"] == "pass", record["layers"]["queries"]


def test_two_sided_lighting_on_es(es_backend: str) -> None:
    """Mesa's ES 1.1 lights back faces with the reversed normal (pass); ANGLE as one-sided, its
    known deviation two-side-ignored, which frees exactly that (xfail)."""
    case = load_scene(ES_SCENES / "two-side-back-face.json")
    record = _evaluate(case, es_backend)
    expected = "xfail" if es_backend == "angle-swiftshader" else "pass"
    assert record["layers"]["pixels"]["verdict"] == expected, record["layers"]["pixels"]


def test_es_scene_files_load() -> None:
    for path in sorted(ES_SCENES.glob("*.json")):
        case = load_scene(path)
        assert "gles1" in case.tags and to_gles1(copy.deepcopy(case.scene))[0] == case.scene
        json.dumps(case.scene)


def test_reduce_keeps_the_failure_and_shrinks_the_scene() -> None:
    """conformance reduce on Mesa's ES 1.1 (a known deviation shows as the failure it is, the
    expectations being left out): fewer calls, the pixel layer still failing the same way."""
    from conformance.reduce import reduce_case

    backend = "egl-llvmpipe-gles1"
    available, reason = BACKENDS[backend].available()
    if not available:
        pytest.skip(reason)
    reduction = reduce_case(_case("light/ambient-default-smooth"), backend, max_tries=25)
    assert reduction.layer == "pixels" and reduction.calls_after < reduction.calls_before
    assert "gles1" in reduction.scene["tags"] and reduction.reason.startswith("pixels:")
    decode(reduction.scene)


def test_angle_directory_override_gives_a_skip_reason(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """$GLFIXED_ANGLE_DIR names another ANGLE build; where it lacks the libraries the backend is
    unavailable with a reason that names the file and the variable (its cases are skipped)."""
    from conformance.backends import gles1 as es_backends

    monkeypatch.setenv(es_backends.ANGLE_DIR_VARIABLE, str(tmp_path))
    reason = es_backends.angle_missing()
    assert reason is not None and str(tmp_path / "libEGL.so") in reason and "GLFIXED_ANGLE_DIR" in reason
    monkeypatch.delenv(es_backends.ANGLE_DIR_VARIABLE)
    assert es_backends.angle_dir() == Path(es_backends.DEFAULT_ANGLE_DIR)


def test_family_matrix_marks_where_backends_disagree() -> None:
    from conformance.report.pages import _disagreeing

    counts = {"light": {"egl-llvmpipe-gles1": {"pass": 3}, "angle-swiftshader": {"pass": 2, "fail": 1}},
              "spot": {"egl-llvmpipe-gles1": {"pass": 2, "skip": 1}, "angle-swiftshader": {"pass": 2}},
              "lists": {"egl-llvmpipe-gles1": {"skip": 4}, "osmesa-llvmpipe": {"pass": 4}}}
    assert _disagreeing(counts) == {"light"}


def test_fractional_point_size_on_es(es_backend: str) -> None:
    """Mesa's ES 1.1 draws §3.3's square of the rounded size (pass); ANGLE the square of side
    3.6, its known deviation unrounded-point-size, which the hull of sizes 3 and 4 holds (xfail)."""
    case = load_scene(ES_SCENES / "point-size-fraction.json")
    record = _evaluate(case, es_backend)
    expected = "xfail" if es_backend == "angle-swiftshader" else "pass"
    assert record["layers"]["pixels"]["verdict"] == expected, record["layers"]["pixels"]


def test_fractional_point_size_trigger_and_its_whole_sizes() -> None:
    """The trigger is a point size that is not a whole number with points drawn; the alternative
    is the scene at floor and at ceil of each such size, whole sizes untouched."""
    from conformance.expectations import TRIGGERS, alternatives

    points = ["glDrawArrays", "GL_POINTS", 0, 2]
    trigger = TRIGGERS["fractional-point-size"]
    assert trigger([["glPointSize", 3.6], points]) and trigger([["glPointSizex", 3 * 65536 + 32768], points])
    assert not trigger([["glPointSize", 4.0], points]) and not trigger([["glPointSizex", 4 * 65536], points])
    assert not trigger([["glPointSize", 3.6], ["glDrawArrays", "GL_TRIANGLES", 0, 3]])
    scene = {"size": [8, 8], "setup": [["glPointSize", 2.0], ["glPointSize", 0.4]], "queries": [],
             "draw": [["glPointSizex", 3 * 65536 + 39322], points]}
    sizes = [[c for c in [*s["setup"], *s["draw"]] if str(c[0]).startswith("glPointSize")]
             for s in alternatives.ALTERNATIVES["whole-point-sizes"].scenes(scene)]  # type: ignore[misc]
    assert sizes == [[["glPointSize", 2.0], ["glPointSize", 1.0], ["glPointSize", 3.0]],
                     [["glPointSize", 2.0], ["glPointSize", 1.0], ["glPointSize", 4.0]]]


def test_unclamped_vertex_colours_divides_by_a_power_of_two_above_the_scene_s_peak() -> None:
    """unclamped-vertex-colours divides the light colours by 4, or by the least power of two above
    the largest unclamped colour the model lights a vertex with: rescale/mixed-rescale-smooth's
    rescaled normals (length 3 before GL_RESCALE_NORMAL's factor) light one to 268.4 (512);
    attenuation/quadratic-distance-0.5-smooth's peak, 3.2, keeps 4.  The peak comes from the
    point scene, whose glPushMatrix (a name ending in x like a fixed-point form's) it runs."""
    from conformance.expectations import alternatives

    scales = {}
    for case_id in ("rescale/mixed-rescale-smooth", "attenuation/quadratic-distance-0.5-smooth"):
        es, _ = to_gles1(copy.deepcopy(_case(case_id).scene))
        assert es is not None
        scales[case_id] = alternatives.unclamped_scale(es)
        divided = alternatives.ALTERNATIVES["unclamped-vertex-colours"].scenes(es)  # type: ignore[misc]
        assert len(divided) == 1
    assert scales == {"rescale/mixed-rescale-smooth": 512.0, "attenuation/quadratic-distance-0.5-smooth": 4.0}
    es, _ = to_gles1(copy.deepcopy(_case("rescale/mixed-rescale-smooth").scene))
    assert es is not None
    points, _ = points_scene(es)
    assert points is not None and any(c[0] == "glPushMatrix" for c in [*points["setup"], *points["draw"]])
    assert 268 < alternatives.unclamped_peak(es) < 269
