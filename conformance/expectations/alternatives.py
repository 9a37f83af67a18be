"""What each known deviation frees, as the model can compute it: the deviation's alternative.

An expectations entry's ``"alternative"`` names one of ``ALTERNATIVES`` (or one of the two that
``compare.compare_vertices`` tests itself).  An alternative is what the driver may do instead of
the spec, and no more:

- ``scenes(scene)``: scenes (JSON form) that differ from the case's only in what the deviation
  changes; the model runs each, and the vertices and pixels layers take the hull of the spec's
  bound and theirs (``runner``).  A colour freed over an interval is freed by two scenes at its
  ends: the spec's, and one with the term at the other end (a light's specular colour 0), or
  one clamping the freed channels to 0 and one to 1 (an emission of -FREE or +FREE, which the
  clamp of §2.14.8 takes to 0 or 1 whatever else the colour holds).  Lit colours are monotone
  in each term and interpolation is a convex combination (§3.5.1), so every colour between the
  ends lies in the hull.
- ``errors(calls)``: {index of a call in setup + queries + draw: the error code GL may give
  there instead};
- ``queries(scene)``: {index of a query: the values it may return instead, or None for any}.

A layer that fails against the spec's bound and passes against the alternative's is xfail; one
that fails against both fails: the difference is beyond the deviation's reach.
"""

from __future__ import annotations

import copy
import itertools
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

#: An emission that the clamp of §2.14.8 takes to 1 (and its negative to 0) whatever the other
#: terms are (each is at most a few units: colours and factors of [0, 1] times 8 lights).
FREE = 1.0e6

Call = list[Any]
Scene = dict[str, Any]

_VERTEX_CALLS = ("glDrawArrays", "glDrawElements", "glArrayElement")
_FACES = {"GL_FRONT": ("GL_FRONT",), "GL_BACK": ("GL_BACK",), "GL_FRONT_AND_BACK": ("GL_FRONT", "GL_BACK")}
_ATTENUATION = {"GL_CONSTANT_ATTENUATION": 1.0, "GL_LINEAR_ATTENUATION": 0.0, "GL_QUADRATIC_ATTENUATION": 0.0,
                "GL_SPOT_CUTOFF": 180.0}


@dataclass(frozen=True)
class Alternative:
    """What a deviation frees (see the module's docstring); None where it frees nothing there."""

    scenes: Callable[[Scene], list[Scene]] | None = None
    errors: Callable[[Sequence[Call]], dict[int, int]] | None = None
    queries: Callable[[Scene], dict[int, Any]] | None = None
    #: The model profile the scenes run in (``Context(api=...)``), where it is not the case's own:
    #: "gl" for an ES deviation that GL 1.5 state expresses and ES 1.1 has no call for.
    api: str | None = None
    #: Where the scenes light with colours divided by this factor (or by this function of the
    #: case's scene): the pixel bounds of their runs are multiplied back by it (each bound
    #: widened by its own rounding) before the hull.
    pixel_scale: float | Callable[[Scene], float] | None = None

    def scale_for(self, scene: Scene) -> float | None:
        """``pixel_scale`` for the case whose scene is ``scene``."""
        return self.pixel_scale(scene) if callable(self.pixel_scale) else self.pixel_scale


def is_vertex(call: Sequence[Any]) -> bool:
    """Whether a call emits vertices: glVertex* (not glVertexPointer) or an array draw."""
    name = str(call[0])
    return (name.startswith("glVertex") and name != "glVertexPointer") or name in _VERTEX_CALLS


def _sections(scene: Scene, transform: Callable[[list[Call]], list[Call]]) -> Scene:
    """``scene`` with ``transform`` applied to its setup followed by its draw (the queries stay
    between them; ``transform`` keeps the setup's length marker ``["__draw__"]`` in place)."""
    calls = transform([*scene["setup"], ["__draw__"], *scene["draw"]])
    cut = calls.index(["__draw__"])
    return {**copy.deepcopy(scene), "setup": calls[:cut], "draw": calls[cut + 1:]}


# --- emission: tracked per face, to clamp chosen channels of a face's lit colour ---------------

def _emission_calls(emission: dict[str, list[float]], faces: Sequence[str], channels: Sequence[int],
                    sign: float) -> list[Call]:
    """glMaterialfv(face, GL_EMISSION, ..) for each face: its emission ``emission[face]`` with
    ``channels`` (indices of r, g, b) at sign * FREE."""
    calls = []
    for face in faces:
        value = list(emission[face])
        for c in channels:
            value[c] = sign * FREE
        calls.append(["glMaterialfv", face, "GL_EMISSION", value])
    return calls


def _tracks_emission(call: Sequence[Any]) -> bool:
    return call[0] == "glColorMaterial" and call[2:3] == ["GL_EMISSION"]


def _freeing_from(calls: list[Call], start: Callable[[int, Call], tuple[str, ...] | None],
                  channels: Sequence[int], sign: float) -> list[Call] | None:
    """``calls`` with the ``channels`` of the lit colours of a face clamped to sign's end from the
    first call for which ``start(i, call)`` names faces on: an emission set after that call and
    kept so (later glMaterial(GL_EMISSION) calls keep those channels at the end).  None where
    glColorMaterial tracks the emission (the current colour would override it)."""
    if any(_tracks_emission(c) for c in calls):
        return None
    emission = {"GL_FRONT": [0.0, 0.0, 0.0, 1.0], "GL_BACK": [0.0, 0.0, 0.0, 1.0]}
    freed: tuple[str, ...] = ()
    out: list[Call] = []
    for i, call in enumerate(calls):
        if call[0] == "glMaterialfv" and call[2] == "GL_EMISSION" and call[1] in _FACES:
            for face in _FACES[call[1]]:
                emission[face] = [float(v) for v in call[3]]
            out.append(call)
            out.extend(_emission_calls(emission, freed, channels, sign))
            continue
        out.append(call)
        faces = start(i, call)
        if faces:
            freed = tuple(sorted(set(freed) | set(faces)))
            out.extend(_emission_calls(emission, freed, channels, sign))
    return out


