"""The "lists" family: display lists (GL 1.5 §5.4) holding the materials and geometry of a scene.

Materials compiled into lists and called between draws; one list of geometry drawn under
several modelviews (through every drawer: inside a list, the client-state calls execute at once
and the array draw is compiled with the arrays as they are then); GL_COMPILE_AND_EXECUTE; lists
calling lists, up to GL_MAX_LIST_NESTING and past it; glCallLists with a base and each offset
type; deleted lists; array draws compiled, then the arrays replaced; the list commands' errors
and the errors of compiled commands, which come when the list executes; the list state's
queries and GL_LIST_BIT.  Lists are named by literal ids: glGenLists gives 1, 2, ... in a
fresh context, and glNewList takes any name but 0.
"""

from __future__ import annotations

from ..scene import Case
from .attrib import CONTEXT
from .compose import SHADINGS, case, variant
from .geometry import Call, Mesh, draw, mesh

#: Materials the lists set, as the calls that set them.
MATERIALS: tuple[list[Call], ...] = (
    [["glMaterialfv", "GL_FRONT", "GL_DIFFUSE", [0.9, 0.3, 0.2, 1.0]],
     ["glMaterialfv", "GL_FRONT", "GL_AMBIENT", [0.3, 0.1, 0.1, 1.0]]],
    [["glMaterialfv", "GL_FRONT_AND_BACK", "GL_DIFFUSE", [0.2, 0.5, 0.9, 1.0]],
     ["glMaterialfv", "GL_FRONT", "GL_SPECULAR", [0.9, 0.9, 0.9, 1.0]],
     ["glMaterialf", "GL_FRONT", "GL_SHININESS", 40.0]],
    [["glMaterialfv", "GL_FRONT", "GL_DIFFUSE", [0.3, 0.8, 0.3, 1.0]],
     ["glMaterialfv", "GL_FRONT", "GL_EMISSION", [0.1, 0.0, 0.2, 1.0]]],
)

MATERIAL_QUERIES: list[Call] = [
    ["glGetMaterialfv", "GL_FRONT", "GL_DIFFUSE"],
    ["glGetMaterialfv", "GL_FRONT", "GL_SPECULAR"],
    ["glGetMaterialfv", "GL_FRONT", "GL_SHININESS"],
]

LIST_QUERIES: list[Call] = [
    ["glGetIntegerv", "GL_LIST_INDEX"],
    ["glGetIntegerv", "GL_LIST_MODE"],
    ["glGetIntegerv", "GL_LIST_BASE"],
    ["glGetIntegerv", "GL_MAX_LIST_NESTING"],
]

#: Where the two copies of a half-size mesh go: the left and the right half of the window.
HALVES = (-0.45, 0.45)


def compiled(name: int, calls: list[Call], mode: str = "GL_COMPILE") -> list[Call]:
    """glNewList(name, mode), ``calls``, glEndList."""
    return [["glNewList", name, mode], *calls, ["glEndList"]]


def moved(x: float, calls: list[Call]) -> list[Call]:
    """``calls`` under the modelview translated by x, restored after."""
    return [["glPushMatrix"], ["glTranslatef", x, 0.0, 0.0], *calls, ["glPopMatrix"]]


def small(primitive: str, scale: float = 0.45) -> Mesh:
    """``primitive``'s mesh shrunk about the origin, to be placed by the modelview."""
    return mesh(primitive).placed(scale=(scale, scale, 1.0))


def _material_cases() -> list[Case]:
    """Two materials compiled into lists 1 and 2, each called before one half's geometry; list
    2 is also called at the end of the setup, so the queries read its material."""
    cases = []
    for n, shading in enumerate(SHADINGS * 2):
        v = variant(n, shading)
        geometry = draw(small(v.primitive), v.drawer)
        first, second = MATERIALS[n % 3], MATERIALS[(n + 1) % 3]
        cases.append(case(
            "lists", f"material-{n}-{shading}", shading=shading, projection=v.projection,
            setup=[*CONTEXT, *compiled(1, first), *compiled(2, second), ["glCallList", 2]],
            queries=MATERIAL_QUERIES,
            draw=[["glCallList", 1], *moved(HALVES[0], geometry), ["glCallList", 2], *moved(HALVES[1], geometry)],
            description="Materials compiled into two lists (GL_COMPILE: not set then), each called "
                        "before one half's geometry; the queries read list 2's, called last in the setup."))
    return cases


