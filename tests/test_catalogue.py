"""The generated catalogue: size, unique family-first ids, every case decodes, hard cases carry
their spec, every required parameter and family is there, and it is deterministic."""

from __future__ import annotations

import fnmatch
import json
from functools import cache

import pytest

from conformance.catalogue import FAMILIES, all_cases
from conformance.catalogue.geometry import PRIMITIVES
from conformance.replay import vertices_drawn
from conformance.scene import Case, decode


@cache
def catalogue() -> tuple[Case, ...]:
    return tuple(all_cases())


def calls(case: Case) -> list[list]:
    return [call for section in ("setup", "queries", "draw") for call in case.scene[section]]


def test_at_least_1000_cases() -> None:
    assert len(catalogue()) >= 1000


def test_ids_unique_and_family_first() -> None:
    ids = [c.id for c in catalogue()]
    assert len(set(ids)) == len(ids)
    for c in catalogue():
        family, _, rest = c.id.partition("/")
        assert family in FAMILIES and rest, c.id
        assert c.tags[0] == family and c.scene["name"] == c.id


def test_every_family_has_cases() -> None:
    assert {c.id.split("/")[0] for c in catalogue()} == set(FAMILIES)


def test_every_case_decodes_and_is_strict_json() -> None:
    for c in catalogue():
        decoded = decode(c.scene)
        assert set(decoded) >= {"name", "size", "tags", "setup", "queries", "draw"}
        json.dumps(c.scene, allow_nan=False)


def test_scenes_are_small_and_start_alike() -> None:
    for c in catalogue():
        assert tuple(c.scene["size"]) in ((32, 32), (48, 48)), c.id
        assert c.scene["setup"][0] == ["glDisable", "GL_DITHER"], c.id
        vertices = vertices_drawn(c.scene["draw"], c.scene["setup"])     # with the display lists it calls
        assert 1 <= vertices <= 120, (c.id, vertices)


def test_hard_cases_carry_spec() -> None:
    hard = [c for c in catalogue() if c.id.startswith("hard/")]
    assert len(hard) >= 40
    for c in hard:
        assert c.spec and "§" in c.spec, c.id
        assert "hard" in c.tags
        assert c.scene["spec"] == c.spec
        assert c.defined == c.scene.get("defined", True)
        assert ("undefined" in c.tags) == (not c.defined)
    assert all(c.spec is None for c in catalogue() if not c.id.startswith("hard/"))


@pytest.mark.parametrize(
    "name",
    ["light-at-vertex", "zero-normal-normalize", "all-attenuation-zero", "nan-light-diffuse", "inf-vertex", "nan-normal"],
)
def test_undefined_hard_cases(name: str) -> None:
    (c,) = [c for c in catalogue() if c.id == f"hard/{name}"]
    assert not c.defined


@pytest.mark.parametrize(
    "name",
    ["grazing-exact", "shininess-0-half-vector-behind", "shininess-128", "spot-exponent-128", "cutoff-0", "cutoff-90",
     "vertex-on-cutoff-cone", "tiny-w-1e-06", "huge-quadratic-attenuation", "far-geometry-local-viewer", "normal-length-3",
     "zero-normal"],
)
def test_defined_hard_cases(name: str) -> None:
    (c,) = [c for c in catalogue() if c.id == f"hard/{name}"]
    assert c.defined


def _set_params(entry: str) -> set[tuple]:
    """(form, face or light, pname) of every call of glLight*/glMaterial*/glLightModel* ``entry``."""
    found = set()
    for c in catalogue():
        for call in calls(c):
            if call[0].startswith(entry) and not call[0].startswith(entry + "Model") and call[0][len(entry):] in ("f", "i", "fv", "iv"):
                found.add((call[0][len(entry):], *call[1:-1]))
    return found