def _both_ends(scene: Scene, start: Callable[[int, Call], tuple[str, ...] | None],
               channels: Sequence[int]) -> list[Scene]:
    """The scenes with ``channels`` freed from ``start`` on (``_freeing_from``) at 0 and at 1."""
    scenes = []
    for sign in (-1.0, 1.0):
        calls = _freeing_from([*scene["setup"], ["__draw__"], *scene["draw"]], start, channels, sign)
        if calls is None:
            return []
        scenes.append(_sections(scene, lambda _, calls=calls: calls))
    return scenes


# --- the alternatives ---------------------------------------------------------------------------

def _vertex_w(call: Sequence[Any]) -> Any:
    """The w of a glVertex4* call (1 for other vertex calls)."""
    name = str(call[0])
    if not name.startswith("glVertex4"):
        return 1
    return call[1][3] if name.endswith("v") else call[4]


def vertex_w_not_one(calls: Sequence[Call]) -> list[int]:
    """Indices of the calls that emit vertices with w != 1: glVertex4*, or an array draw while a
    4-component vertex array is set."""
    four = False
    rows = []
    for i, call in enumerate(calls):
        if call[0] == "glVertexPointer":
            four = call[1] == 4 and any(v[3] != 1 for v in call[4])
        if (str(call[0]).startswith("glVertex4") and _vertex_w(call) != 1) or (four and call[0] in _VERTEX_CALLS):
            rows.append(i)
    return rows


def _free_w_vertices(scene: Scene) -> list[Scene]:
    """vertex-w-ignored frees the RGB of each vertex with w != 1 (lit at (x, y, z) instead of
    (x/w, y/w, z/w), §2.14.1): that vertex (or array draw) at an emission of -FREE, then +FREE,
    both faces, the emission restored after it."""
    calls = [*scene["setup"], ["__draw__"], *scene["draw"]]
    if any(_tracks_emission(c) for c in calls):
        return []
    rows = set(vertex_w_not_one(calls))
    scenes = []
    for sign in (-1.0, 1.0):
        emission = {"GL_FRONT": [0.0, 0.0, 0.0, 1.0], "GL_BACK": [0.0, 0.0, 0.0, 1.0]}
        out: list[Call] = []
        for i, call in enumerate(calls):
            if call[0] == "glMaterialfv" and call[2] == "GL_EMISSION" and call[1] in _FACES:
                for face in _FACES[call[1]]:
                    emission[face] = [float(v) for v in call[3]]
            if i in rows:
                out += [*_emission_calls(emission, ("GL_FRONT", "GL_BACK"), (0, 1, 2), sign), call,
                        *_emission_calls(emission, ("GL_FRONT", "GL_BACK"), (), sign)]
            else:
                out.append(call)
        scenes.append(_sections(scene, lambda _, out=out: out))
    return scenes


def zero_shininess_lights(calls: Sequence[Call]) -> set[str]:
    """The lights whose attenuation or spot cutoff some call sets to other than its default."""
    return {c[1] for c in calls if str(c[0]).startswith("glLight") and not str(c[0]).startswith("glLightModel")
            and c[2] in _ATTENUATION and c[3] != _ATTENUATION[c[2]]}


def _free_specular(scene: Scene) -> list[Scene]:
    """zero-shininess-attenuated frees the specular term of each light it names (anywhere from 0
    to its spec value): the scene with those lights' GL_SPECULAR black."""
    lights = zero_shininess_lights([*scene["setup"], *scene["draw"]])

    def black(calls: list[Call]) -> list[Call]:
        out = [["glLightfv", light, "GL_SPECULAR", [0.0, 0.0, 0.0, 1.0]] for light in sorted(lights)]
        return out + [c for c in calls if not (str(c[0]).startswith("glLight") and c[1] in lights
                                              and c[2:3] == ["GL_SPECULAR"])]
    return [_sections(scene, black)]


#: The material parameters glColorMaterial's mode may name (§2.14.3), as (face, parameter) pairs.
_TRACKABLE = ("GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR", "GL_EMISSION", "GL_AMBIENT_AND_DIFFUSE")
Pair = tuple[str, str]


def material_pairs(face: Any, pname: Any) -> frozenset[Pair]:
    """The (face, parameter) pairs a glMaterial or glColorMaterial of ``face``, ``pname`` names
    (GL_FRONT_AND_BACK both faces, GL_AMBIENT_AND_DIFFUSE both parameters); none for a face or
    parameter glColorMaterial cannot track."""
    if face not in _FACES or pname not in _TRACKABLE:
        return frozenset()
    names = ("GL_AMBIENT", "GL_DIFFUSE") if pname == "GL_AMBIENT_AND_DIFFUSE" else (pname,)
    return frozenset((f, p) for f in _FACES[face] for p in names)


def color_value(call: Sequence[Any]) -> tuple[float, ...] | None:
    """The RGBA a glColor call makes current (§2.7: a missing alpha is 1; ub components c/255),
    or None for a form this does not convert."""
    name, args = str(call[0]), list(call[1:])
    if name.endswith("v"):
        name, args = name[:-1], list(args[0]) if args else []
    size, kind = name[len("glColor"):len("glColor") + 1], name[len("glColor") + 1:]
    scale = {"f": 1.0, "d": 1.0, "ub": 255.0}.get(kind)
    if scale is None or size not in ("3", "4") or len(args) != int(size):
        return None
    rgba = [float(a) / scale for a in args]
    return tuple(rgba + [1.0] * (4 - len(rgba)))


@dataclass(frozen=True)
class KeptMaterial:
    """One glEnable(GL_COLOR_MATERIAL) at which Mesa keeps glMaterial values (the
    color-material-enabled-after-material trigger).

    enable: its index in the calls; colour: the current colour there (None: not known).  kept:
    the (face, parameter) pairs glColorMaterial's mode tracks whose glMaterial was given while
    GL_COLOR_MATERIAL was disabled, since its last enable: they keep that value where §2.14.3
    has them take the current colour.  mode:
    glColorMaterial's (face, mode) at the enable.  end: the index of the call that ends the
    keeping, None where nothing does: a glColor between glBegin and glEnd, one outside them
    that changes the current colour, a glColorMaterial of another (face, mode), which track
    from that call on (``ends``: "color-inside", "color", "mode"), or glDisable(GL_COLOR_MATERIAL)
    ("disable").  until: where the kept values stop differing from the spec's: the end, but
    after a glDisable the next glEnable(GL_COLOR_MATERIAL), and after a glColorMaterial that
    leaves some kept pair untracked, the next glEnable or glColorMaterial that tracks them all
    (None: none; they keep the value).
    """

    enable: int
    kept: frozenset[Pair]
    mode: tuple[str, str]
    colour: tuple[float, ...] | None
    end: int | None = None
    ends: str | None = None
    until: int | None = None