def _geometry_cases() -> list[Case]:
    """One list of geometry, through each drawer, drawn under two modelviews (one rotated)."""
    cases = []
    for n, drawer in enumerate(("immediate", "arrays", "elements")):
        for shading in SHADINGS:
            v = variant(n, shading)
            cases.append(case(
                "lists", f"geometry-twice-{drawer}-{shading}", shading=shading, projection=v.projection,
                setup=[*CONTEXT, *compiled(1, draw(small(v.primitive), drawer))],
                queries=[["glIsList", 1], ["glIsEnabled", "GL_VERTEX_ARRAY"]],
                draw=[*moved(HALVES[0], [["glCallList", 1]]),
                      *moved(HALVES[1], [["glRotatef", 30.0, 0.0, 0.0, 1.0], ["glCallList", 1]])],
                description=f"The geometry ({drawer}) compiled once into list 1, called under the "
                            "modelview moved left, then moved right and rotated: lit under each."))
    return cases


def _compile_and_execute_cases() -> list[Case]:
    """GL_COMPILE_AND_EXECUTE draws as it compiles; the list draws again elsewhere."""
    return [case(
        "lists", f"compile-and-execute-{shading}", shading=shading, projection=v.projection,
        setup=CONTEXT,
        draw=moved(HALVES[0], compiled(1, [*MATERIALS[1], *draw(small(v.primitive), v.drawer)],
                                       "GL_COMPILE_AND_EXECUTE"))
        + [["glMaterialfv", "GL_FRONT", "GL_DIFFUSE", [0.1, 0.1, 0.1, 1.0]], *moved(HALVES[1], [["glCallList", 1]])],
        description="A material and geometry compiled with GL_COMPILE_AND_EXECUTE: drawn on the "
                    "left as compiled; the list called on the right sets its material again.")
        for shading, v in ((s, variant(4 + i, s)) for i, s in enumerate(SHADINGS))]


def _nested_cases() -> list[Case]:
    """Lists calling lists: list 2 holds the geometry, lists 1 and 3 a material and a call of 2."""
    cases = []
    for shading in SHADINGS:
        v = variant(6, shading)
        setup = [*CONTEXT, *compiled(2, draw(small(v.primitive), v.drawer)),
                 *compiled(1, [*MATERIALS[0], ["glCallList", 2]]),
                 *compiled(3, [*MATERIALS[2], ["glTranslatef", 0.9, 0.0, 0.0], ["glCallList", 2]]),
                 *compiled(4, [["glCallList", 1], ["glCallList", 3]])]
        cases.append(case(
            "lists", f"nested-{shading}", shading=shading, projection=v.projection, setup=setup,
            queries=[["glGetFloatv", "GL_MODELVIEW_MATRIX"]],
            draw=moved(HALVES[0], [["glCallList", 4]]),
            description="List 4 calls lists 1 and 3, each setting a material and calling list 2's "
                        "geometry (3 after a translation): three levels of nesting."))
    return cases


def _chain(depth: int) -> list[Call]:
    """Lists 1 ... depth, each calling the next; the last translates x by 0.5."""
    return [call for n in range(1, depth + 1)
            for call in compiled(n, [["glCallList", n + 1]] if n < depth else [["glTranslatef", 0.5, 0.0, 0.0]])]


def _nesting_cases() -> list[Case]:
    """GL_MAX_LIST_NESTING (64): a chain of 64 lists executes its last; a chain of 65 does not;
    a list that calls itself runs 64 times."""
    geometry = draw(small("triangles"), "immediate")
    chains = [case(
        "lists", f"nesting-{depth}-smooth", setup=[*CONTEXT, *_chain(depth), ["glCallList", 1]],
        queries=[["glGetFloatv", "GL_MODELVIEW_MATRIX"], LIST_QUERIES[3]], draw=geometry,
        description=f"Lists 1 to {depth}, each calling the next, the last translating: "
                    + ("64 levels, the translation executes." if depth == 64 else
                       "65 levels, past GL_MAX_LIST_NESTING: the deepest call is ignored."))
        for depth in (64, 65)]
    recursive = case(
        "lists", "calls-itself-flat", shading="flat",
        setup=[*CONTEXT, *compiled(1, [["glTranslatef", 0.01, 0.0, 0.0], ["glCallList", 1]]), ["glCallList", 1]],
        queries=[["glGetFloatv", "GL_MODELVIEW_MATRIX"]], draw=geometry,
        description="A list that translates then calls itself: it runs 64 times, nesting as deep as "
                    "GL_MAX_LIST_NESTING, then the call is ignored (x moves 0.64).")
    return [*chains, recursive]


