"""Known deviations of each backend's driver from the GL specification.

One reviewed JSON file per backend (``osmesa-llvmpipe.json``, ...), each entry naming the
deviation, the layer it affects, the cases it applies to (id globs, optional tags), the spec's
words and what the driver was seen to do.  A matching layer that fails (or crashes or times
out, where ``status`` says so) becomes ``xfail``; one that passes although the deviation was
expected becomes ``xpass``.  Every entry says in ``"frees"`` which terms, vertices, pixels, errors
or queries the deviation changes, and names in ``"alternative"`` how the comparison tests exactly
that: one of ``alternatives.ALTERNATIVES`` (the model's runs of the scene as the deviation
changes it, whose bounds widen the spec's: a difference beyond them fails the case), or one of
the two that ``compare.compare_vertices`` tests itself; only an entry with ``"run": false``
(a pass that is not run) has none.
A backend that runs the same driver as another names it in ``"same_as"`` and inherits its list.
``"rasterizer"``: the profile of ``glfixed_ref.raster.RASTERIZERS`` the model's pixel prediction
follows for this driver (inherited through ``"same_as"``); a backend without one, a GPU the
project has not measured for instance, gets "generic": coverage bounds for the least sub-pixel
precision GL allows.
``"exact_share_min"``: for a backend whose rasterizer the model's prediction follows (llvmpipe's
fill rule, snapping and splits), the share of judged pixels the prediction must get exactly
(``tests/conftest.py`` holds a whole-catalogue run to it); absent for other backends.
An entry with ``"run": false`` is a known crash or hang of a whole pass: the runner does not run
that pass (the layer is "notrun", and a case whose other layers pass "partial") unless asked to
rerun known crashes.
An entry with ``"when"`` (the name of a trigger in ``TRIGGERS``) also applies to any scene, a
user's scene file as well as a case, whose calls (setup, then draw) hold what triggers the
deviation, so that a scene the catalogue never had is told it met a known deviation, not a
failure.
"""

from __future__ import annotations

import fnmatch
import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from glfixed_ref.enums import BY_NAME
from glfixed_ref.state import GL_MAX_LIGHTS

from ..scene import Case
from . import alternatives

HERE = Path(__file__).parent


@dataclass(frozen=True)
class Deviation:
    name: str
    layer: str                      # "errors", "queries", "vertices", "pixels"
    cases: tuple[str, ...]          # case id globs
    spec: str                       # the specification's words, with the section
    observed: str                   # what the driver does
    tags: tuple[str, ...] = ()      # the case must carry all of these tags
    status: tuple[str, ...] = ("fail",)
    alternative: str | None = None  # a deviation compare.py tests exactly
    run: bool = True                # False: a known crash or hang, not rerun unless asked
    when: str | None = None         # the TRIGGERS entry that names the calls causing it
    frees: str = ""                 # what the deviation changes, which the alternative frees

    def names(self, case: Case) -> bool:
        """Whether ``case``'s id matches one of ``cases``."""
        return any(fnmatch.fnmatchcase(case.id, g) for g in self.cases)

    def applies(self, case: Case) -> bool:
        """Whether the deviation may show in ``case``: its id matches, or its calls hold the
        deviation's trigger (then the deviation may also not show: a pass stays a pass); and it
        carries every tag of ``tags``."""
        # The queries' place between them marked as alternatives._sections marks it.
        calls = [*case.scene.get("setup", []), ["__draw__"], *case.scene.get("draw", [])]
        triggered = self.when is not None and TRIGGERS[self.when](calls)
        return (self.names(case) or triggered) and set(self.tags) <= set(case.tags)


def _back_color_material(calls: Sequence[Sequence[Any]]) -> bool:
    """glColorMaterial(GL_BACK, ..) and glEnable(GL_COLOR_MATERIAL), in either order."""
    return (any(c[0] == "glColorMaterial" and c[1:2] == ["GL_BACK"] for c in calls)
            and any(c[0] == "glEnable" and c[1:2] == ["GL_COLOR_MATERIAL"] for c in calls))


def _wide_points(calls: Sequence[Sequence[Any]]) -> bool:
    """glPointSize other than 1 and points drawn."""
    sized = any(c[0] == "glPointSize" and c[1:2] != [1] and c[1:2] != [1.0] for c in calls)
    return sized and any(c[0] in ("glBegin", "glDrawArrays", "glDrawElements") and c[1:2] == ["GL_POINTS"] for c in calls)