def kept_materials(calls: Sequence[Call]) -> list[KeptMaterial]:
    """Each KeptMaterial of ``calls`` (setup then draw, enum names as strings; a ``["__draw__"]``
    marker is passed over), in order, as measured on llvmpipe (Mesa 22.3.6) for every order of
    glMaterial, glColor, glEnable, glDisable and glColorMaterial (tests/test_runner.py)."""
    from . import sets_current_color  # imported late: the package imports this module
    mode, enabled, inside = ("GL_FRONT_AND_BACK", "GL_AMBIENT_AND_DIFFUSE"), False, False
    colour: tuple[float, ...] | None = (1.0, 1.0, 1.0, 1.0)
    pending: frozenset[Pair] = frozenset()
    found: list[KeptMaterial] = []
    open_: KeptMaterial | None = None
    for i, call in enumerate(calls):
        name = str(call[0])
        inside = name == "glBegin" or (inside and name != "glEnd")
        cap = call[1:2] == ["GL_COLOR_MATERIAL"]
        if open_ is not None:
            ends = None
            if sets_current_color(name) and (inside or color_value(call) is None or color_value(call) != colour):
                ends = "color-inside" if inside else "color"
            elif name == "glColorMaterial" and material_pairs(*call[1:3]) and tuple(call[1:3]) != mode:
                ends = "mode"
            elif name == "glDisable" and cap:
                ends = "disable"
            if ends is not None:
                kept = open_.kept

                def retracks(later: Sequence[Any]) -> bool:   # called within this iteration (B023)
                    return (later[0] == "glEnable" and later[1:2] == ["GL_COLOR_MATERIAL"]) or (
                        ends == "mode" and later[0] == "glColorMaterial" and kept <= material_pairs(*later[1:3]))  # noqa: B023
                lasting = ends == "disable" or (ends == "mode" and not kept <= material_pairs(*call[1:3]))
                until = next((j for j in range(i + 1, len(calls)) if retracks(calls[j])), None) if lasting else i
                found.append(replace(open_, end=i, ends=ends, until=until))
                open_ = None
        if name.startswith("glMaterial") and not enabled:
            pending |= material_pairs(*call[1:3])
        elif name == "glColorMaterial" and material_pairs(*call[1:3]):
            mode = (call[1], call[2])
        elif name == "glEnable" and cap and not enabled:
            kept = pending & material_pairs(*mode)
            if kept:
                open_ = KeptMaterial(i, kept, mode, colour)
            enabled, pending = True, frozenset()
        elif name == "glDisable" and cap:
            enabled = False
        elif sets_current_color(name):
            colour = color_value(call)
    return found + ([open_] if open_ is not None else [])


def _kept_material(scene: Scene) -> list[Scene]:
    """color-material-enable-keeps-material: the scene that does, by §2.14.3's rules, what Mesa
    does from each such enable (``kept_materials``) to the end of the keeping: the enable waits,
    and glMaterial gives the pairs the mode tracks but does not keep the current colour (which
    only the end may change), so the kept pairs keep their glMaterial value; the enable comes back
    before a glColor that ends it, after a glColorMaterial that does (which then tracks its own
    pairs), or after the glEnd of a primitive whose glColor does (glMaterial gives every tracked
    pair each colour from that glColor to glEnd).  A keeping whose colour is not known stays as
    the spec has it (the case then fails)."""
    from . import sets_current_color  # imported late: the package imports this module
    enable = ["glEnable", "GL_COLOR_MATERIAL"]

    def materials(pairs: frozenset[Pair], colour: tuple[float, ...] | None) -> list[Call]:
        return [] if colour is None else [["glMaterialfv", face, pname, list(colour)] for face, pname in sorted(pairs)]

    def keep(calls: list[Call]) -> list[Call]:
        windows = {k.enable: k for k in kept_materials(calls) if k.colour is not None}
        out: list[Call] = []
        active: KeptMaterial | None = None
        following = False        # from a glColor that ended a keeping inside glBegin to glEnd
        for i, call in enumerate(calls):
            name = str(call[0])
            if i in windows:
                active = windows[i]
                out.extend(materials(material_pairs(*active.mode) - active.kept, active.colour))
                continue
            if active is None:
                out.append(call)
                continue
            tracked = material_pairs(*active.mode)
            following = following or (i == active.end and active.ends == "color-inside")
            if following:
                out.extend([call, *(materials(tracked, color_value(call)) if sets_current_color(name) else [])])
                if name == "glEnd":
                    out.append(enable)
                    following, active = False, None
            elif i == active.end:
                out.extend({"color": [enable, call], "mode": [call, enable]}.get(str(active.ends), [call]))
                active = None
            elif not ((name == "glEnable" and call[1:2] == ["GL_COLOR_MATERIAL"])
                      or (name.startswith("glMaterial") and material_pairs(*call[1:3])
                          and material_pairs(*call[1:3]) <= tracked)):
                out.append(call)  # (a repeated enable, and a glMaterial of tracked pairs, do nothing in Mesa)
        return out
    return [_sections(scene, keep)]


def _back_color_material_faces(i: int, call: Call) -> tuple[str, ...] | None:
    return ("GL_BACK",) if call[0] == "glColorMaterial" and call[1] == "GL_BACK" else None


def _free_back_green_blue(scene: Scene) -> list[Scene]:
    """back-color-material frees the green and blue of the back colours from
    glColorMaterial(GL_BACK, ..) on (llvmpipe gives 0 there, §2.14.3 the tracked colour's)."""
    return _both_ends(scene, _back_color_material_faces, (1, 2))