#: glCallLists cases: (name, base, type, offsets); lists 10, 11, 12 are drawn, name 17 is no list.
CALL_LISTS: tuple[tuple[str, int, str, list[int]], ...] = (
    ("unsigned-byte", 10, "GL_UNSIGNED_BYTE", [0, 7, 1, 2]),
    ("unsigned-short", 9, "GL_UNSIGNED_SHORT", [1, 8, 2, 3]),
    ("unsigned-int", 0, "GL_UNSIGNED_INT", [10, 17, 11, 12]),
    ("int-negative", 12, "GL_INT", [-2, 5, -1, 0]),
    ("2-bytes", 10, "GL_2_BYTES", [0, 0, 0, 7, 0, 1, 0, 2]),
)


def _call_lists_cases() -> list[Case]:
    """glListBase then glCallLists: three lists, each a material and a third of the window's
    geometry, called by base + offset; an offset naming no list is skipped."""
    cases = []
    for n, (name, base, gl_type, offsets) in enumerate(CALL_LISTS):
        shading = SHADINGS[n % 2]
        v = variant(n, shading)
        # Primitives of few vertices (the four offsets may make four lists' worth of them); a
        # smooth case draws a split-free one (compose.SPLIT_FREE).
        primitive = ("polygons", "strips", "quad-strips", "fans", "polygons")[n]
        geometry = draw(small(primitive, 0.3), v.drawer)
        lists = [call for k, x in enumerate((-0.6, 0.0, 0.6))
                 for call in compiled(10 + k, [*MATERIALS[k], *moved(x, geometry)])]
        cases.append(case(
            "lists", f"call-lists-{name}-{shading}", shading=shading, projection=v.projection,
            setup=[*CONTEXT, *lists, ["glListBase", base]], queries=[LIST_QUERIES[2]],
            draw=[["glCallLists", 4, gl_type, offsets]],
            description=f"glListBase({base}), glCallLists(4, {gl_type}, {offsets}): lists 10, 11, 12 "
                        "in order, each its own material and third of the window; name 17 is no list."))
    return cases


def _deleted_cases() -> list[Case]:
    """glDeleteLists, then calls of the deleted lists: nothing happens, without an error."""
    return [case(
        "lists", f"deleted-{shading}", shading=shading, projection=v.projection,
        setup=[*CONTEXT, *compiled(1, moved(HALVES[0], draw(small(v.primitive), v.drawer))),
               *compiled(2, [*MATERIALS[1], *moved(HALVES[1], draw(small(v.primitive), v.drawer))]),
               *compiled(3, MATERIALS[2]), ["glDeleteLists", 2, 2]],
        queries=[["glIsList", 1], ["glIsList", 2], ["glIsList", 3], *MATERIAL_QUERIES],
        draw=[["glCallList", 3], ["glCallList", 1], ["glCallList", 2]],
        description="Lists 2 and 3 deleted (glDeleteLists(2, 2)); calling them does nothing: "
                    "only list 1's left half is drawn, in the material before them.")
        for shading, v in ((s, variant(2 + i, s)) for i, s in enumerate(SHADINGS))]