def test_every_light_parameter_in_every_form() -> None:
    params = ["GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR", "GL_POSITION", "GL_SPOT_DIRECTION", "GL_SPOT_EXPONENT", "GL_SPOT_CUTOFF",
              "GL_CONSTANT_ATTENUATION", "GL_LINEAR_ATTENUATION", "GL_QUADRATIC_ATTENUATION"]
    found = _set_params("glLight")
    for p in params:
        forms = {form for form, _light, pname in found if pname == p}
        assert forms >= ({"fv", "iv"} if p in params[:5] else {"f", "i", "fv", "iv"}), (p, forms)
    assert {light for _, light, _ in found} >= {f"GL_LIGHT{i}" for i in range(8)}


def test_every_material_parameter_on_every_face() -> None:
    params = ["GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR", "GL_EMISSION", "GL_SHININESS", "GL_AMBIENT_AND_DIFFUSE", "GL_COLOR_INDEXES"]
    found = _set_params("glMaterial")
    for face in ("GL_FRONT", "GL_BACK", "GL_FRONT_AND_BACK"):
        for p in params:
            assert any(f == face and pname == p for _, f, pname in found), (face, p)
    assert {form for form, _, pname in found if pname == "GL_SHININESS"} >= {"f", "i", "fv", "iv"}


def test_every_light_model_parameter_in_every_form() -> None:
    found = {(c_[0], c_[1]) for c in catalogue() for c_ in calls(c) if c_[0].startswith("glLightModel")}
    for p in ("GL_LIGHT_MODEL_AMBIENT", "GL_LIGHT_MODEL_LOCAL_VIEWER", "GL_LIGHT_MODEL_TWO_SIDE", "GL_LIGHT_MODEL_COLOR_CONTROL"):
        forms = {name for name, pname in found if pname == p}
        expected = {"glLightModelfv", "glLightModeliv"} | (set() if p.endswith("AMBIENT") else {"glLightModelf", "glLightModeli"})
        assert forms >= expected, (p, forms)


def test_every_color_material_face_and_mode() -> None:
    found = {tuple(call[1:]) for c in catalogue() for call in calls(c) if call[0] == "glColorMaterial"}
    for face in ("GL_FRONT", "GL_BACK", "GL_FRONT_AND_BACK"):
        for mode in ("GL_EMISSION", "GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR", "GL_AMBIENT_AND_DIFFUSE"):
            assert (face, mode) in found


def test_value_classes() -> None:
    ids = [c.id for c in catalogue()]
    for pattern in (
        "light/*spot-exponent-min-*", "light/*spot-exponent-max-*", "light/*spot-cutoff-min-*", "light/*spot-cutoff-max-*",
        "light/*spot-cutoff-off-*", "material/*-shininess-min-*", "material/*-shininess-max-*",  # range edges
        "light/ambient-default-flat", "material/front-shininess-default-smooth", "lightmodel/two-side-default-flat",  # defaults
        "light/*-typical-*", "material/back-emission-typical-*", "lightmodel/ambient-typical-*",  # typical values
        "light/spot-exponent-129-invalid", "light/spot-cutoff-91-invalid", "light/linear-attenuation-negative-invalid",
        "light/bad-light-invalid", "material/front-shininess-129-invalid", "lightmodel/color-control-bad-value-invalid",
        "colormaterial/mode-shininess-invalid",
    ):
        assert fnmatch.filter(ids, pattern), pattern
    for family in ("light", "material", "lightmodel", "colormaterial"):
        assert any(c.id.startswith(family + "/") and "invalid" in c.tags for c in catalogue()), family
    edges = {
        (call[2], float(call[3][0] if isinstance(call[3], list) else call[3]))
        for c in catalogue() if c.id.startswith("light/")
        for call in c.scene["setup"] if call[0] in ("glLightf", "glLighti", "glLightfv", "glLightiv")
    }
    assert {("GL_SPOT_EXPONENT", 0.0), ("GL_SPOT_EXPONENT", 128.0), ("GL_SPOT_CUTOFF", 0.0), ("GL_SPOT_CUTOFF", 90.0),
            ("GL_SPOT_CUTOFF", 180.0), ("GL_SPOT_EXPONENT", 129.0), ("GL_SPOT_CUTOFF", 91.0)} <= edges