def _material_in_primitive_faces(scene: Scene) -> Callable[[int, Call], tuple[str, ...] | None]:
    inside = [False]

    def start(i: int, call: Call) -> tuple[str, ...] | None:
        inside[0] = call[0] == "glBegin" or (inside[0] and call[0] != "glEnd")
        if inside[0] and str(call[0]).startswith("glMaterial") and call[1] in ("GL_BACK", "GL_FRONT_AND_BACK"):
            return ("GL_FRONT", "GL_BACK") if call[1] == "GL_FRONT_AND_BACK" else ("GL_BACK",)
        return None
    return start


def _free_material_in_primitive(scene: Scene) -> list[Scene]:
    """back-material-in-primitive frees the green and blue of the faces a glMaterial(GL_BACK or
    GL_FRONT_AND_BACK) between glBegin and glEnd names, from the glBegin of that primitive on
    (llvmpipe's come out wrong at every vertex of it, those before the call too)."""
    calls = [*scene["setup"], ["__draw__"], *scene["draw"]]
    start = _material_in_primitive_faces(scene)
    faces_at = {i: start(i, c) for i, c in enumerate(calls)}
    begin = 0
    begins: dict[int, tuple[str, ...]] = {}
    for i, call in enumerate(calls):
        if call[0] == "glBegin":
            begin = i
        if faces_at[i]:
            begins[begin] = tuple(sorted(set(begins.get(begin, ())) | set(faces_at[i] or ())))
    return _both_ends(scene, lambda i, call: begins.get(i), (1, 2))


#: The vector parameters each scalar setter (glLightf, glMaterialf, glLightModelf and their i
#: forms) must reject with GL_INVALID_ENUM (§2.14.2).
VECTOR_PNAMES = {"glLight": {"GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR", "GL_POSITION", "GL_SPOT_DIRECTION"},
                 "glMaterial": {"GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR", "GL_EMISSION", "GL_AMBIENT_AND_DIFFUSE",
                                "GL_COLOR_INDEXES"},
                 "glLightModel": {"GL_LIGHT_MODEL_AMBIENT"}}


def scalar_form_target(call: Sequence[Any]) -> tuple[str, ...] | None:
    """(setter, target..., pname) of glLightf/i, glMaterialf/i or glLightModelf/i given a vector
    parameter, or None for any other call."""
    name = str(call[0])
    setter = name[:-1]
    if setter not in VECTOR_PNAMES or name[-1] not in "fi":
        return None
    if setter == "glLightModel":
        return (setter, call[1]) if call[1] in VECTOR_PNAMES[setter] else None
    return (setter, call[1], call[2]) if len(call) > 2 and call[2] in VECTOR_PNAMES[setter] else None


def _scalar_form_errors(calls: Sequence[Call]) -> dict[int, int]:
    """scalar-form-of-vector-pname frees the error of each such call: GL_NO_ERROR there."""
    return {i: 0 for i, call in enumerate(calls) if scalar_form_target(call)}


_QUERY_OF = {"glGetLightfv": "glLight", "glGetLightiv": "glLight", "glGetMaterialfv": "glMaterial",
             "glGetMaterialiv": "glMaterial"}


def _scalar_form_queries(scene: Scene) -> dict[int, Any]:
    """... and any value of the queries of the parameter such a call set (it reads past the
    value); a face GL_FRONT_AND_BACK sets both faces."""
    targets = set()
    for call in scene["setup"]:
        target = scalar_form_target(call)
        if target and target[0] == "glMaterial":
            targets |= {("glMaterial", face, target[2]) for face in _FACES.get(target[1], (target[1],))}
        elif target:
            targets.add(target)
    freed = {}
    for i, query in enumerate(scene["queries"]):
        setter = _QUERY_OF.get(query[0], "glLightModel" if query[1:2] == ["GL_LIGHT_MODEL_AMBIENT"] else None)
        key = (setter, *query[1:3]) if setter != "glLightModel" else (setter, query[1])
        if key in targets:
            freed[i] = None
    return freed


def _free_after_scalar_form(scene: Scene) -> list[Scene]:
    """... and the RGB of both faces' lit colours after it (the parameter's value is what lies
    past the scalar: any value)."""
    return _both_ends(scene, lambda i, call: ("GL_FRONT", "GL_BACK") if scalar_form_target(call) else None,
                      (0, 1, 2))


def _blend_saturate_errors(calls: Sequence[Call]) -> dict[int, int]:
    """blend-destination-saturate frees the error of glBlendFunc(.., GL_SRC_ALPHA_SATURATE):
    GL_NO_ERROR."""
    return {i: 0 for i, c in enumerate(calls) if c[0] == "glBlendFunc" and c[2:3] == ["GL_SRC_ALPHA_SATURATE"]}


def _blend_saturate_queries(scene: Scene) -> dict[int, Any]:
    """... and GL_BLEND_DST after it reads back GL_SRC_ALPHA_SATURATE (0x0308)."""
    if not _blend_saturate_errors(scene["setup"]):
        return {}
    return {i: [0x0308] for i, q in enumerate(scene["queries"]) if q[1:2] == ["GL_BLEND_DST"]}


#: The pushes' groups whose state Mesa 22.3.6's glPopAttrib may keep as changed, and the calls
#: that change that state (expectations.changes_what_pop_may_keep names the same).
_KEPT_KINDS = ("light-enable", "material", "current")


def _pop_kept(scene: Scene) -> list[Scene]:
    """pop-attrib-incomplete frees which of the light enables, materials and current colour and
    normal changed inside a push a glPopAttrib restores: for each non-empty choice of those
    kinds, the scene with that kind's calls made inside the push repeated after its pop."""
    from . import pop_may_keep
    scenes = []
    for r in range(1, len(_KEPT_KINDS) + 1):
        for kinds in itertools.combinations(_KEPT_KINDS, r):
            def keep(calls: list[Call], kinds: tuple[str, ...] = kinds) -> list[Call]:
                out: list[Call] = []
                pushed: list[tuple[int, list[Call]]] = []
                for call in calls:
                    out.append(call)
                    if call[0] == "glPushAttrib":
                        pushed.append((call[1], []))
                    elif call[0] == "glPopAttrib" and pushed:
                        _, changed = pushed.pop()
                        out.extend(changed)
                    else:
                        for mask, changed in pushed:
                            if pop_may_keep(call, mask) in kinds:
                                changed.append(call)
                return out
            scenes.append(_sections(scene, keep))
    return scenes