def _arrays_changed_cases() -> list[Case]:
    """Array draws compiled into a list, then the arrays replaced and disabled: the list draws
    the vertices it was compiled with (§5.4: vertex arrays are dereferenced when compiled)."""
    cases = []
    for drawer in ("arrays", "elements"):
        for shading in SHADINGS:
            v = variant(3, shading)
            left = small(v.primitive).placed(offset=(HALVES[0], 0.0, 0.0))
            right = small(v.primitive).placed(offset=(HALVES[1], 0.0, 0.0))
            replaced = [call for call in draw(right, drawer) if call[0] in ("glVertexPointer", "glNormalPointer")]
            cases.append(case(
                "lists", f"arrays-changed-{drawer}-{shading}", shading=shading, projection=v.projection,
                setup=[*CONTEXT, *compiled(1, [call for call in draw(left, drawer) if call[0] != "glDisableClientState"]),
                       *replaced],
                queries=[["glIsEnabled", "GL_VERTEX_ARRAY"], ["glIsEnabled", "GL_NORMAL_ARRAY"]],
                draw=[["glCallList", 1], ["glDisableClientState", "GL_VERTEX_ARRAY"], ["glCallList", 1]],
                description=f"gl{'DrawArrays' if drawer == 'arrays' else 'DrawElements'} compiled on the "
                            "left half's arrays; new pointers to the right half's, then the arrays "
                            "disabled: each call of the list draws the left half."))
    return cases


def _error_cases() -> list[Case]:
    """Each error of the list commands, and of compiled commands when their list executes."""
    geometry = draw(small("triangles"), "immediate")
    bad_light: Call = ["glLightf", "GL_LIGHT0", "GL_SPOT_CUTOFF", 91.0]
    cutoff: Call = ["glGetLightfv", "GL_LIGHT0", "GL_SPOT_CUTOFF"]
    errors: tuple[tuple[str, list[Call], list[Call], list[Call], str], ...] = (
        ("new-list-zero", [["glNewList", 0, "GL_COMPILE"], *MATERIALS[1], ["glEndList"]],
         [*MATERIAL_QUERIES, LIST_QUERIES[0]], geometry,
         "glNewList(0, ..): GL_INVALID_VALUE, no list is begun, so the material is set at once "
         "and glEndList is GL_INVALID_OPERATION."),
        ("new-list-bad-mode", [["glNewList", 1, "GL_RENDER"], *MATERIALS[1], ["glEndList"]],
         [["glIsList", 1], *MATERIAL_QUERIES], geometry,
         "glNewList(1, GL_RENDER): GL_INVALID_ENUM, no list; the material is set at once."),
        ("new-list-inside-list", [["glNewList", 1, "GL_COMPILE"], ["glNewList", 2, "GL_COMPILE"],
                                  *MATERIALS[1], ["glEndList"], ["glEndList"]],
         [["glIsList", 1], ["glIsList", 2], *MATERIAL_QUERIES], [["glCallList", 1], *geometry],
         "glNewList while list 1 is being defined: GL_INVALID_OPERATION; list 1 takes the material, "
         "the first glEndList ends it, the second is GL_INVALID_OPERATION."),
        ("gen-lists-negative", [["glGenLists", -1], ["glGenLists", 2]],
         [["glIsList", 1], ["glIsList", 2], ["glIsList", 3]], geometry,
         "glGenLists(-1): GL_INVALID_VALUE, nothing reserved; glGenLists(2) then reserves 1 and 2."),
        ("delete-lists-negative", [*compiled(1, MATERIALS[1]), ["glDeleteLists", 1, -1]],
         [["glIsList", 1]], [["glCallList", 1], *geometry],
         "glDeleteLists(1, -1): GL_INVALID_VALUE, list 1 stays and is called."),
        ("call-lists-negative", [*compiled(1, MATERIALS[1]), ["glCallLists", -1, "GL_UNSIGNED_BYTE", [1]]],
         MATERIAL_QUERIES, geometry, "glCallLists(-1, ..): GL_INVALID_VALUE, nothing is called."),
        ("call-lists-bad-type", [*compiled(1, MATERIALS[1]), ["glCallLists", 1, "GL_DOUBLE", [1.0]]],
         MATERIAL_QUERIES, geometry, "glCallLists(1, GL_DOUBLE, ..): GL_INVALID_ENUM, nothing is called."),
        ("compiled-error-deferred", compiled(1, [bad_light, *MATERIALS[1]]), [cutoff, *MATERIAL_QUERIES],
         [["glCallList", 1], *geometry, ["glCallList", 1]],
         "A bad glLightf compiled with GL_COMPILE: no error then; each glCallList gives "
         "GL_INVALID_VALUE, the cutoff stays, and the list's material is set."),
        ("compile-and-execute-error", compiled(1, [bad_light, *MATERIALS[1]], "GL_COMPILE_AND_EXECUTE"),
         [cutoff, *MATERIAL_QUERIES], [["glCallList", 1], *geometry],
         "A bad glLightf under GL_COMPILE_AND_EXECUTE: GL_INVALID_VALUE at once, and again when "
         "the list is called."),
        ("list-commands-inside-begin-end",
         [*compiled(1, MATERIALS[1])], [["glIsList", 1], ["glIsList", 2], *LIST_QUERIES],
         [*geometry[:2], ["glNewList", 2, "GL_COMPILE"], ["glListBase", 5], ["glGenLists", 1],
          ["glDeleteLists", 1, 1], ["glEndList"], *geometry[2:]],
         "glNewList, glListBase, glGenLists, glDeleteLists and glEndList between glBegin and glEnd: "
         "GL_INVALID_OPERATION (at glEnd), nothing changes."),
        ("call-list-inside-begin-end",
         [*compiled(1, MATERIALS[1]), *compiled(2, [["glLightf", "GL_LIGHT0", "GL_SPOT_EXPONENT", 3.0]])],
         [["glGetLightfv", "GL_LIGHT0", "GL_SPOT_EXPONENT"]],
         [*geometry[:4], ["glCallList", 1], *geometry[4:-1], ["glCallList", 2], geometry[-1]],
         "glCallList between glBegin and glEnd (§2.6.3 allows it): list 1's material applies to "
         "the vertices after it; list 2's glLightf is GL_INVALID_OPERATION there."),
    )
    return [case("lists", f"{name}-smooth", setup=[*CONTEXT, *setup], queries=queries, draw=drawn,
                 description=description)
            for name, setup, queries, drawn, description in errors]