def _fractional_points(calls: Sequence[Sequence[Any]]) -> bool:
    """A point size that is not a whole number (glPointSize, or glPointSizex of other than a
    multiple of 2^16) and points drawn."""
    sized = any(size % 1 != 0 for size in alternatives.point_sizes(calls))
    return sized and any(c[0] in ("glBegin", "glDrawArrays", "glDrawElements") and c[1:2] == ["GL_POINTS"] for c in calls)


def _lit_by_position(calls: Sequence[Sequence[Any]]) -> bool:
    """Lighting enabled with a positional light or the local viewer: the eye position of a vertex
    then enters the lighting equation (VP_pli, h_i and the attenuation of §2.14.1)."""
    positional = any(str(c[0]).startswith("glLight") and c[2:3] == ["GL_POSITION"] and str(c[0]).endswith("v")
                     and c[3][3] != 0 for c in calls)
    local = any(str(c[0]).startswith("glLightModel") and c[1] == "GL_LIGHT_MODEL_LOCAL_VIEWER" and c[2] != 0
                for c in calls)
    return ["glEnable", "GL_LIGHTING"] in calls and (positional or local)


def _vertex_w_not_one(calls: Sequence[Sequence[Any]]) -> bool:
    """A vertex with w other than 1 (glVertex4*, or an array draw of a 4-component vertex array
    holding one), lit by a positional light or the local viewer."""
    return bool(alternatives.vertex_w_not_one(calls)) and _lit_by_position(calls)


def _scalar_form_of_vector_pname(calls: Sequence[Sequence[Any]]) -> bool:
    """glLightf/i, glMaterialf/i or glLightModelf/i with a vector parameter."""
    return any(alternatives.scalar_form_target(c) for c in calls)


def sets_current_color(name: str) -> bool:
    """Whether the entry point ``name`` is a glColor form (not glColorMaterial, glColorMask or
    glColorPointer)."""
    return name.startswith("glColor") and name not in ("glColorMaterial", "glColorMask", "glColorPointer")


def _color_material_enabled_after_material(calls: Sequence[Sequence[Any]]) -> bool:
    """A glEnable(GL_COLOR_MATERIAL) after a glMaterial of a parameter glColorMaterial's mode
    tracks (``alternatives.kept_materials``: given while it was disabled, since its last enable),
    and a vertex or the queries (the ``["__draw__"]`` marker, or the end) before the kept values
    stop differing from the spec's."""
    def seen_between(start: int, end: int | None) -> bool:
        return end is None or any(alternatives.is_vertex(c) or c[0] == "__draw__" for c in calls[start:end])
    return any(seen_between(k.enable, k.until) for k in alternatives.kept_materials(list(calls)))


def _zero_shininess_attenuated(calls: Sequence[Sequence[Any]]) -> bool:
    """Shininess 0 (never set, or set to 0), a specular material (a glMaterial(GL_SPECULAR) with
    a non-zero red, green or blue, or glColorMaterial(.., GL_SPECULAR)), and a light whose
    attenuation or spot cutoff is set to other than its default and whose specular colour is
    not black (light 0's is white by default, §6.2)."""
    shininess = [c[3] for c in calls if str(c[0]).startswith("glMaterial") and c[2:3] == ["GL_SHININESS"]]
    specular_material = any((str(c[0]) == "glMaterialfv" and c[2] == "GL_SPECULAR" and any(c[3][:3]))
                            or (c[0] == "glColorMaterial" and c[2:3] == ["GL_SPECULAR"]) for c in calls)

    def specular_light(light: str) -> bool:
        values = [c[3] for c in calls if c[0] == "glLightfv" and c[1] == light and c[2] == "GL_SPECULAR"]
        return any(any(v[:3]) for v in values) if values else light == "GL_LIGHT0"
    lights = alternatives.zero_shininess_lights(calls)
    return (not shininess or 0 in shininess) and specular_material and any(specular_light(x) for x in lights)


def _back_material_in_primitive(calls: Sequence[Sequence[Any]]) -> bool:
    """glMaterial for GL_BACK or GL_FRONT_AND_BACK between glBegin and glEnd."""
    inside = False
    for call in calls:
        inside = call[0] == "glBegin" or (inside and call[0] != "glEnd")
        if inside and str(call[0]).startswith("glMaterial") and call[1:2] in (["GL_BACK"], ["GL_FRONT_AND_BACK"]):
            return True
    return False