def _shifted_points(scene: Scene) -> list[Scene]:
    """wide-points-shifted frees a wide point's position by one pixel in x, y or both (softpipe's
    are drawn one off): each point draw with the viewport moved by (dx, dy), |dx|, |dy| <= 1."""
    scenes = []
    for dx, dy in itertools.product((-1, 0, 1), repeat=2):
        if dx == dy == 0:
            continue
        def shift(calls: list[Call], dx: int = dx, dy: int = dy) -> list[Call]:
            viewport = [0, 0, *scene["size"]]
            out: list[Call] = []
            points = False
            for call in calls:
                if call[0] == "glViewport":
                    viewport = list(call[1:5])
                starts = (call[0] == "glBegin" and call[1] == "GL_POINTS") or (
                    call[0] in ("glDrawArrays", "glDrawElements") and call[1] == "GL_POINTS")
                if starts:
                    out.append(["glViewport", viewport[0] + dx, viewport[1] + dy, viewport[2], viewport[3]])
                    points = True
                out.append(call)
                if points and (call[0] == "glEnd" or call[0] in ("glDrawArrays", "glDrawElements")):
                    out.append(["glViewport", *viewport])
                    points = False
            return out
        scenes.append(_sections(scene, shift))
    return scenes


def point_sizes(calls: Sequence[Call]) -> list[float]:
    """The sizes the glPointSize and glPointSizex calls among ``calls`` set (GLfixed: x / 2^16)."""
    return [float(c[1]) / (65536.0 if c[0] == "glPointSizex" else 1.0) for c in calls
            if c[0] in ("glPointSize", "glPointSizex") and len(c) > 1 and isinstance(c[1], (int, float))]


def _whole_point_sizes(scene: Scene) -> list[Scene]:
    """unrounded-point-size (ANGLE's ES 1.1) draws a non-antialiased point of size s as the
    square of side s about its position, not of side round(s) (§3.3): a run of floor(s) or
    ceil(s) centres in x and in y, the nearest to the point, by where it lies.  Those are §3.3's
    squares of the two whole sizes about the same point, so each point lies in the hull of the
    scene with every size s taken down to floor(s) (at least 1) and of the scene with it taken
    up to ceil(s); whole sizes are left as they are."""
    def resized(calls: list[Call], whole: Callable[[float], float]) -> list[Call]:
        out = []
        for call in calls:
            if call[0] in ("glPointSize", "glPointSizex") and point_sizes([call]):
                size = point_sizes([call])[0]
                call = ["glPointSize", float(max(1.0, whole(size)))] if size % 1 else call
            out.append(call)
        return out
    return [_sections(scene, lambda calls, w=w: resized(calls, w)) for w in (math.floor, math.ceil)]


#: The client-array capabilities of GL 1.5 (§2.8): glEnableClientState's, not glEnable's.
CLIENT_ARRAY_CAPS = frozenset({"GL_VERTEX_ARRAY", "GL_NORMAL_ARRAY", "GL_COLOR_ARRAY", "GL_INDEX_ARRAY",
                               "GL_TEXTURE_COORD_ARRAY", "GL_EDGE_FLAG_ARRAY", "GL_FOG_COORD_ARRAY",
                               "GL_SECONDARY_COLOR_ARRAY"})
#: Those the model holds (glfixed_ref.context.CLIENT_ARRAYS); the others feed nothing it draws.
_MODELLED_ARRAYS = ("GL_VERTEX_ARRAY", "GL_NORMAL_ARRAY", "GL_COLOR_ARRAY")


def client_array_cap(call: Sequence[Any]) -> str | None:
    """The client-array capability a glEnable or glDisable call names (by name or number; the
    fog coordinate array by either of its names), or None."""
    from glfixed_ref.enums import BY_NAME
    if call[0] not in ("glEnable", "glDisable") or len(call) < 2:
        return None
    value = BY_NAME.get(call[1], call[1]) if isinstance(call[1], str) else call[1]
    return next((name for name in sorted(CLIENT_ARRAY_CAPS) if BY_NAME.get(name) == value), None)


def _client_array_cap_errors(calls: Sequence[Call]) -> dict[int, int]:
    """client-array-cap-accepted frees the error of glEnable/glDisable of a client array:
    GL_NO_ERROR there."""
    return {i: 0 for i, call in enumerate(calls) if client_array_cap(call)}


def _client_array_cap_scenes(scene: Scene) -> list[Scene]:
    """... and what follows it: the scene with each such call made glEnableClientState or
    glDisableClientState of that array (Mesa's compatibility context does so), those of arrays
    the model does not hold left out."""
    def as_client_state(calls: list[Call]) -> list[Call]:
        out: list[Call] = []
        for call in calls:
            cap = client_array_cap(call)
            if cap is None:
                out.append(call)
            elif cap in _MODELLED_ARRAYS:
                out.append([f"{call[0]}ClientState", cap])
        return out
    return [_sections(scene, as_client_state)]


#: The integer normal-array types and their bits (Table 2.9's b): Mesa's glDrawArrays and
#: glDrawElements convert them as c / (2^(b-1) - 1), clamped to -1.
SNORM_NORMAL_TYPES = {"GL_BYTE": 8, "GL_SHORT": 16, "GL_INT": 32}
_ARRAY_DRAWS = ("glDrawArrays", "glDrawElements")


def _enum_name(value: Any, names: Sequence[str]) -> str | None:
    """Which of ``names`` an enum argument (a name or its number) is, or None."""
    from glfixed_ref.enums import BY_NAME
    number = BY_NAME.get(value, value) if isinstance(value, str) else value
    return next((name for name in names if BY_NAME[name] == number), None)