def _query_cases() -> list[Case]:
    """The list state: idle, while a list is being defined, and under GL_LIST_BIT."""
    geometry = draw(small("fans"), "immediate")
    base_lists = [*compiled(3, MATERIALS[0]), *compiled(9, MATERIALS[1])]
    return [
        case("lists", "queries-idle-smooth",
             setup=[*CONTEXT, ["glListBase", 4], ["glGenLists", 3], *compiled(2, MATERIALS[2])],
             queries=[*LIST_QUERIES, ["glIsList", 1], ["glIsList", 2], ["glIsList", 3], ["glIsList", 4]],
             draw=[["glCallList", 2], *geometry],
             description="GL_LIST_INDEX and GL_LIST_MODE 0 with no list being defined, GL_LIST_BASE as "
                         "glListBase set it, GL_MAX_LIST_NESTING; glGenLists(3) made lists 1 to 3."),
        case("lists", "queries-defining-smooth",
             setup=[*CONTEXT, ["glNewList", 5, "GL_COMPILE_AND_EXECUTE"], *MATERIALS[1]],
             queries=[*LIST_QUERIES, ["glIsList", 5], *MATERIAL_QUERIES],
             draw=[*geometry, ["glEndList"]],
             description="Queries while list 5 is being defined (GL_COMPILE_AND_EXECUTE): they execute "
                         "at once, GL_LIST_INDEX 5, GL_LIST_MODE GL_COMPILE_AND_EXECUTE; list 5 is no "
                         "list before glEndList."),
        case("lists", "list-bit-smooth",
             setup=[*CONTEXT, *base_lists, ["glListBase", 3], ["glPushAttrib", "GL_LIST_BIT"],
                    ["glListBase", 9], ["glPopAttrib"]],
             queries=[LIST_QUERIES[2]], draw=[["glCallLists", 1, "GL_UNSIGNED_BYTE", [0]], *geometry],
             description="glPushAttrib(GL_LIST_BIT) saves GL_LIST_BASE: popped back to 3, so "
                         "glCallLists of offset 0 calls list 3's material, not list 9's."),
    ]


def cases() -> list[Case]:
    """The display-list family."""
    return [*_material_cases(), *_geometry_cases(), *_compile_and_execute_cases(), *_nested_cases(),
            *_nesting_cases(), *_call_lists_cases(), *_deleted_cases(), *_arrays_changed_cases(),
            *_error_cases(), *_query_cases()]