def _enum(value: Any) -> Any:
    """An enum argument as its value, whether the scene names it or gives the number."""
    return BY_NAME.get(value, value) if isinstance(value, str) else value


_LIGHTS = range(BY_NAME["GL_LIGHT0"], BY_NAME["GL_LIGHT0"] + GL_MAX_LIGHTS)


def pop_may_keep(call: Sequence[Any], mask: Any) -> str | None:
    """Which state Mesa's glPopAttrib may leave as changed ``call`` changes, for a push of
    ``mask``: "light-enable" (a GL_LIGHTi enable; enable or lighting group), "material"
    (lighting group), "current" (the current colour or normal; current group); else None."""
    name, mask = str(call[0]), int(_enum(mask))
    if (name in ("glEnable", "glDisable") and _enum(call[1]) in _LIGHTS
            and mask & (BY_NAME["GL_ENABLE_BIT"] | BY_NAME["GL_LIGHTING_BIT"])):
        return "light-enable"
    if name.startswith("glMaterial") and mask & BY_NAME["GL_LIGHTING_BIT"]:
        return "material"
    if ((sets_current_color(name) or (name.startswith("glNormal") and name != "glNormalPointer"))
            and mask & BY_NAME["GL_CURRENT_BIT"]):
        return "current"
    return None


def _pop_attrib_incomplete(calls: Sequence[Sequence[Any]]) -> bool:
    """A glPopAttrib whose glPushAttrib saved the enable, lighting or current group, with a call
    between them that changes a light's enable, a material, or the current colour or normal."""
    pushed: list[list[Any]] = []          # [mask, changed since the push], innermost last
    for call in calls:
        if call[0] == "glPushAttrib":
            pushed.append([int(_enum(call[1])), False])
        elif call[0] == "glPopAttrib" and pushed:
            if pushed.pop()[1]:
                return True
        else:
            for entry in pushed:
                entry[1] = entry[1] or pop_may_keep(call, entry[0]) is not None
    return False


def _lighting_enabled(calls: Sequence[Sequence[Any]]) -> bool:
    """glEnable(GL_LIGHTING)."""
    return ["glEnable", "GL_LIGHTING"] in calls


def _blend_destination_saturate(calls: Sequence[Sequence[Any]]) -> bool:
    """glBlendFunc with GL_SRC_ALPHA_SATURATE as the destination factor."""
    return any(c[0] == "glBlendFunc" and len(c) > 2 and _enum(c[2]) == BY_NAME["GL_SRC_ALPHA_SATURATE"] for c in calls)


_POLYGON_OFFSETS = {BY_NAME[f"GL_POLYGON_OFFSET_{kind}"] for kind in ("FILL", "LINE", "POINT")}


def _polygon_offset_enabled(calls: Sequence[Sequence[Any]]) -> bool:
    """A polygon offset enabled (GL_POLYGON_OFFSET_FILL, _LINE or _POINT)."""
    return any(c[0] == "glEnable" and _enum(c[1]) in _POLYGON_OFFSETS for c in calls)


def _client_array_cap(calls: Sequence[Sequence[Any]]) -> bool:
    """glEnable or glDisable of a client array (GL_VERTEX_ARRAY, GL_NORMAL_ARRAY, ...)."""
    return any(alternatives.client_array_cap(c) for c in calls)


def _snorm_normal_array_draw(calls: Sequence[Sequence[Any]]) -> bool:
    """glDrawArrays or glDrawElements, outside a display list, of an enabled GL_BYTE, GL_SHORT
    or GL_INT normal array (``alternatives.snorm_normal_draws``)."""
    return bool(alternatives.snorm_normal_draws(calls))


#: The calls that trigger a deviation, by the name an expectations entry gives in ``"when"``:
#: each takes a scene's calls (setup, then draw; enum names as strings) and says whether they
#: hold the trigger.
def _alpha_ref_outside_unit(calls: Sequence[Sequence[Any]]) -> bool:
    """glAlphaFunc with a reference value outside [0, 1]."""
    return bool(alternatives.alpha_refs(list(calls)))  # type: ignore[arg-type]


def _lit_diffuse_alpha(calls: Sequence[Sequence[Any]]) -> bool:
    """Lighting enabled and a material diffuse alpha other than 1 set."""
    return ["glEnable", "GL_LIGHTING"] in calls and bool(alternatives.diffuse_alpha_calls(list(calls)))  # type: ignore[arg-type]