def snorm_normal_draws(calls: Sequence[Sequence[Any]]) -> list[int]:
    """The indices of the glDrawArrays and glDrawElements calls that read an enabled normal
    array of GL_BYTE, GL_SHORT or GL_INT (enabled by glEnableClientState, or by glEnable as Mesa
    takes it: client-array-cap-accepted), not compiled into a display list (Mesa 22.3.6
    converts a draw compiled by glNewList, GL_COMPILE or GL_COMPILE_AND_EXECUTE, by the spec's
    rule, as it does glArrayElement's and glNormal3b/s/i's)."""
    kind, enabled, compiling, found = None, False, False, []
    for i, call in enumerate(calls):
        name = call[0]
        if name == "glNormalPointer" and len(call) > 1:
            kind = _enum_name(call[1], tuple(SNORM_NORMAL_TYPES))
        elif name in ("glEnableClientState", "glDisableClientState", "glEnable", "glDisable") and len(call) > 1 \
                and _enum_name(call[1], ("GL_NORMAL_ARRAY",)):
            enabled = name.startswith("glEnable")
        elif name == "glNewList":
            compiling = True
        elif name == "glEndList":
            compiling = False
        elif name in _ARRAY_DRAWS and enabled and kind and not compiling:
            found.append(i)
    return found


def _snorm(value: Any, bits: int) -> Any:
    """An integer component (or nested lists of them) as Mesa's array draws take it: c / (2^(b-1) - 1),
    at least -1."""
    if isinstance(value, (list, tuple)):
        return [_snorm(v, bits) for v in value]
    return max(float(value) / float(2 ** (bits - 1) - 1), -1.0)


