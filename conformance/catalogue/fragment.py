"""The "fragment" family: per-fragment state the model holds but does not apply (GL 1.5 §4.1,
§3.5.5; ``glfixed_ref/fragment.py``), and state that changes none of a lit draw's pixels.

Each case sets one piece of it (the scissor box, colour mask, blend function, alpha test, logic
op, polygon offset), with its enable where it has one, and queries it back; the scene is lit, so
the vertex layer judges the lighting while the pixel layer is skipped wherever the state is in
effect.  Texture coordinates with texturing off (§2.7, §3.8.15), GL_AUTO_NORMAL without
evaluators (§5.1) and glPolygonMode's GL_FILL (§3.5.4) change no pixel: those cases have their
pixels judged too.  The invalid calls check the errors of each setter, and the attribute groups
that save this state (colour buffer, scissor, polygon, current, eval) are pushed and popped over it.
"""

from __future__ import annotations

from glfixed_ref import enums

from ..scene import Case
from .compose import case
from .geometry import Call, draw, mesh

CONTEXT: list[Call] = [
    ["glEnable", "GL_LIGHT0"],
    ["glLightfv", "GL_LIGHT0", "GL_POSITION", [0.3, 0.4, 1.0, 0.0]],
    ["glMaterialfv", "GL_FRONT", "GL_DIFFUSE", [0.7, 0.6, 0.3, 1.0]],
]

QUERIES: list[Call] = [
    ["glGetIntegerv", "GL_SCISSOR_BOX"],
    ["glGetBooleanv", "GL_COLOR_WRITEMASK"],
    ["glGetIntegerv", "GL_BLEND_SRC"],
    ["glGetIntegerv", "GL_BLEND_DST"],
    ["glGetIntegerv", "GL_ALPHA_TEST_FUNC"],
    ["glGetFloatv", "GL_ALPHA_TEST_REF"],
    ["glGetIntegerv", "GL_LOGIC_OP_MODE"],
    ["glGetFloatv", "GL_POLYGON_OFFSET_FACTOR"],
    ["glGetFloatv", "GL_POLYGON_OFFSET_UNITS"],
    ["glGetBooleanv", "GL_BLEND"],
    ["glGetBooleanv", "GL_SCISSOR_TEST"],
    ["glGetFloatv", "GL_CURRENT_TEXTURE_COORDS"],
    ["glGetBooleanv", "GL_AUTO_NORMAL"],
    ["glGetIntegerv", "GL_POLYGON_MODE"],
]

#: (name, calls, what the case shows).  The polygon offset's enable is left off: llvmpipe adds
#: the offset to feedback z (a known deviation), and the state is what the case is about.
SETTINGS: tuple[tuple[str, list[Call], str], ...] = (
    ("scissor", [["glEnable", "GL_SCISSOR_TEST"], ["glScissor", 3, 4, 20, 18]], "the scissor box"),
    ("color-mask", [["glColorMask", 1, 0, 1, 1]], "a colour mask writing red, blue and alpha"),
    ("blend", [["glEnable", "GL_BLEND"], ["glBlendFunc", "GL_SRC_ALPHA", "GL_ONE_MINUS_SRC_ALPHA"]],
     "the blend factors"),
    ("blend-constant", [["glBlendFunc", "GL_ONE_MINUS_CONSTANT_COLOR", "GL_CONSTANT_ALPHA"]],
     "constant-colour factors (GL 1.4), blending off"),
    ("alpha-test", [["glEnable", "GL_ALPHA_TEST"], ["glAlphaFunc", "GL_GEQUAL", 0.375]], "the alpha test"),
    ("alpha-ref-clamped", [["glAlphaFunc", "GL_LESS", 1.5]], "the reference clamped to 1 (§4.1.4)"),
    ("logic-op", [["glEnable", "GL_COLOR_LOGIC_OP"], ["glLogicOp", "GL_XOR"]], "the logic op"),
    ("polygon-offset", [["glPolygonOffset", 1.5, -2.0]], "the offset factor and units"),
    ("tex-coord", [["glTexCoord3i", 2, -3, 5]], "the current texture coordinates, (2, -3, 5, 1) (§2.7)"),
    ("auto-normal", [["glEnable", "GL_AUTO_NORMAL"]], "GL_AUTO_NORMAL, which only evaluators read (§5.1)"),
    ("polygon-mode-fill", [["glPolygonMode", "GL_FRONT", "GL_POINT"], ["glPolygonMode", "GL_FRONT_AND_BACK", "GL_FILL"]],
     "glPolygonMode of both faces back to GL_FILL after the front's GL_POINT (§3.5.4)"),
)

#: (name, call, the error): each setter's invalid values.
INVALID: tuple[tuple[str, Call, str], ...] = (
    ("scissor-negative-width", ["glScissor", 0, 0, -1, 4], "GL_INVALID_VALUE"),
    ("blend-bad-source", ["glBlendFunc", "GL_LESS", "GL_ONE"], "GL_INVALID_ENUM"),
    ("blend-bad-destination", ["glBlendFunc", "GL_ONE", "GL_EQUAL"], "GL_INVALID_ENUM"),
    ("alpha-bad-func", ["glAlphaFunc", "GL_ONE", 0.5], "GL_INVALID_ENUM"),
    ("logic-bad-op", ["glLogicOp", "GL_ONE"], "GL_INVALID_ENUM"),
    ("polygon-mode-bad-face", ["glPolygonMode", "GL_LEFT", "GL_LINE"], "GL_INVALID_ENUM"),
    ("polygon-mode-bad-mode", ["glPolygonMode", "GL_FRONT_AND_BACK", "GL_TRIANGLES"], "GL_INVALID_ENUM"),
)


def _case(name: str, setup: list[Call], description: str, drawn: list[Call] | None = None) -> Case:
    return case("fragment", f"{name}-smooth", setup=[*CONTEXT, *setup], queries=QUERIES,
                draw=drawn or draw(mesh("triangles")), description=description)


def _with_tex_coords(calls: list[Call]) -> list[Call]:
    """``calls`` with a glTexCoord2f of each vertex's x and y before its glVertex."""
    return [c for call in calls
            for c in ([["glTexCoord2f", *call[1:3]], call] if call[0].startswith("glVertex") else [call])]


def cases() -> list[Case]:
    """The per-fragment family."""
    settings = [_case(name, calls, f"Sets {shows}; the queries read it back, the lit vertices are "
                                   "judged, the pixels only where the state is not in effect.")
                for name, calls, shows in SETTINGS]
    per_vertex = [_case("tex-coord-per-vertex", [], "A glTexCoord2f before every vertex: with texturing off, "
                        "the lit vertices and the pixels are those of the draw without them (§3.8.15).",
                        _with_tex_coords(draw(mesh("triangles"))))]
    invalid = [_case(name, [call], f"{call[0]} with an invalid value: {error}, and the state stays the default.")
               for name, call, error in INVALID]
    changed = [call for _, calls, _ in SETTINGS for call in calls]
    groups = enums.GL_COLOR_BUFFER_BIT | enums.GL_SCISSOR_BIT | enums.GL_POLYGON_BIT | enums.GL_CURRENT_BIT \
        | enums.GL_EVAL_BIT
    pushed = [_case("push-pop", [["glPushAttrib", groups], *changed, ["glPolygonMode", "GL_BACK", "GL_LINE"],
                                 ["glPopAttrib"]],
                    "All of it changed inside glPushAttrib of the colour-buffer, scissor, polygon, current and "
                    "eval groups: the pop brings back every default (§6.1.14).")]
    return [*settings, *per_vertex, *invalid, *pushed]