def test_invalid_cases_query_after_the_bad_call() -> None:
    for c in catalogue():
        if "invalid" in c.tags and "inside-begin-end" not in c.id:
            assert c.scene["queries"], c.id


def test_features_are_covered() -> None:
    tags = {t for c in catalogue() for t in c.tags}
    assert tags >= {"flat", "smooth", "perspective", "ortho", "immediate", "arrays", "elements", "spot", "attenuation",
                    "two-side", "local-viewer", "normalize", "rescale-normal", "color-material", "depth-test", "multi-light",
                    "invalid", "hard", "undefined", *PRIMITIVES}


def test_every_primitive_with_every_shading_and_draw_path() -> None:
    seen = {(p, s, d) for c in catalogue() for p in PRIMITIVES if p in c.tags
            for s in ("flat", "smooth") if s in c.tags for d in ("immediate", "arrays", "elements") if d in c.tags}
    for p in PRIMITIVES:
        for s in ("flat", "smooth"):
            assert {(p, s, "immediate"), (p, s, "arrays"), (p, s, "elements")} <= seen


def test_sweeps() -> None:
    ids = {c.id for c in catalogue()}
    for expected in ("spot/cutoff-40-flat", "lambert/angle-90-smooth", "specular/shininess-128-flat", "attenuation/quadratic-distance-8-smooth",
                     "viewer/local-overhead-shininess-50-flat", "two-side/triangles-on-cw-smooth", "rescale/mixed-normalize-flat",
                     "rescale/x-2-rescale-smooth", "rotation/y-90-flat", "lights8/mixed-smooth", "clip/near-far-triangles-flat",
                     "depth/func-greater-smooth", "projection/frustum-offcentre-flat"):
        assert expected in ids, expected
    lights8 = next(c for c in catalogue() if c.id == "lights8/spots-flat")
    assert {call[1] for call in lights8.scene["setup"] if call[0] == "glEnable"} >= {f"GL_LIGHT{i}" for i in range(8)}


def test_random_states() -> None:
    random = [c for c in catalogue() if c.id.startswith("random/")]
    assert len(random) >= 100 and "random/seed-0042" in {c.id for c in random}
    assert len({json.dumps(c.scene["setup"]) for c in random}) == len(random)


def test_deterministic() -> None:
    first, second = all_cases(), all_cases()
    assert [c.id for c in first] == [c.id for c in second]
    assert all(json.dumps(a.scene, sort_keys=True) == json.dumps(b.scene, sort_keys=True) for a, b in zip(first, second))


def _split_wide_pixels(c: Case) -> int:
    """How many pixels of the model's bound for ``c`` are wide for the split (raster.SPLIT)."""
    from conformance.model import run_model
    from glfixed_ref.raster import SPLIT

    reasons = run_model(decode(c.scene, c.id)).pixel_reasons
    return int(((reasons & SPLIT) != 0).sum())


def test_smooth_quads_outside_hard_leave_the_split_nothing_to_decide() -> None:
    """Outside hard/, every SMOOTH quad, quad strip and polygon is drawn with colours affine over
    each quad, so no pixel of its bound is wide for the split (§3.5.1); the hard/split-* cases
    draw the same primitives where the split decides pixels, and most of them have such pixels."""
    kinds = {"quads", "quad-strips", "polygons"}
    smooth_quads = [c for c in catalogue() if "smooth" in c.tags and kinds & set(c.tags) and c.tags[0] != "hard"]
    assert len(smooth_quads) >= 30
    assert {c.id: _split_wide_pixels(c) for c in smooth_quads} == {c.id: 0 for c in smooth_quads}
    split = [c for c in catalogue() if c.id.startswith("hard/split-")]
    assert sum(_split_wide_pixels(c) > 100 for c in split) >= len(split) // 2