def _snorm_normal_scenes(scene: Scene) -> list[Scene]:
    """snorm-normal-array frees the normals that an array draw (``snorm_normal_draws``) takes
    from an integer normal array, and nothing else: the scene with each such draw between a
    glNormalPointer of GL_FLOAT, each component c / (2^(b-1) - 1) (at least -1) and its stride
    kept in elements, and the original glNormalPointer again (glArrayElement, compiled draws and
    every other draw keep the spec's rule)."""
    def around_draws(calls: list[Call]) -> list[Call]:
        draws, pointer, out = set(snorm_normal_draws(calls)), None, []
        for i, call in enumerate(calls):
            if call[0] == "glNormalPointer":
                pointer = call
            if i in draws and pointer is not None:
                bits = SNORM_NORMAL_TYPES[str(_enum_name(pointer[1], tuple(SNORM_NORMAL_TYPES)))]
                out += [["glNormalPointer", "GL_FLOAT", int(pointer[2]) // (bits // 8) * 4, _snorm(pointer[3], bits)],
                        call, copy.deepcopy(pointer)]
            else:
                out.append(call)
        return out
    return [_sections(scene, around_draws)] if snorm_normal_draws([*scene["setup"], *scene["draw"]]) else []


#: ES 1.1 calls and the GL 1.5 calls they equal (``conformance.gles1`` made the first from the second).
_DESKTOP_FORMS = {"glOrthof": "glOrtho", "glFrustumf": "glFrustum", "glDepthRangef": "glDepthRange",
                  "glClearDepthf": "glClearDepth"}


def _unconverted_fixed_form(call: Sequence[Any]) -> bool:
    """A fixed-point call (OES_fixed_point: a name ending in x or xv, not glPushMatrix or
    glPopMatrix) that ``_float_form`` has no float form for."""
    name = str(call[0])
    return name.endswith(("x", "xv")) and not name.endswith("Matrix") and name not in _FIXED_FORMS


#: The least factor unclamped-vertex-colours divides the light colours by: vertex colours up to
#: it survive the clamp of §2.14.8 in the divided scene.
UNCLAMPED_SCALE = 4.0
_LIGHT_COLORS = ("GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR")
_UNCLAMPED_SCALES: dict[str, float] = {}


def unclamped_peak(scene: Scene) -> float:
    """The largest red, green or blue that lighting gives a vertex of ``scene`` (an ES 1.1 scene)
    before §2.14.8's clamp: the emission, the light-model ambient term and every light's
    attenuated, spotlit terms (§2.14.1) of each vertex's record, the vertices lit in GL 1.5 as
    the points of the scene's point scene (``conformance.gles1.points_scene``: every vertex of
    every draw, inside the view volume or not, lit as drawn); 0 where there is no point scene."""
    from ..gles1 import points_scene
    from ..model import run_model
    from ..scene import decode

    points, _ = points_scene(scene)
    if points is None or any(_unconverted_fixed_form(c) for c in [*points["setup"], *points["draw"]]):
        return 0.0
    run = run_model(decode(_sections(points, lambda calls: [_float_form(c) for c in calls]), "peak"), ("feedback",))
    peak = 0.0
    for record in run.vertex_records:
        lit = None if record is None else record.lit
        if lit is None or lit.emission is None or lit.scene_ambient is None:
            continue
        k = record.row  # type: ignore[union-attr]
        total = lit.emission[k] + lit.scene_ambient[k] + sum(
            (t.attenuation[k] * t.spot[k] * (t.ambient[k] + t.diffuse[k] + t.specular[k]) for t in lit.terms),
            start=np.zeros(4))
        peak = max(peak, float(np.max(total[:3])))
    return peak


def unclamped_scale(scene: Scene) -> float:
    """The factor unclamped-vertex-colours divides ``scene``'s light colours by: UNCLAMPED_SCALE,
    or the least power of two at or above ``unclamped_peak`` where that is larger, so that every
    vertex's colour survives the clamp in the divided scene (a power of two divides and
    multiplies back exactly).  The multiplied-back bound is the divided scene's byte times the
    factor: a factor of 512 leaves a pixel either 255 or free."""
    key = json.dumps(scene, sort_keys=True)
    if key not in _UNCLAMPED_SCALES:
        peak = unclamped_peak(scene)
        _UNCLAMPED_SCALES[key] = UNCLAMPED_SCALE if peak <= UNCLAMPED_SCALE else 2.0 ** math.ceil(math.log2(peak))
    return _UNCLAMPED_SCALES[key]


def _unclamped_vertex_colours(scene: Scene) -> list[Scene]:
    """unclamped-vertex-colours (Mesa's ES 1.1) interpolates the lit colours before clamping
    them (clamping per fragment).  Every lit term is a light colour, the light-model ambient or
    the emission times factors the scene leaves alone (§2.14.1), so the scene with those divided
    by ``unclamped_scale`` (UNCLAMPED_SCALE, or more where the model lights a vertex higher) lights
    each vertex with c divided by it, unclamped; its pixel bound, multiplied back
    (``Alternative.pixel_scale``, the runner), bounds clamp(interpolated c).  Run in GL 1.5 (``api="gl"``, the ES forms taken to their
    float forms).  None where a fixed-point form has no float form here."""
    calls = [*scene["setup"], *scene["draw"]]
    if any(_unconverted_fixed_form(c) for c in calls):
        return []
    k = unclamped_scale(scene)

    def divided(rgba: list[Any]) -> list[Any]:
        return [v / k for v in rgba[:3]] + list(rgba[3:])

    def scaled(calls: list[Call]) -> list[Call]:
        defaults: list[Call] = [["glLightModelfv", "GL_LIGHT_MODEL_AMBIENT", divided([0.2, 0.2, 0.2, 1.0])]]
        for i in range(8):
            white = [1.0, 1.0, 1.0, 1.0] if i == 0 else [0.0, 0.0, 0.0, 1.0]
            defaults += [["glLightfv", f"GL_LIGHT{i}", "GL_AMBIENT", [0.0, 0.0, 0.0, 1.0]],
                         ["glLightfv", f"GL_LIGHT{i}", "GL_DIFFUSE", divided(white)],
                         ["glLightfv", f"GL_LIGHT{i}", "GL_SPECULAR", divided(white)]]
        out = []
        for call in (_float_form(c) for c in calls):
            name = str(call[0])
            if name == "glLightfv" and call[2] in _LIGHT_COLORS and isinstance(call[3], list):
                call = [*call[:3], divided(call[3])]
            elif name == "glLightModelfv" and call[1] == "GL_LIGHT_MODEL_AMBIENT" and isinstance(call[2], list):
                call = [*call[:2], divided(call[2])]
            elif name == "glMaterialfv" and call[2] == "GL_EMISSION" and isinstance(call[3], list):
                call = [*call[:3], divided(call[3])]
            out.append(call)
        return defaults + out
    queries = [[_FIXED_QUERIES.get(str(q[0]), q[0]), *q[1:]] for q in scene["queries"]]
    return [{**_sections(scene, scaled), "queries": queries}]


#: The fixed-point queries and the float ones of the same state (their values are not compared).
_FIXED_QUERIES = {"glGetFixedv": "glGetFloatv", "glGetLightxv": "glGetLightfv", "glGetMaterialxv": "glGetMaterialfv"}


#: Fixed-point calls and their float forms: GLfixed x is the GLfloat x / 2^16 (OES_fixed_point).
_FIXED_FORMS = {"glLightx": "glLightf", "glLightxv": "glLightfv", "glMaterialx": "glMaterialf",
                "glMaterialxv": "glMaterialfv", "glLightModelx": "glLightModelf", "glLightModelxv": "glLightModelfv",
                "glNormal3x": "glNormal3f", "glColor4x": "glColor4f"}
_FIXED_ARGS = {"glLightx": (2,), "glLightxv": (2,), "glMaterialx": (2,), "glMaterialxv": (2,), "glLightModelx": (1,),
               "glLightModelxv": (1,), "glNormal3x": (0, 1, 2), "glColor4x": (0, 1, 2, 3)}


def _float_form(call: Call, desktop: bool = True) -> Call:
    """A call of an ES scene with floats for fixed point: a fixed-point form as its float form of
    x / 2^16, a GL_FIXED array as a GL_FLOAT one; and, with ``desktop``, as GL 1.5 says it
    (glOrthof as glOrtho)."""
    name = str(call[0])
    if name in _FIXED_FORMS:
        args = list(call[1:])
        for i in _FIXED_ARGS[name]:
            args[i] = [v / 65536.0 for v in args[i]] if isinstance(args[i], list) else args[i] / 65536.0
        return [_FIXED_FORMS[name], *args]
    pointer = {"glVertexPointer": 2, "glNormalPointer": 1, "glColorPointer": 2}.get(name)
    if pointer is not None and call[pointer] == "GL_FIXED":
        data = [[v / 65536.0 for v in row] for row in call[-1]]
        return [*call[:pointer], "GL_FLOAT", *call[pointer + 1:-1], data]
    return [_DESKTOP_FORMS.get(name, name) if desktop else name, *call[1:]]


def _one_sided(scene: Scene) -> list[Scene]:
    """two-side-ignored (ANGLE's ES 1.1) frees the colour of back-facing polygons to their
    one-sided colour (front material, normal as given, §2.14.1): the scene with every
    GL_LIGHT_MODEL_TWO_SIDE set to 0."""
    def one_sided(calls: list[Call]) -> list[Call]:
        return [[c[0], c[1], [0.0] if isinstance(c[2], list) else 0] if str(c[0]).startswith("glLightModel")
                and c[1:2] == ["GL_LIGHT_MODEL_TWO_SIDE"] else c for c in calls]
    return [_sections(scene, one_sided)]


def alpha_refs(calls: Sequence[Call]) -> list[float]:
    """The reference values of the glAlphaFunc calls outside [0, 1] (GL clamps them, §4.1.4)."""
    return [float(c[2]) for c in calls if c[0] == "glAlphaFunc" and len(c) > 2
            and isinstance(c[2], (int, float)) and not 0.0 <= c[2] <= 1.0]


def _alpha_ref_queries(scene: Scene) -> dict[int, Any]:
    """alpha-ref-unclamped frees GL_ALPHA_TEST_REF's queries after a glAlphaFunc of a reference
    outside [0, 1]: glGetFloatv may return the reference as given (the last glAlphaFunc's)."""
    calls = [c for c in scene["setup"] if c[0] == "glAlphaFunc"]
    if not calls or not alpha_refs(calls[-1:]):
        return {}
    ref = float(calls[-1][2])
    return {i: [ref] for i, q in enumerate(scene["queries"]) if q[:2] == ["glGetFloatv", "GL_ALPHA_TEST_REF"]}


_CONSTANT_FACTORS = ("GL_CONSTANT_COLOR", "GL_ONE_MINUS_CONSTANT_COLOR", "GL_CONSTANT_ALPHA", "GL_ONE_MINUS_CONSTANT_ALPHA")


def _constant_blend_errors(calls: Sequence[Call]) -> dict[int, int]:
    """constant-blend-factor-accepted frees the error of glBlendFunc with a constant factor."""
    return {i: 0 for i, c in enumerate(calls) if c[0] == "glBlendFunc" and set(c[1:3]) & set(_CONSTANT_FACTORS)}


def _constant_blend_queries(scene: Scene) -> dict[int, Any]:
    """... and GL_BLEND_SRC / GL_BLEND_DST after it (any value: the factors as given)."""
    if not _constant_blend_errors(scene["setup"]):
        return {}
    return {i: None for i, q in enumerate(scene["queries"]) if q[1:2] in (["GL_BLEND_SRC"], ["GL_BLEND_DST"])}


def _is_query_of(call: Sequence[Any], pname: str, functions: tuple[str, ...]) -> bool:
    return str(call[0]) in functions and pname in call[1:3]


_GETS = ("glGetBooleanv", "glGetIntegerv", "glGetFloatv", "glGetFixedv")
_MATERIAL_GETS = ("glGetMaterialfv", "glGetMaterialxv", "glGetMaterialiv")


def _polygon_mode_errors(calls: Sequence[Call]) -> dict[int, int]:
    """polygon-mode-extension frees the error of glGet*(GL_POLYGON_MODE): GL_NO_ERROR."""
    return {i: 0 for i, c in enumerate(calls) if _is_query_of(c, "GL_POLYGON_MODE", _GETS)}


def _polygon_mode_queries(scene: Scene) -> dict[int, Any]:
    """... and its value (any: the extension's polygon mode state)."""
    return {i: None for i, q in enumerate(scene["queries"]) if _is_query_of(q, "GL_POLYGON_MODE", _GETS)}


def _ambient_and_diffuse_errors(calls: Sequence[Call]) -> dict[int, int]:
    """ambient-and-diffuse-query-accepted frees the error of glGetMaterial*(.., GL_AMBIENT_AND_DIFFUSE)."""
    return {i: 0 for i, c in enumerate(calls) if _is_query_of(c, "GL_AMBIENT_AND_DIFFUSE", _MATERIAL_GETS)}


def _ambient_and_diffuse_queries(scene: Scene) -> dict[int, Any]:
    """... and its value (any)."""
    return {i: None for i, q in enumerate(scene["queries"])
            if _is_query_of(q, "GL_AMBIENT_AND_DIFFUSE", _MATERIAL_GETS)}


def diffuse_alpha_calls(calls: Sequence[Call]) -> list[int]:
    """Indices of the glMaterial calls that set a diffuse alpha other than 1 (GL_DIFFUSE or
    GL_AMBIENT_AND_DIFFUSE)."""
    return [i for i, c in enumerate(calls) if str(c[0]).startswith("glMaterial") and len(c) > 3
            and c[2] in ("GL_DIFFUSE", "GL_AMBIENT_AND_DIFFUSE") and isinstance(c[3], list) and len(c[3]) > 3
            and c[3][3] != (65536 if str(c[0]).endswith("xv") else 1)]


def _diffuse_alpha_one(scene: Scene) -> list[Scene]:
    """lit-alpha-one (ANGLE's ES 1.1) frees the alpha of lit colours to 1: the scene with every
    material diffuse alpha 1 (§2.14.1 takes the lit alpha from it, and nothing else)."""
    def one(calls: list[Call]) -> list[Call]:
        marked = set(diffuse_alpha_calls(calls))
        return [[*c[:3], [*c[3][:3], 65536 if str(c[0]).endswith("xv") else 1.0]] if i in marked else c
                for i, c in enumerate(calls)]
    return [_sections(scene, one)]


def _texcoord_q_zero_queries(scene: Scene) -> dict[int, Any]:
    """initial-texcoord-q-zero frees glGetFloatv(GL_CURRENT_TEXTURE_COORDS) of a scene that never
    sets them: (0, 0, 0, 0) instead of (0, 0, 0, 1)."""
    if any(str(c[0]).startswith(("glTexCoord", "glMultiTexCoord")) for c in scene["setup"]):
        return {}
    return {i: [0.0, 0.0, 0.0, 0.0] for i, q in enumerate(scene["queries"])
            if _is_query_of(q, "GL_CURRENT_TEXTURE_COORDS", ("glGetFloatv",))}


ALTERNATIVES: dict[str, Alternative] = {
    "initial-texcoord-q-zero": Alternative(queries=_texcoord_q_zero_queries),
    "diffuse-alpha-one": Alternative(scenes=_diffuse_alpha_one),
    "polygon-mode-extension": Alternative(errors=_polygon_mode_errors, queries=_polygon_mode_queries),
    "ambient-and-diffuse-query-accepted": Alternative(errors=_ambient_and_diffuse_errors,
                                                      queries=_ambient_and_diffuse_queries),
    "constant-blend-factor-accepted": Alternative(errors=_constant_blend_errors, queries=_constant_blend_queries),
    "alpha-ref-unclamped": Alternative(queries=_alpha_ref_queries),
    "one-sided-lighting": Alternative(scenes=_one_sided),
    "unclamped-vertex-colours": Alternative(scenes=_unclamped_vertex_colours, api="gl",
                                            pixel_scale=unclamped_scale),
    "free-w-vertices": Alternative(scenes=_free_w_vertices),
    "free-specular": Alternative(scenes=_free_specular),
    "kept-material": Alternative(scenes=_kept_material),
    "free-back-green-blue": Alternative(scenes=_free_back_green_blue),
    "free-material-in-primitive": Alternative(scenes=_free_material_in_primitive),
    "scalar-form-accepted": Alternative(scenes=_free_after_scalar_form, errors=_scalar_form_errors,
                                        queries=_scalar_form_queries),
    "blend-saturate-accepted": Alternative(errors=_blend_saturate_errors, queries=_blend_saturate_queries),
    "pop-kept": Alternative(scenes=_pop_kept),
    "shifted-points": Alternative(scenes=_shifted_points),
    "whole-point-sizes": Alternative(scenes=_whole_point_sizes),
    "client-array-cap-accepted": Alternative(scenes=_client_array_cap_scenes, errors=_client_array_cap_errors),
    "snorm-normal-array": Alternative(scenes=_snorm_normal_scenes),
}