def _two_sided_lighting(calls: Sequence[Sequence[Any]]) -> bool:
    """Lighting enabled and GL_LIGHT_MODEL_TWO_SIDE set to other than 0 (glLightModel*), and a
    triangle drawn: only polygons face back (§2.14.1)."""
    two_side = any(str(c[0]).startswith("glLightModel") and c[1:2] == ["GL_LIGHT_MODEL_TWO_SIDE"]
                   and (c[2][0] if isinstance(c[2], list) else c[2]) != 0 for c in calls)
    triangles = any(c[0] in ("glBegin", "glDrawArrays", "glDrawElements") and str(c[1:2] and c[1]).startswith(
        ("GL_TRIANGLE", "GL_QUAD", "GL_POLYGON")) for c in calls)
    return two_side and triangles and ["glEnable", "GL_LIGHTING"] in calls


TRIGGERS: dict[str, Callable[[Sequence[Sequence[Any]]], bool]] = {
    "two-sided-lighting": _two_sided_lighting,
    "lit-diffuse-alpha": _lit_diffuse_alpha,
    "alpha-ref-outside-unit": _alpha_ref_outside_unit,
    "back-color-material": _back_color_material,
    "back-material-in-primitive": _back_material_in_primitive,
    "wide-points": _wide_points,
    "fractional-point-size": _fractional_points,
    "vertex-w-not-one": _vertex_w_not_one,
    "scalar-form-of-vector-pname": _scalar_form_of_vector_pname,
    "color-material-enabled-after-material": _color_material_enabled_after_material,
    "zero-shininess-attenuated": _zero_shininess_attenuated,
    "pop-attrib-incomplete": _pop_attrib_incomplete,
    "blend-destination-saturate": _blend_destination_saturate,
    "polygon-offset-enabled": _polygon_offset_enabled,
    "lighting-enabled": _lighting_enabled,
    "client-array-cap": _client_array_cap,
    "snorm-normal-array-draw": _snorm_normal_array_draw,
}


@dataclass
class Expectations:
    backend: str
    deviations: list[Deviation] = field(default_factory=list)
    exact_share_min: float | None = None
    rasterizer: str = "generic"

    def matching(self, case: Case, layer: str) -> list[Deviation]:
        return [d for d in self.deviations if d.layer == layer and d.applies(case)]


def load(backend: str) -> Expectations:
    """The expectations of ``backend``; none where it has no file (fault-injection backends)."""
    path = HERE / f"{backend}.json"
    if not path.exists():
        return Expectations(backend)
    data = json.loads(path.read_text())
    parent = load(data["same_as"]) if "same_as" in data else None
    # A backend on the same driver inherits its deviations, but for those it names in "except"
    # (a shader path, say, that does not share the fixed-function path's bug).
    inherited = [d for d in parent.deviations if d.name not in data.get("except", ())] if parent else []
    deviations = inherited + [Deviation(name=d["name"], layer=d["layer"], cases=tuple(d["cases"]), spec=d["spec"],
                            observed=d["observed"], tags=tuple(d.get("tags", ())),
                            status=tuple(d.get("status", ("fail",))),
                            alternative=_alternative(path, d.get("alternative")),
                            run=d.get("run", True), frees=d["frees"],
                            when=_trigger(path, d.get("when")))
                  for d in data["deviations"]]
    rasterizer = data.get("rasterizer", parent.rasterizer if parent else "generic")
    return Expectations(backend, deviations, data.get("exact_share_min"), rasterizer)


#: The alternatives ``compare.compare_vertices`` tests itself (flat feedback, facing, feedback z and colour).
COMPARED_IN_VERTICES = ("flat-feedback-unshaded", "zero-area-piece-facing", "free-feedback-z", "free-feedback-colour")


def _alternative(path: Path, name: str | None) -> str | None:
    if name is not None and name not in alternatives.ALTERNATIVES and name not in COMPARED_IN_VERTICES:
        raise ValueError(f"{path}: unknown alternative {name!r}; use one of "
                         f"{sorted([*alternatives.ALTERNATIVES, *COMPARED_IN_VERTICES])}")
    return name


def _trigger(path: Path, name: str | None) -> str | None:
    if name is not None and name not in TRIGGERS:
        raise ValueError(f"{path}: unknown trigger {name!r} in \"when\"; use one of {sorted(TRIGGERS)} "
                         "or add it to conformance.expectations.TRIGGERS")
    return name
