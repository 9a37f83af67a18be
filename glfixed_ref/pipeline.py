"""The vertex pipeline run at glEnd (or a glDrawArrays/glDrawElements) over a whole batch.

Order, as the spec gives it: transform to eye and clip coordinates (§2.11), light every vertex
once for the front and, with two-sided lighting, the back (§2.14.1; ``evaluate.py``), assemble
primitives (§2.6.1), choose each polygon's face from its window-space area (§2.14.1, §3.5.1),
flatshade (§2.14.7), clip (§2.12, §2.14.8), divide and map to the window (§2.11.1), then either
write feedback (§5.3) or rasterize (§3; ``raster/``).  All vertex maths is array-wide, and so
is the common path of the primitives: every triangle and quad of a draw that needs no clipping,
is convex and finite goes through facing, culling and flat shading by masks at once
(``Pipeline._batched``) to the rasterizer as one ``raster.Polygons``.  The rest (primitives that
cross a clip plane, nonconvex ones, lines, points, per-pixel shading, and feedback) go one by one
(``Pipeline._primitive``), in draw order with the batch (``_in_order``).

Feedback (§5.3) takes the same split: the primitives that need no clipping are written to the
buffer together from the vertices' arrays (``Pipeline._feedback_draw``), their records kept as
indices (``BatchRecords``); only the rest are made into vertex rows (``vertex_rows``).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from . import enums
from . import matrix as mx
from .assembly import Assembled, Primitives, are_convex, assemble, facings, is_convex, is_planar
from .clip import Widening, clip_line, clip_polygon, inside_volume
from .evaluate import REASON_UNDEFINED, Lit, MaterialArrays, light_vertices
from .plan import Plan, make_plan, plan_key
from .raster import (
    FACING,
    FLOAT32_ROUNDOFF,
    MAX_SPLIT_VERTICES,
    SPLIT,
    Lines,
    Points,
    Polygons,
    RasterPrimitive,
    fan_triangles,
    position_error,
)
from .raster.fragments import hash_rows
from .shading import ATTRIBUTES, PerPixel, material_columns, shade_fragments
from .state import GL_MAX_LIGHTS, MATERIAL_FIELDS, Material
from .tiers import engine as engine_of
from .tiers import numba_imports, tier_of

if TYPE_CHECKING:
    from .context import Context

#: Capabilities the model implements.
MODELLED_CAPS = frozenset({
    enums.GL_LIGHTING, enums.GL_COLOR_MATERIAL, enums.GL_NORMALIZE, enums.GL_RESCALE_NORMAL,
    enums.GL_CULL_FACE, enums.GL_DEPTH_TEST, enums.GL_DITHER,
    enums.GL_AUTO_NORMAL,       # evaluators' normals only (§5.1), and the model has no evaluators
    *range(enums.GL_LIGHT0, enums.GL_LIGHT0 + GL_MAX_LIGHTS),
})
#: Capabilities accepted so that real programs replay unchanged, but not rasterized: with one of
#: these on when drawing, the model no longer predicts pixels (``Context.unmodelled`` names it).
UNMODELLED_CAPS = frozenset({
    enums.GL_ALPHA_TEST, enums.GL_BLEND, enums.GL_COLOR_LOGIC_OP, enums.GL_FOG,
    enums.GL_LINE_SMOOTH, enums.GL_LINE_STIPPLE, enums.GL_POINT_SMOOTH, enums.GL_POLYGON_SMOOTH,
    enums.GL_POLYGON_STIPPLE, enums.GL_POLYGON_OFFSET_FILL, enums.GL_POLYGON_OFFSET_LINE,
    enums.GL_POLYGON_OFFSET_POINT, enums.GL_SCISSOR_TEST, enums.GL_STENCIL_TEST,
    enums.GL_TEXTURE_1D, enums.GL_TEXTURE_2D, enums.GL_INDEX_LOGIC_OP,
    enums.GL_MULTISAMPLE, enums.GL_SAMPLE_ALPHA_TO_COVERAGE, enums.GL_SAMPLE_COVERAGE,
    *range(enums.GL_CLIP_PLANE0, enums.GL_CLIP_PLANE0 + 6),
})
#: Every capability glEnable accepts (and glIsEnabled and glGet* answer).
CAPS = MODELLED_CAPS | UNMODELLED_CAPS

# Column layout of the per-vertex attribute rows that clipping interpolates.
CLIP = slice(0, 4)
# Then for each face (front, back) a block of FACE_COLUMNS: its primary and secondary colours and
# their bounds, 4 columns each, at these places in the block.
PRIMARY, SECONDARY = slice(0, 4), slice(4, 8)
PRIMARY_LO, PRIMARY_HI = slice(8, 12), slice(12, 16)
SECONDARY_LO, SECONDARY_HI = slice(16, 20), slice(20, 24)
#: Each colour's (lo, hi) columns in a face's block.
BOUNDS = ((PRIMARY_LO, PRIMARY_HI), (SECONDARY_LO, SECONDARY_HI))
FACE_COLUMNS = 24
#: Where the front's and the back's blocks start in a vertex row, and both blocks together.
FRONT, BACK = 4, 4 + FACE_COLUMNS
FACES = slice(FRONT, BACK + FACE_COLUMNS)
# Under per-pixel shading, then the eye position and normal, and each face's material
# (shading.ATTRIBUTES - 6 columns each), which clipping interpolates like the colours.
PER_PIXEL = FACES.stop
GEOMETRY = slice(PER_PIXEL, PER_PIXEL + 6)
MATERIAL_COLUMNS = ATTRIBUTES - 6
# Last, the rounding error of each clip coordinate (``clip_errors``), which clipping
# interpolates with the rest.
CLIP_ERROR = slice(-4, None)
#: Roundings of a float32 vertex transform, in u times the magnitude of its terms: the
#: composite matrix P M (a product of 4 terms per entry), then its product with the vertex.
CLIP_ROUNDINGS = 8
#: ``Context.shading``'s values.
SHADINGS = ("gouraud", "phong")


#: A vertex's colour or normal is a current value an array draw left unspecified (``Context.unspecified``).
UNSPECIFIED_COLOR = 1
UNSPECIFIED_NORMAL = 2


@dataclass
class Vertices:
    """A batch's vertices as arrays: positions (N, 4) object coordinates; normals (N, 3);
    colors (N, 4) the current colour; front, back: each face's material at each vertex;
    unspecified (N,) int64, each vertex's UNSPECIFIED_* bits.  Read, never written: a value
    the same at every vertex may be a broadcast view (``numpy.broadcast_to``)."""

    positions: np.ndarray
    normals: np.ndarray
    colors: np.ndarray
    front: MaterialArrays
    back: MaterialArrays
    unspecified: np.ndarray

    def take(self, rows: np.ndarray) -> Vertices:
        """The vertices ``rows`` (an index array), in that order."""
        return Vertices(self.positions[rows], self.normals[rows], self.colors[rows], self.front.take(rows),
                        self.back.take(rows), self.unspecified[rows])


@dataclass
class Transformed:
    """A batch's vertices through the vertex stage's products (§2.10, §2.11.3): eye (N, 4) and
    clip (N, 4) coordinates, float64; normals (N, 3) the eye normals, None with lighting off."""

    eye: np.ndarray
    clip: np.ndarray
    normals: np.ndarray | None


@dataclass
class Batch:
    """The vertices of one glBegin/glEnd (``add``, one at a time) or of one array draw
    (``extend``, all at once), as they arrived; ``vertices()`` gives them as arrays.

    materials: the (front, back) Material objects current at each vertex added one at a time.
    shared: for an array draw whose elements repeat (glDrawElements), its distinct elements'
    vertices are the block, and ``shared`` (N,) gives each vertex's row of it; None: a row a vertex.
    """

    mode: int
    elements: bool = False      # drawn by glDrawElements (llvmpipe splits its quads differently)
    positions: list[np.ndarray] = field(default_factory=list)
    normals: list[np.ndarray] = field(default_factory=list)
    colors: list[np.ndarray] = field(default_factory=list)
    materials: list[tuple[Material, Material]] = field(default_factory=list)
    unspecified: list[int] = field(default_factory=list)
    block: Vertices | None = None
    shared: np.ndarray | None = None

    def add(self, position: np.ndarray, normal: np.ndarray, color: np.ndarray,
            materials: Sequence[Material], unspecified: int = 0) -> None:
        """One vertex of a glBegin/glEnd: position (4,) object coordinates, normal (3,) and colour
        (4,) float64, kept by reference (the caller replaces them, never changes them in place)."""
        self.unspecified.append(unspecified)
        self.positions.append(position)
        self.normals.append(normal)
        self.colors.append(color)
        self.materials.append((materials[0], materials[1]))

    def extend(self, vertices: Vertices, shared: np.ndarray | None = None) -> None:
        """An array draw's vertices, all at once (a batch holds one draw's, or ``add``'s):
        ``vertices``, or where ``shared`` (N,) is given, the vertex ``vertices[shared[i]]`` the i-th."""
        if self.positions or self.block is not None:
            raise ValueError("Batch.extend: the batch already holds vertices; an array draw makes a batch of its own")
        self.block, self.shared = vertices, shared

    def __len__(self) -> int:
        if self.block is None:
            return len(self.positions)
        return len(self.block.positions) if self.shared is None else len(self.shared)

    def vertices(self) -> Vertices:
        """The batch's vertices as arrays (N rows, one a vertex as it arrived)."""
        if self.block is not None:
            return self.block if self.shared is None else self.block.take(self.shared)
        return Vertices(np.array(self.positions, dtype=np.float64).reshape(-1, 4),
                        np.array(self.normals, dtype=np.float64).reshape(-1, 3),
                        np.array(self.colors, dtype=np.float64).reshape(-1, 4),
                        _material_arrays([m[0] for m in self.materials]),
                        _material_arrays([m[1] for m in self.materials]),
                        np.array(self.unspecified, dtype=np.int64))

    def distinct(self) -> tuple[Vertices, np.ndarray | None]:
        """The batch's distinct vertices, and each vertex's row of them (N,); None where every
        vertex is its own.  An array draw's elements are distinct as ``shared`` says (§2.8: an
        element drawn again is glArrayElement of the same index); a glBegin/glEnd's vertices are
        one where every input the vertex stage reads (position, normal, colour, both materials,
        the unspecified values) is bitwise the same, since transformation and lighting make the
        same of them."""
        if self.block is not None:
            return self.block, self.shared
        vertices = self.vertices()
        columns = np.hstack([vertices.positions, vertices.normals, vertices.colors,
                             *(_material_columns(m) for m in (vertices.front, vertices.back)),
                             vertices.unspecified[:, None].astype(np.float64)])
        _, first, rows = np.unique(hash_rows(columns), return_index=True, return_inverse=True)
        bits = columns.view(np.uint64)
        if len(first) == len(columns) or not np.array_equal(bits[first][rows.reshape(-1)], bits):
            return vertices, None                 # no repeats, or two rows' hashes collide
        return vertices.take(first), rows.reshape(-1)


@dataclass
class VertexRecord:
    """What the model knows of one emitted feedback vertex (for comparisons and reports).

    batch_vertex: the index of the source vertex in its batch, or None for a vertex that clipping
    made.  lo, hi: (4,) its colour's bounds.  reasons: evaluate.REASON_* flags.
    lit: the Lit record of its face (with terms when the context records them) and its row.
    unflat, unflat_lo, unflat_hi: (4,) its own (not flatshaded) colour and that colour's bounds.
    droppable: GL may leave the vertex out (its polygon's area is within rounding of 0: GL may
        find it zero, or facing the way it culls).
    opposite_lo, opposite_hi: (4,) the other face's colour bounds, for a vertex of a polygon lit
        two-sided (None otherwise); opposite_unflat_lo, opposite_unflat_hi: the bounds of its own
        (not flatshaded) colour of that face (None also for a vertex that clipping made).
    flat: its primitive was drawn under GL_FLAT (§2.14.7).
    """

    batch_vertex: int | None
    lo: np.ndarray
    hi: np.ndarray
    reasons: int
    lit: Lit | None = None
    row: int = 0
    unflat: np.ndarray | None = None
    unflat_lo: np.ndarray | None = None
    unflat_hi: np.ndarray | None = None
    droppable: bool = False
    opposite_lo: np.ndarray | None = None
    opposite_hi: np.ndarray | None = None
    opposite_unflat_lo: np.ndarray | None = None
    opposite_unflat_hi: np.ndarray | None = None
    flat: bool = False


@dataclass
class VertexRecords:
    """What the model knows of V emitted feedback vertices, as arrays: ``VertexRecord``'s fields,
    one row a vertex (``records`` makes the VertexRecord objects).

    batch_vertex: (V,) int64, -1 for a vertex that clipping made.  lo, hi: (V, 4).  reasons:
    (V,) int64.  use_back: (V,) bool, the face whose Lit (of ``lits``, front and back) lit it.
    unflat, unflat_lo, unflat_hi: (V, 4), rows of batch_vertex -1 unused.  droppable: (V,) bool.
    opposite: for vertices of polygons lit two-sided, (V, 4) each of opposite_lo, opposite_hi,
    opposite_unflat_lo, opposite_unflat_hi; None otherwise.  flat: drawn under GL_FLAT.
    """

    batch_vertex: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    reasons: np.ndarray
    use_back: np.ndarray
    lits: tuple[Lit, Lit | None]
    unflat: np.ndarray
    unflat_lo: np.ndarray
    unflat_hi: np.ndarray
    droppable: np.ndarray
    opposite: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None
    flat: bool

    def __len__(self) -> int:
        return len(self.batch_vertex)

    def records(self) -> list[VertexRecord]:
        """One VertexRecord a vertex, in order."""
        out = []
        for k, source in enumerate(self.batch_vertex.tolist()):
            known = source >= 0
            opposite = (None,) * 4 if self.opposite is None else tuple(
                None if not known and j >= 2 else values[k].copy() for j, values in enumerate(self.opposite))
            out.append(VertexRecord(
                source if known else None, self.lo[k].copy(), self.hi[k].copy(), int(self.reasons[k]),
                lit=self.lits[1] if self.use_back[k] else self.lits[0], row=max(source, 0),
                unflat=self.unflat[k].copy() if known else None,
                unflat_lo=self.unflat_lo[k].copy() if known else None,
                unflat_hi=self.unflat_hi[k].copy() if known else None,
                droppable=bool(self.droppable[k]), opposite_lo=opposite[0], opposite_hi=opposite[1],
                opposite_unflat_lo=opposite[2], opposite_unflat_hi=opposite[3], flat=self.flat))
        return out


@dataclass
class BatchRecords:
    """The VertexRecords of P primitives of n vertices each that feedback wrote together
    (``Pipeline._feedback_draw``): none clipped, undefined or droppable, so each vertex's record
    is its draw vertex's lit colours.  Kept as indices into the draw's Lits; ``arrays`` makes
    the VertexRecords when they are asked for (``Pipeline.feedback_records``).

    lits: the front's and back's Lit.  sources: (P, n) int64 each vertex's index in them;
    colour_sources: (P, n) the vertex whose colours it takes (the provoking one under GL_FLAT,
    §2.14.7).  use_back: (P,) bool the face each primitive takes.  two_sided: the records keep
    the other face's bounds.  flat: drawn under GL_FLAT.
    """

    lits: tuple[Lit, Lit | None]
    sources: np.ndarray
    colour_sources: np.ndarray
    use_back: np.ndarray
    two_sided: bool
    flat: bool

    def __len__(self) -> int:
        return self.sources.size

    def faces(self) -> np.ndarray:
        """(P, n) bool: each vertex takes the back's colours."""
        return np.broadcast_to(self.use_back[:, None], self.sources.shape)

    def colours(self, name: str, at: np.ndarray, back: np.ndarray) -> np.ndarray:
        """(P, n, 4) the Lit field ``name`` ("primary", "primary_lo" ...) at the vertices ``at``
        (P, n): the back's where ``back`` (P, n) bool, the front's elsewhere; in the Lit's dtype."""
        front, lit_back = self.lits
        values = gathered(getattr(front, name), at)
        if lit_back is not None and back.any():
            values = np.where(back[..., None], gathered(getattr(lit_back, name), at), values)
        return values

    def arrays(self) -> VertexRecords:
        """The VertexRecords of the P * n vertices, in order (float64 colours, as the rows of
        ``vertex_rows`` hold them)."""
        front, back = self.lits
        faces = self.faces()

        def of(name: str, at: np.ndarray, use_back: np.ndarray) -> np.ndarray:
            return self.colours(name, at, use_back).reshape(-1, 4).astype(np.float64)

        reasons = front.reasons[self.sources] if back is None else \
            np.where(faces, back.reasons[self.sources], front.reasons[self.sources])
        opposite = None
        if self.two_sided:
            opposite = (of("primary_lo", self.colour_sources, ~faces), of("primary_hi", self.colour_sources, ~faces),
                        of("primary_lo", self.sources, ~faces), of("primary_hi", self.sources, ~faces))
        return VertexRecords(
            self.sources.reshape(-1), of("primary_lo", self.colour_sources, faces),
            of("primary_hi", self.colour_sources, faces), reasons.reshape(-1).astype(np.int64), faces.reshape(-1),
            self.lits, of("primary", self.sources, faces), of("primary_lo", self.sources, faces),
            of("primary_hi", self.sources, faces), np.zeros(len(self), bool), opposite, self.flat)

    def records(self) -> list[VertexRecord]:
        """One VertexRecord a vertex, in order."""
        return self.arrays().records()


@dataclass(frozen=True)
class Facing:
    """A polygon's facing (§2.14.1) and culling (§3.5.1) as the model computes them.

    front: front-facing.  culled: culled so.  ambiguous: the signed area is within rounding of 0
    (``assembly.area_errors``), so an implementation may find it facing the other way;
    other_culled: culled that way.
    """

    front: bool
    culled: bool
    ambiguous: bool = False
    other_culled: bool = True


@dataclass
class _BatchFaces:
    """What ``Pipeline._batch_faces`` decided of a draw's P triangles or quads (n vertices each):
    done (P,): those it takes (the rest go one by one); of the D polygons it draws, in draw order
    (a primitive's prediction, then its other facing): drawn (D,) their primitive indices,
    corner (D, n) their vertex indices in the split's order, colour_from (D, n) the vertices
    whose colours each corner takes (the provoking one under GL_FLAT), use_back (D,) the back's
    colours, alternative (D,) the other facing (bound only), optional (D,) GL may leave it out;
    window (N, 3), moved (N,) every vertex's window coordinates and their error (px)."""

    done: np.ndarray
    drawn: np.ndarray
    corner: np.ndarray
    colour_from: np.ndarray
    use_back: np.ndarray
    alternative: np.ndarray
    optional: np.ndarray
    window: np.ndarray
    moved: np.ndarray

    def used(self, prims: Primitives, two_sided: bool) -> tuple[np.ndarray, np.ndarray]:
        """The vertices (N,) bool whose front, and whose back, colours the draw reads: those of
        the polygons drawn here, with the face each takes, and both faces of every vertex of a
        primitive left to ``_primitive``."""
        count = len(self.window)
        front, back = np.zeros(count, bool), np.zeros(count, bool)
        front[self.colour_from[~self.use_back]] = True
        back[self.colour_from[self.use_back]] = True
        rest = prims.indices[~self.done]
        front[rest] = True
        back[rest] = two_sided
        return front, back


def _scattered(part: Lit, rows: np.ndarray, count: int) -> Lit:
    """A Lit of ``count`` vertices holding ``part``'s at ``rows`` (its terms left out), NaN elsewhere."""
    def spread(values: np.ndarray) -> np.ndarray:
        out = np.full((count,) + values.shape[1:], np.nan if values.dtype.kind == "f" else 0, values.dtype)
        out[rows] = values
        return out
    return Lit(spread(part.primary), spread(part.secondary), spread(part.primary_lo), spread(part.primary_hi),
               spread(part.secondary_lo), spread(part.secondary_hi), spread(part.reasons))


def _material_arrays(materials: Sequence[Material]) -> MaterialArrays:
    """The materials (one a vertex) as MaterialArrays.  A glBegin/glEnd's vertices share the
    current Material until glMaterial replaces it (``Material.with_param`` makes a new one), so
    each distinct object is read once and its rows repeated."""
    ids = np.fromiter(map(id, materials), np.int64, len(materials))
    _, first, rows = np.unique(ids, return_index=True, return_inverse=True)
    if len(first) < len(materials):
        return _distinct_material_arrays([materials[i] for i in first]).take(rows.reshape(-1))
    return _distinct_material_arrays(materials)


def _material_columns(material: MaterialArrays) -> np.ndarray:
    """(N, 17) a face's material at each vertex: ambient, diffuse, specular, emission, shininess."""
    return np.hstack([material.ambient, material.diffuse, material.specular, material.emission,
                      material.shininess[:, None]])


def _distinct_material_arrays(materials: Sequence[Material]) -> MaterialArrays:
    return MaterialArrays(
        ambient=np.array([m.ambient for m in materials]).reshape(-1, 4),
        diffuse=np.array([m.diffuse for m in materials]).reshape(-1, 4),
        specular=np.array([m.specular for m in materials]).reshape(-1, 4),
        emission=np.array([m.emission for m in materials]).reshape(-1, 4),
        shininess=np.array([m.shininess for m in materials], dtype=np.float64),
    )


def material_rows(material: Material, count: int, colors: np.ndarray | None, mode: int) -> MaterialArrays:
    """``material`` at ``count`` vertices, the parameters that colour material mode ``mode``
    tracks taken from ``colors`` (count, 4) at each vertex (§2.14.3), or none where None; the
    others, shininess included, broadcast views of the material's values."""
    rows = {name: np.broadcast_to(getattr(material, name), (count, 4))
            for name in ("ambient", "diffuse", "specular", "emission")}
    if colors is not None:
        rows.update({name: colors for name in MATERIAL_FIELDS[mode]})
    return MaterialArrays(**rows, shininess=np.broadcast_to(np.float64(material.shininess), (count,)))


def _widened_to_range(attrs: np.ndarray, original: np.ndarray) -> np.ndarray:
    """A clipped quad or polygon's rows (m, k) whose colours (both faces) may be any colour of the
    original's rows (n, k): each colour clamped into the original's range, each bound the whole
    range.  What GL splitting before clipping may give at a clipped vertex (§2.12, §2.14.8)."""
    attrs = attrs.copy()
    for face in (FRONT, BACK):
        for columns in (PRIMARY, SECONDARY, PRIMARY_LO, PRIMARY_HI, SECONDARY_LO, SECONDARY_HI):
            block = _in_face(columns, face)
            attrs[:, block] = np.clip(attrs[:, block], original[:, block].min(axis=0), original[:, block].max(axis=0))
        for lo, hi in BOUNDS:
            lo, hi = _in_face(lo, face), _in_face(hi, face)
            attrs[:, lo] = original[:, lo].min(axis=0)
            attrs[:, hi] = original[:, hi].max(axis=0)
    return attrs


def _in_face(columns: slice, face: int) -> slice:
    """Columns of a face's block (PRIMARY ...) as columns of a vertex row, the block at ``face``."""
    return slice(face + columns.start, face + columns.stop)


def clip_errors(positions: np.ndarray, modelview: np.ndarray, projection: np.ndarray) -> np.ndarray:
    """How far (clip units) a float32 implementation's clip coordinates (§2.10) may sit from the
    model's float64 ones: CLIP_ROUNDINGS u times the magnitude of the terms, ``|P| |M| |v|``.
    A large translation undone by another (an object far from the origin, seen from near it)
    cancels in the sum but not in its error.  positions: (N, 4) object coordinates; returns
    (N, 4), >= 0."""
    with np.errstate(all="ignore"):
        magnitude = np.abs(positions) @ (np.abs(projection) @ np.abs(modelview)).T
    return CLIP_ROUNDINGS * FLOAT32_ROUNDOFF * np.nan_to_num(magnitude, nan=np.inf)


def _unspecified(lit: Lit, unspecified: np.ndarray, bits: int) -> Lit:
    """``lit`` with the vertices whose ``unspecified`` (N,) UNSPECIFIED_* bits include any of
    ``bits`` REASON_UNDEFINED, their colours' bounds [0, 1].  The same bits at every vertex (a
    broadcast view, ``Context._vertices``) are read once."""
    one_value = len(unspecified) > 0 and unspecified.strides[0] == 0
    flagged = ((unspecified[:1] if one_value else unspecified) & bits) != 0
    if not flagged.any():
        return lit
    rows = np.broadcast_to(flagged, unspecified.shape) if one_value else flagged
    def opened(bound: np.ndarray, value: float) -> np.ndarray:
        return np.where(rows[:, None], value, bound)
    return replace(lit, primary_lo=opened(lit.primary_lo, 0.0), primary_hi=opened(lit.primary_hi, 1.0),
                   secondary_lo=opened(lit.secondary_lo, 0.0), secondary_hi=opened(lit.secondary_hi, 1.0),
                   reasons=np.where(rows, lit.reasons | REASON_UNDEFINED, lit.reasons).astype(np.uint8))


def _face_block(lit: Lit) -> np.ndarray:
    """(N, 24) primary, secondary and their bounds, in the FACE_COLUMNS layout."""
    return np.hstack([lit.primary, lit.secondary, lit.primary_lo, lit.primary_hi,
                      lit.secondary_lo, lit.secondary_hi])


def _uniform(use_back: bool | np.ndarray) -> bool | None:
    """``use_back`` as one bool where it is one for every row (a bool, or an array all True or
    all False), None where rows differ."""
    if not isinstance(use_back, np.ndarray):
        return bool(use_back)
    if use_back.all() or not use_back.any():
        return bool(use_back.all()) if use_back.size else False
    return None


def gathered(values: np.ndarray, at: np.ndarray) -> np.ndarray:
    """(P, n, ...) the rows of values (N, ...) at the vertex indices at (P, n): a view where
    ``at`` reads every row once, in order (a whole draw of GL_POINTS, GL_LINES or GL_TRIANGLES),
    else gathered by np.take (several times quicker than indexing with an array)."""
    if at.size == len(values) and np.array_equal(at.reshape(-1), np.arange(at.size)):
        return values.reshape(at.shape + values.shape[1:])
    return np.take(values, at, axis=0)


def vertex_rows(clip: np.ndarray, front: Lit, back: Lit | None, per_pixel: np.ndarray | None,
                clip_error: np.ndarray) -> np.ndarray:
    """(N, k) float64 the vertex rows that clipping interpolates, in this module's column layout:
    clip coordinates (N, 4), each face's ``_face_block`` (the front's twice without a back),
    per-pixel shading's columns where given, and the clip coordinates' error (N, 4)."""
    return np.hstack([clip, _face_block(front), _face_block(back if back is not None else front)]
                     + ([] if per_pixel is None else [per_pixel]) + [clip_error])


def _face(rows: np.ndarray, use_back: bool | np.ndarray, start: int = 0) -> np.ndarray:
    """(..., FACE_COLUMNS) the front's or the back's colour columns of vertex rows (..., k):
    use_back a bool for all, or (...) bool, one a row; ``start``: the rows' columns begin at
    that column of the layout (FRONT, for the FACES columns alone)."""
    one = _uniform(use_back)
    if one is not None:
        base = (BACK if one else FRONT) - start
        return rows[..., base:base + FACE_COLUMNS]
    return np.where(use_back[..., None], rows[..., BACK - start:BACK - start + FACE_COLUMNS],  # type: ignore[index]
                    rows[..., FRONT - start:FRONT - start + FACE_COLUMNS])


def _widening(rows: np.ndarray) -> Widening:
    """What a float32 implementation's clipping may move in vertex rows (n, k) of this layout:
    each face's primary and secondary bounds, and the clip coordinates' error (``clip.py``)."""
    intervals = tuple((_in_face(lo, face), _in_face(hi, face)) for face in (FRONT, BACK) for lo, hi in BOUNDS)
    return intervals, slice(rows.shape[1] - 4, rows.shape[1])


def _colour_sum(face: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Colour sum (§3.9): primary + secondary, clamped per fragment by the rasterizer; and its
    bounds.  face: (..., FACE_COLUMNS) one face's colour columns; returns three (..., 4)."""
    return (face[..., PRIMARY] + face[..., SECONDARY], face[..., PRIMARY_LO] + face[..., SECONDARY_LO],
            face[..., PRIMARY_HI] + face[..., SECONDARY_HI])


def _vertex_colour_sums(lit: Lit) -> np.ndarray:
    """(N, 3, 4) float64 each vertex's ``_colour_sum`` of one face's Lit (primary + secondary,
    and its bounds, summed in float64 as in ``vertex_rows``)."""
    sums = np.empty((len(lit.primary), 3, 4))
    for k, (first, second) in enumerate(((lit.primary, lit.secondary), (lit.primary_lo, lit.secondary_lo),
                                         (lit.primary_hi, lit.secondary_hi))):
        np.add(first, second, out=sums[:, k], dtype=np.float64)
    return sums


def _colour_sums(rows: np.ndarray, at: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``_colour_sum`` of the front's colours of the vertices ``at`` (any shape of indices into
    rows (N, k)), as points and lines take them (§2.14.1: two-sided lighting is for polygons).
    Summed once a vertex, then gathered; returns three (*at.shape, 4)."""
    primary, low, high = _colour_sum(_face(rows, False))
    return primary[at], low[at], high[at]


def _in_order(batched: Polygons | Points | Lines, batched_at: np.ndarray, pieces: Sequence[tuple[int, list[RasterPrimitive]]]
              ) -> list[RasterPrimitive | Polygons | Points | Lines]:
    """A draw's raster primitives in primitive order: ``batched``, the polygons, points or lines
    drawn together (``Pipeline._batched``, ``_batched_points``, ``_batched_lines``), of the primitive indices
    ``batched_at`` (D,) in order, and ``pieces``, each primitive drawn on its own (its index,
    its raster primitives), in increasing order.  The batch is cut only where a piece comes
    between its primitives."""
    ordered: list[RasterPrimitive | Polygons | Points | Lines] = []
    start = 0
    for at, drawn in pieces:
        cut = int(np.searchsorted(batched_at, at))
        if cut > start:
            ordered.append(batched.take(slice(start, cut)))
        ordered += drawn
        start = cut
    if start < len(batched):
        ordered.append(batched.take(slice(start, None)))
    return ordered


class Pipeline:
    """Runs batches for one Context and keeps what feedback emitted (``records``)."""

    def __init__(self, ctx: Context, record_terms: bool) -> None:
        self.ctx = ctx
        self.record_terms = record_terms
        #: The last Plan made and the state it was made from (``plan``).
        self._plan: tuple[bytes, Plan] | None = None
        #: What feedback wrote, in order: each draw's vertices (``feedback_records`` gives them one
        #: by one) and None for each glPassThrough.
        self.feedback_sources: list[VertexRecords | BatchRecords | None] = []
        #: Polygons the prediction culls that GL may return, facing the other way (``Facing``):
        #: each as its window coordinates (n, 3), colours (n, 4) and vertex records (droppable).
        self.optional_feedback: list[tuple[np.ndarray, np.ndarray, list[VertexRecord]]] = []

    def begin_feedback(self) -> None:
        self.feedback_sources = []
        self.optional_feedback = []

    def feedback_records(self) -> list[VertexRecord | None]:
        """Each value feedback wrote since glRenderMode(GL_FEEDBACK): a vertex's VertexRecord, or
        None for a glPassThrough."""
        return [record for item in self.feedback_sources
                for record in ([None] if item is None else item.records())]

    def light(self, vertices: Vertices, bounds: bool | None = None, used: tuple[np.ndarray, np.ndarray] | None = None
              ) -> tuple[Lit, Lit | None]:
        """The front (and back) lit colours of a batch's vertices, as a draw lights them; the
        colours' bounds computed where ``bounds`` (None: where the context computes them).  used:
        the vertices (N,) bool whose front and whose back colours the draw reads
        (``_BatchFaces.used``); the others' colours are NaN.  None: every vertex's."""
        return self.lit(vertices, self.transform(vertices), bounds, used)

    def transform(self, vertices: Vertices) -> Transformed:
        """A batch's vertices through the vertex stage's products (§2.10; §2.11.3's eye normals
        with lighting on).  Where numba imports and its products are numpy's on this machine
        (``transform_kernel.matches_blas``), in one pass of the numba engine over the vertices;
        else a block of rows at a time (``matrix.in_blocks``), each block's three products while
        its rows are in the caches.  Each row is bit for bit the whole product's
        (``matrix.blocks``)."""
        ctx = self.ctx
        positions, modelview, projection = vertices.positions, ctx.modelview, ctx.projection
        lighting = ctx.is_on(enums.GL_LIGHTING)
        inverse_t = mx.normal_matrix(modelview)
        normalize, rescale = ctx.is_on(enums.GL_NORMALIZE), ctx.is_on(enums.GL_RESCALE_NORMAL)
        kernel = False
        if numba_imports():
            from . import transform_kernel

            kernel = transform_kernel.takes(positions)
        if kernel:
            given = vertices.normals if lighting and transform_kernel.takes(vertices.normals) else None
            eye, clip, normals = transform_kernel.transform(positions, modelview, projection, given, inverse_t)
            if normals is not None:
                mx.normal_scaling(normals, inverse_t, normalize, rescale)
        else:
            dtype = np.result_type(positions, modelview)
            eye, clip, normals = np.empty((len(positions), 4), dtype), np.empty((len(positions), 4), dtype), None
        # What the kernel did not multiply, numpy does: all of it, or normals it multiplies in a
        # loop of its own (a broadcast view).
        products = np.empty((len(positions), 3)) if lighting and normals is None else None

        def block(start: int, end: int) -> None:
            rows = slice(start, end)
            if not kernel:
                with np.errstate(all="ignore"):       # NaN and Inf inputs are undefined, not errors
                    np.matmul(positions[rows], modelview.T, out=eye[rows])
                    np.matmul(eye[rows], projection.T, out=clip[rows])
            if products is not None:
                mx.normal_rows(vertices.normals[rows], inverse_t, normalize, rescale, products[rows])

        if not kernel or products is not None:
            mx.in_blocks(block, len(positions))
        return Transformed(eye, clip, normals if products is None else products)

    def lit(self, vertices: Vertices, transformed: Transformed, bounds: bool | None = None,
            used: tuple[np.ndarray, np.ndarray] | None = None, front_only: bool = False) -> tuple[Lit, Lit | None]:
        """The front (and, with two-sided lighting, the back) colours of a batch's vertices
        (§2.14.1), ``transformed`` their eye coordinates and normals; ``bounds`` and ``used`` as
        ``light`` takes them; ``front_only``: the front's alone (None for the back), all that
        points and lines take."""
        ctx = self.ctx
        bounds = ctx.bounds if bounds is None else bounds
        colors, unspecified = vertices.colors, vertices.unspecified
        if not ctx.is_on(enums.GL_LIGHTING):
            color = np.clip(colors, 0.0, 1.0)
            zero = np.zeros_like(color)
            unlit = Lit(color, zero, color, color, zero, zero, np.zeros(len(color), np.uint8))
            return _unspecified(unlit, unspecified, UNSPECIFIED_COLOR), None
        eye, normals = transformed.eye, transformed.normals
        assert normals is not None      # computed with lighting on
        plan = self.plan()

        def light(normal: np.ndarray, material: MaterialArrays, rows: np.ndarray | None) -> Lit:
            if rows is None or rows.all():
                return light_vertices(plan, eye, normal, material, tier=ctx.precision, terms=self.record_terms,
                                      bounds=bounds)
            # The per-light terms only serve feedback, which lights every vertex; the engine
            # stays the one they would choose, so that the colours are the same either way.
            picked = np.flatnonzero(rows)
            part = light_vertices(plan, eye[picked], normal[picked], material.take(picked),
                                  tier=ctx.precision, bounds=bounds,
                                  engine=engine_of(tier_of(ctx.precision), self.record_terms))
            return _scattered(part, picked, len(rows))

        front = light(normals, vertices.front, None if used is None else used[0])
        back = None
        if ctx.light_model.two_side and not front_only:
            back = light(-normals, vertices.back, None if used is None else used[1])
        # An unspecified normal reaches every lit colour; an unspecified colour, the colours of a
        # face whose material tracks it (§2.14.3: glColorMaterial's face; the glColorMaterial
        # page: "the lighting material state specified by face and mode is also indeterminate").
        tracked = ctx.color_material.faces() if ctx.is_on(enums.GL_COLOR_MATERIAL) else ()
        def reaching(face: int) -> int:
            return UNSPECIFIED_NORMAL | (UNSPECIFIED_COLOR if face in tracked else 0)
        front = _unspecified(front, unspecified, reaching(0))
        back = None if back is None else _unspecified(back, unspecified, reaching(1))
        return front, back

    def plan(self) -> Plan:
        """The context's lighting state compiled (``plan.py``): the last draw's Plan while the
        state it was made from is the same (``plan_key``; a draw of 100 points spent a fifth of
        its time making it again)."""
        ctx = self.ctx
        enabled = [ctx.is_on(enums.GL_LIGHT0 + i) for i in range(len(ctx.lights))]
        key = plan_key(ctx.lights, enabled, ctx.light_model)
        if self._plan is None or self._plan[0] != key:
            self._plan = (key, make_plan(ctx.lights, enabled, ctx.light_model))
        return self._plan[1]

    def per_pixel(self, vertices: Vertices, transformed: Transformed) -> np.ndarray | None:
        """Per-pixel shading's vertex columns (eye position, normal, front and back material;
        N rows), or None when the batch is shaded per vertex (Gouraud, or lighting off)."""
        ctx = self.ctx
        if ctx.shading not in SHADINGS:
            raise ValueError(f"Context.shading: got {ctx.shading!r}; expected one of {', '.join(SHADINGS)}")
        if ctx.shading != "phong" or not ctx.is_on(enums.GL_LIGHTING):
            return None
        eye, normals = transformed.eye, transformed.normals
        assert normals is not None      # computed with lighting on
        with np.errstate(all="ignore"):
            position = eye[:, :3] / eye[:, 3:4]
        faces = [material_columns(material) for material in (vertices.front, vertices.back)]
        return np.hstack([position, normals, *faces])

    def run(self, batch: Batch) -> None:
        ctx = self.ctx
        if not len(batch):
            return
        feedback = ctx.render_mode == enums.GL_FEEDBACK
        # An element drawn again is the same vertex (§2.8: glArrayElement of the same index), so
        # the pixel path transforms and lights each once; feedback keeps a vertex a draw's element
        # (its records name it).
        vertices, shared = (batch.vertices(), None) if feedback else batch.distinct()
        prims = assemble(batch.mode, len(batch))
        if shared is not None:
            prims = prims.gathered(shared)
        transformed = self.transform(vertices)
        clip = transformed.clip
        per_pixel = self.per_pixel(vertices, transformed)
        plan = self.plan() if per_pixel is not None else None
        inside, window, usable = self.viewport(clip)
        # The prediction splits quad strips and polygons as a fan from the first vertex, GL_QUADS
        # as the rasterizer profile says, and clipped ones before it clips them (as Mesa's draw
        # module does).
        quad_from_v1 = batch.mode == enums.GL_QUADS and ctx.framebuffer.rasterizer.quad_from_v1(
            batch.elements, not np.all(inside))
        if feedback:
            self._feedback_draw(prims, vertices, transformed, per_pixel, inside, window, usable, plan, quad_from_v1)
            return
        clip_error = clip_errors(vertices.positions, ctx.modelview, ctx.projection)
        two_sided = ctx.is_on(enums.GL_LIGHTING) and ctx.light_model.two_side
        faces = None
        if plan is None and prims.kind == "polygon" and prims.indices.shape[1] in (3, 4):
            faces = self._batch_faces(prims, clip, clip_error, window, usable, two_sided, quad_from_v1)
        # Only the colours some primitive reads are lit: a point's or a line's the front's alone
        # (§2.14.1: two-sided lighting is for polygons).
        used = None if faces is None else faces.used(prims, two_sided)
        if prims.kind != "polygon" and two_sided:
            used = (np.ones(len(clip), bool), np.zeros(len(clip), bool))
        front, back = self.lit(vertices, transformed, used=used)
        batched, batched_at = np.zeros(len(prims), bool), np.zeros(0, np.int64)
        polygons: Polygons | Points | Lines | None = None
        # The vertex rows (what clipping interpolates), made only for what reads them: points,
        # lines and the primitives that go one by one.
        rows: np.ndarray | None = None
        if faces is not None:
            batched, batched_at, polygons = faces.done, faces.drawn, self._batched(faces, clip, front, back,
                                                                                  prims.split_free)
        else:
            rows = vertex_rows(clip, front, back, per_pixel, clip_error)
            if prims.kind == "point" and plan is None:
                batched, batched_at, polygons = self._batched_points(prims, rows, inside)
            elif prims.kind == "line" and plan is None and ctx.line_width < 1.5:
                batched, batched_at, polygons = self._batched_lines(prims, rows, inside)
        pieces: list[tuple[int, list[RasterPrimitive]]] = []
        nonconvex: list[np.ndarray] = []     # window x, y of each nonconvex polygon drawn
        rest = np.flatnonzero(~batched)
        if len(rest):
            rows = vertex_rows(clip, front, back, per_pixel, clip_error) if rows is None else rows
            for k in rest:
                drawn = self._primitive(prims.assembled(int(k)), rows, inside, front, back, plan, quad_from_v1,
                                        nonconvex)
                if drawn:
                    pieces.append((int(k), drawn))
        raster = [piece for _, drawn in pieces for piece in drawn] if polygons is None else \
            _in_order(polygons, batched_at, pieces)
        ctx.note_unapplied(UNMODELLED_CAPS)
        if raster:
            ctx.framebuffer.draw(raster, ctx.is_on(enums.GL_DEPTH_TEST), ctx.depth_func, ctx.depth_mask)
        for window_xy in nonconvex:
            ctx.framebuffer.undefined(window_xy)

    def _feedback_draw(self, prims: Primitives, vertices: Vertices, transformed: Transformed,
                       per_pixel: np.ndarray | None, inside: np.ndarray, window: np.ndarray, usable: np.ndarray,
                       plan: Plan | None, quad_from_v1: bool) -> None:
        """§5.3: a draw in feedback mode, its primitives in order.  Those that need no clipping
        and whose facing rounding cannot turn (every point, line, triangle and convex quad inside
        the view volume, of finite window coordinates and an area clear of 0) are written
        together straight from the vertices' arrays, flatshaded (§2.14.7), faced and culled
        (§2.14.1, §3.5.1) by masks; the rest one by one (``_primitive``), between them, from the
        vertex rows (``vertex_rows``, made only for them).  vertices: the draw's; transformed:
        their coordinates and normals (``transform``); per_pixel: per-pixel shading's columns (N, ...) or None;
        inside, window, usable: ``viewport``'s."""
        ctx = self.ctx
        # Every vertex is lit (its record names its colours), a point's or a line's front alone
        # (§2.14.1: two-sided lighting is for polygons).
        front, back = self.lit(vertices, transformed, front_only=prims.kind != "polygon")
        clip = transformed.clip
        # The clip coordinates' error: polygons' facing needs it; the rest only in vertex rows.
        clip_error: np.ndarray | None = None
        n = prims.indices.shape[1]
        # The candidates: primitives of up to four vertices, each inside the view volume and of
        # finite window coordinates (all of a draw's, commonly: its own arrays, not gathered).
        candidates = np.flatnonzero(usable[prims.indices].all(axis=1)) if n <= 4 else np.zeros(0, np.int64)
        idx = prims.indices if len(candidates) == len(prims) else prims.indices[candidates]    # (C, n)
        # The vertex whose colours each vertex takes: its own, or under GL_FLAT the provoking one's.
        flat = ctx.shade_model == enums.GL_FLAT
        colours = np.broadcast_to(prims.provoking[candidates][:, None], idx.shape) if flat else idx
        together, drawn = np.ones(len(candidates), bool), np.ones(len(candidates), bool)
        use_back = np.zeros(len(candidates), bool)
        if prims.kind == "polygon":
            clip_error = clip_errors(vertices.positions, ctx.modelview, ctx.projection)
            slack = self._slack(window, self.window_errors(clip, clip_error))
            facing, ambiguous, _, _ = facings(window, slack, clip, usable, idx, self._counter_clockwise())
            together &= ~ambiguous & (clip[idx, 3] > 0).all(axis=1)
            if n == 4:
                together &= are_convex(gathered(window, idx)[..., :2])
            use_back = (back is not None) & ~facing
            drawn = ~self._culled(facing)
        if len(candidates) == len(prims) and together.all():
            rest = np.zeros(0, np.int64)          # every primitive written together (commonly)
        else:
            done = np.zeros(len(prims), bool)
            done[candidates[together]] = True
            rest = np.flatnonzero(~done)          # the primitives that go one by one
        written = np.flatnonzero(together & drawn)            # into the candidates, in draw order
        two_sided = prims.kind == "polygon" and back is not None
        reset = prims.reset[candidates] if prims.kind == "line" else None

        def write(part: np.ndarray) -> None:
            def taken(a: np.ndarray) -> np.ndarray:     # part: increasing, so all of them in order
                return a if len(part) == len(a) else a[part]
            records = BatchRecords((front, back), taken(idx), taken(colours), taken(use_back), two_sided, flat)
            assert ctx.feedback is not None
            ctx.feedback.indexed_primitives(prims.kind, window, clip, front.primary, None if back is None else back.primary,
                                            records.sources, records.colour_sources, records.use_back,
                                            None if reset is None else taken(reset))
            self.feedback_sources.append(records)

        start = 0
        if len(rest):
            if clip_error is None:
                clip_error = clip_errors(vertices.positions, ctx.modelview, ctx.projection)
            rows = vertex_rows(clip, front, back, per_pixel, clip_error)
            for k in rest:
                cut = int(np.searchsorted(candidates[written], k))
                if cut > start:
                    write(written[start:cut])
                    start = cut
                self._primitive(prims.assembled(int(k)), rows, inside, front, back, plan, quad_from_v1, [])
        if start < len(written):
            write(written[start:])

    def _batch_faces(self, prims: Primitives, clip: np.ndarray, clip_error: np.ndarray, vertex_window: np.ndarray,
                     usable: np.ndarray, two_sided: bool, quad_from_v1: bool) -> _BatchFaces:
        """Every triangle or quad of a draw that needs no clipping (§2.12), at once: inside the
        view volume, of finite window coordinates and convex (§2.6.1).  Each is faced and culled
        (§2.14.1, §3.5.1) by masks and, for GL_QUADS split along v1-v3, taken from v1
        (``quad_from_v1``), as ``_primitive`` does one by one: one whose area rounding may give
        either sign (``Facing.ambiguous``) is drawn optionally, and facing the other way bound
        only, where that way draws it; one with fewer than three distinct vertices covers
        nothing.  prims: the draw's P primitives of n = 3 or 4 vertices; clip, clip_error: (N, 4)
        the vertices' clip coordinates and their error; vertex_window, usable: their window
        coordinates and whether each is usable (``viewport``).  The caller takes the rest one by one
        (``_primitive``)."""
        ctx = self.ctx
        n = prims.indices.shape[1]
        vertex_moved = self.window_errors(clip, clip_error)              # (N,)
        front, ambiguous, covers, done = facings(vertex_window, self._slack(vertex_window, vertex_moved), clip, usable,
                                                 prims.indices, self._counter_clockwise())
        if n == 4:
            done &= are_convex(vertex_window[prims.indices][..., :2])
        culled, other_culled = self._culled(front), self._culled(~front)
        predicted = np.flatnonzero(done & covers & ~culled)
        other = np.flatnonzero(done & covers & ambiguous & ~other_culled & (culled | two_sided))
        drawn = np.concatenate([predicted, other])
        alternative = np.arange(len(drawn)) >= len(predicted)
        sequence = np.lexsort((alternative, drawn))      # each primitive's prediction, then its other facing
        drawn, alternative = drawn[sequence], alternative[sequence]
        order = np.roll(np.arange(n), -1) if quad_from_v1 else np.arange(n)
        corner = prims.indices[drawn][:, order]                                   # (D, n) vertex indices
        # §2.14.7: under GL_FLAT every vertex takes the provoking vertex's colours (both faces).
        colour_from = (np.broadcast_to(prims.provoking[drawn][:, None], corner.shape)
                       if ctx.shade_model == enums.GL_FLAT else corner)
        return _BatchFaces(done, drawn, corner, colour_from, two_sided & (front[drawn] == alternative),
                           alternative, ambiguous[drawn] & ~alternative, vertex_window, vertex_moved)

    def _batched_points(self, prims: Primitives, rows: np.ndarray, inside: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray, Points]:
        """A draw's points, at once, as ``_primitive`` takes them one by one: one outside the view
        volume is clipped away (§2.12), one inside of finite window coordinates is drawn with its
        colour sum (§3.3).  Returns which of the P are done here (P,) bool, the primitive index
        of each point drawn (D,), increasing, and the Points; non-finite ones go one by one."""
        at = prims.indices[:, 0]
        window = self.window(rows[at, CLIP])
        finite = np.isfinite(window).all(axis=1)
        drawn = np.flatnonzero(inside[at] & finite)
        vertex = at[drawn]
        color, color_lo, color_hi = _colour_sums(rows, vertex)
        points = Points(window[drawn], color, color_lo, color_hi,
                        self.window_errors(rows[vertex, CLIP], rows[vertex, CLIP_ERROR]), self.ctx.point_size)
        return ~inside[at] | finite, drawn, points

    def _batched_lines(self, prims: Primitives, rows: np.ndarray, inside: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, Lines]:
        """A draw's width-1 segments that need no clipping (§2.12), at once, as ``_primitive``
        takes them one by one: both ends inside the view volume, of finite window coordinates,
        flatshaded (§2.14.7: both ends take the provoking vertex's colours).  Returns which of
        the P are done here (P,) bool, the primitive index of each (D,), increasing, and the
        Lines; the rest go one by one."""
        ends = prims.indices                                                  # (P, 2)
        window = self.window(rows[ends.reshape(-1), CLIP]).reshape(len(ends), 2, 3)
        done = inside[ends].all(axis=1) & np.isfinite(window).all(axis=(1, 2))
        drawn = np.flatnonzero(done)
        corner = ends[drawn]
        colour_from = (np.broadcast_to(prims.provoking[drawn][:, None], corner.shape)
                       if self.ctx.shade_model == enums.GL_FLAT else corner)
        color, color_lo, color_hi = _colour_sums(rows, colour_from)
        moved = self.window_errors(rows[corner.reshape(-1), CLIP], rows[corner.reshape(-1), CLIP_ERROR])
        return done, drawn, Lines(window[drawn], rows[corner, 3], color, color_lo, color_hi, moved.reshape(-1, 2))

    def _batched(self, faces: _BatchFaces, clip: np.ndarray, front: Lit, back: Lit | None, split_free: bool
                 ) -> Polygons:
        """The Polygons of the primitives ``_batch_faces`` drew (D), flatshaded (§2.14.7), each
        with its face's colour sums (``_vertex_colour_sums``); clip: (N, 4) the vertices' clip
        coordinates, front and back their Lits."""
        corner, alternative = faces.corner, faces.alternative
        sums = _vertex_colour_sums(front) if back is None else \
            np.concatenate([_vertex_colour_sums(front), _vertex_colour_sums(back)])   # the back's rows follow
        at = faces.colour_from if back is None else faces.colour_from + len(clip) * faces.use_back[:, None]
        return Polygons(np.take(faces.window, corner, axis=0), np.take(clip[:, 3], corner), np.take(sums, at, axis=0),
                        np.take(faces.moved, corner),
                        split_free=np.full(len(corner), split_free), bound_only=alternative,
                        optional=faces.optional,
                        bound_reason=np.where(alternative, FACING, SPLIT).astype(np.uint8))

    def _primitive(self, prim: Assembled, rows: np.ndarray, inside: np.ndarray, front: Lit, back: Lit | None,
                   plan: Plan | None, quad_from_v1: bool, nonconvex: list[np.ndarray]) -> list[RasterPrimitive]:
        """One primitive, the general way: flatshaded, clipped, faced and culled, then written to
        feedback or returned as the raster primitives that draw it (the predicted one, and the
        other ways GL may draw it, bound only).  rows: (N, k) the batch's vertex rows; inside:
        (N,) each vertex inside the view volume; nonconvex: gathers the window x, y of each
        nonconvex polygon, whose pixels the caller leaves open."""
        ctx = self.ctx
        flat = ctx.shade_model == enums.GL_FLAT
        feedback = ctx.render_mode == enums.GL_FEEDBACK
        raster: list[RasterPrimitive] = []
        idx = np.array(prim.indices)
        whole = rows[idx].copy()
        if flat:
            # §2.14.7: every vertex takes the provoking vertex's colours (both faces); per
            # pixel, the material too (it is gl_Color's), but not the position and normal.
            whole[:, FACES] = rows[prim.provoking, FACES]
            whole[:, GEOMETRY.stop:CLIP_ERROR.start] = rows[prim.provoking, GEOMETRY.stop:CLIP_ERROR.start]
        clipped = not np.all(inside[idx])
        attrs = whole
        if clipped:
            attrs = clip_polygon(whole, _widening(whole)) if prim.kind == "polygon" else (
                clip_line(whole, _widening(whole)) if prim.kind == "line" else whole[:0])
            if len(attrs) == 0:
                return []
        window = self.window(attrs[:, CLIP])
        region = self._undefined_region(prim, whole[:, CLIP], None if clipped else window)
        convex = region is None
        if region is not None:       # even if culled: GL may draw parts of it (§2.6.1)
            nonconvex.append(region)
        use_back, culled = False, False
        # Where rounding may turn a convex polygon the other way or make its area 0
        # (Facing.ambiguous): the use_back of the other facing where GL may draw it so, and
        # whether GL may leave the predicted draw out (culled, or of no area).
        other: bool | None = None
        optional = False
        if prim.kind == "polygon":
            facing = self._facing(window, self.window_errors(attrs[:, CLIP], attrs[:, CLIP_ERROR]))
            culled, use_back = facing.culled, back is not None and not facing.front
            if convex and facing.ambiguous:
                if not facing.other_culled and (culled or back is not None):
                    other = back is not None and facing.front
                optional = not culled
            # Feedback keeps a nonconvex one (undefined), and its prediction culls each half
            # of the fan by its own facing (unless clipped).
            if culled and other is None and (convex or (clipped and not feedback)):
                return []
        if feedback:
            if not culled or not convex:
                self._feedback(prim, idx, rows, attrs, window, clipped, use_back, (front, back),
                               convex, other, optional, two_sided=prim.kind == "polygon" and back is not None)
            elif other is not None:
                self._optional_feedback(attrs, window, other, back if other else front)
        elif not np.all(np.isfinite(window)):
            ctx.framebuffer.undefined()
        elif prim.kind == "line" and plan is not None:
            ctx.unmodelled.add("lines under per-pixel shading")
        elif prim.kind == "line" and not ctx.line_width < 1.5:     # §3.4.2: rounded, 0 taken as 1
            ctx.unmodelled.add("lines wider than 1 (glLineWidth)")
        else:
            order = np.roll(np.arange(len(idx)), -1) if quad_from_v1 else np.arange(len(idx))
            if not convex and not clipped:
                return self._nonconvex_fan(attrs[order], window[order], back is not None, plan)
            faces = ([] if culled else [(use_back, False)]) + ([] if other is None else [(other, True)])
            for face_back, alternative in faces:
                drawn = self._rasterized(prim, whole[order], attrs, window, order, clipped, face_back, plan)
                raster += [replace(p, bound_only=True, bound_reason=FACING) if alternative else replace(p, optional=optional)
                           for p in drawn]
        return raster

    def _rasterized(self, prim: Assembled, whole: np.ndarray, attrs: np.ndarray, window: np.ndarray, order: np.ndarray,
                    clipped: bool, use_back: bool, plan: Plan | None) -> list[RasterPrimitive]:
        """A convex primitive's raster primitives with one face's colours: ``whole`` (n, k) its
        vertex rows and ``attrs``, ``window`` after clipping; ``order`` the predicted split's."""
        if prim.split_free and clipped:
            return self._split_and_clip(whole, attrs, window, use_back, plan)
        if not clipped:
            attrs, window = attrs[order], window[order]
        primitive = self._raster_primitive(prim.kind, attrs, window, use_back, prim.split_free, plan, clipped=clipped)
        return [primitive] if primitive is not None else []

    def _facing(self, window: np.ndarray, moved: np.ndarray | None = None) -> Facing:
        """A polygon's Facing from its window coordinates (n, 3) (§2.14.1's signed area, §3.5.1's
        culling; ``assembly.facings``); ``moved`` (n,) px: how far the vertex transform's
        rounding may move each vertex (``window_errors``), snapping and the viewport's rounding
        coming on top (None: no ambiguity)."""
        n = len(window)
        slack = np.zeros(n) if moved is None else self._slack(window, moved)
        fronts, ambiguous, _, _ = facings(window, slack, np.zeros((n, 4)), np.ones(n, bool), np.arange(n)[None],
                                          self._counter_clockwise())
        front = bool(fronts[0])
        if moved is None:
            return Facing(front, bool(self._culled(front)))
        return Facing(front, bool(self._culled(front)), bool(ambiguous[0]), bool(self._culled(not front)))

    def _counter_clockwise(self) -> bool:
        """§2.14.1: whether a counter-clockwise polygon faces front (glFrontFace)."""
        return bool(self.ctx.front_face == enums.GL_CCW)

    def _slack(self, window: np.ndarray, moved: np.ndarray) -> np.ndarray:
        """(N,) px: how far an implementation's window x and y of vertices at ``window`` (N, 3)
        may sit from the model's: ``moved`` (N,; ``window_errors``) and any snapping's
        (``raster.position_error``)."""
        return moved + position_error(np.abs(window[:, :2]).max(axis=-1), self.ctx.framebuffer.rasterizer.subpixel_bits)

    def _culled(self, front: np.ndarray | bool) -> np.ndarray:
        """§3.5.1: whether polygons facing so (front: a bool, or any shape of them) are culled
        (that shape)."""
        ctx = self.ctx
        return np.asarray(ctx.is_on(enums.GL_CULL_FACE) & ((ctx.cull_face_mode == enums.GL_FRONT_AND_BACK)
                                                           | ((ctx.cull_face_mode == enums.GL_FRONT) == np.asarray(front))))

    def _nonconvex_fan(self, attrs: np.ndarray, window: np.ndarray, two_sided: bool, plan: Plan | None
                       ) -> list[RasterPrimitive]:
        """The prediction for a nonconvex quad or polygon (attrs (n, k), window (n, 3), in the
        predicted split's order), whose bounds the caller opens (§2.6.1): the triangles of the fan
        from row 0, each culled and given its face's colours by its own facing, as llvmpipe
        draws it (a bow-tie quad's halves face opposite ways)."""
        prims = []
        for triangle in fan_triangles(len(attrs)):
            rows = list(triangle)
            facing = self._facing(window[rows])
            if not facing.culled:
                prim = self._raster_primitive("polygon", attrs[rows], window[rows], two_sided and not facing.front,
                                              False, plan)
                prims += [prim] if prim is not None else []
        return prims

    def _undefined_region(self, prim: Assembled, clip: np.ndarray, window: np.ndarray | None) -> np.ndarray | None:
        """Where a quad or polygon (its vertices' clip coordinates, (n, 4)) that GL need not draw
        as given may draw, as window x, y points (m, 2) whose box holds it; None for one drawn as
        given; ``window``: its window coordinates (n, 3), None where clipping cut it.  §2.6.1: a
        polygon nonconvex when projected onto the window "need only lie within
        the convex hull of the projected vertices".  A nonplanar one that clipping cuts has no
        interior to clip (§2.12): each triangle of the implementation's split is clipped, and the
        model cannot say which; it may then draw anywhere in the viewport."""
        if prim.kind != "polygon" or len(clip) < 4:
            return None
        if window is None and not is_planar(clip):
            x, y, w, h = (float(v) for v in self.ctx.viewport)
            return np.array([[x, y], [x + w, y + h]])
        if np.all(clip[:, 3] > 0):
            window_xy = (self.window(clip) if window is None else window)[:, :2]
            if not is_convex(window_xy):
                return window_xy
        return None

    def _feedback(self, prim: Assembled, idx: np.ndarray, rows: np.ndarray, attrs: np.ndarray, window: np.ndarray,
                  clipped: bool, use_back: bool, lits: tuple[Lit, Lit | None], convex: bool = True,
                  other: bool | None = None, droppable: bool = False, two_sided: bool = False) -> None:
        """§5.3: write one primitive (``attrs``: its vertex rows after clipping, ``window`` their
        window coordinates) to the feedback buffer, and keep its vertices' records.  A
        nonconvex polygon's vertices are REASON_UNDEFINED: GL need not draw it as given (§2.6.1).
        ``other``: the use_back of the other facing where GL may find the polygon facing so (the
        records' bounds take both faces'); ``droppable``: GL may cull it; ``two_sided``: a polygon
        lit two-sided, whose records keep the other face's bounds too."""
        if clipped and prim.split_free and prim.kind == "polygon":
            # GL may split the quad or polygon before clipping it (§2.12, §2.14.8).
            attrs = _widened_to_range(attrs, rows[idx])
        sources = np.asarray(idx, np.int64)
        if clipped:                                   # vertices that clipping kept unchanged
            sources = np.array([next((int(j) for j in idx if np.array_equal(row[CLIP], rows[j, CLIP])), -1)
                                for row in attrs], np.int64)
        self._emit(prim.kind, attrs[None], window[None], sources[None], rows, np.array([use_back]),
                   np.array([use_back if other is None else other]), lits, np.array([not convex]),
                   np.array([droppable]), two_sided, np.array([prim.reset]))

    def _emit(self, kind: str, attrs: np.ndarray, window: np.ndarray, sources: np.ndarray, rows: np.ndarray,
              use_back: np.ndarray, either: np.ndarray, lits: tuple[Lit, Lit | None], undefined: np.ndarray,
              droppable: np.ndarray, two_sided: bool, reset: np.ndarray) -> None:
        """Write P primitives of n vertices each to the feedback buffer, in order, and keep their
        vertices' VertexRecords.  attrs: (P, n, k) their vertex rows; window: (P, n, 3);
        sources: (P, n) each vertex's row in ``rows`` (N, k) the batch's, -1 for one clipping
        made; use_back (P,): the face each takes; either (P,): the face GL may take instead (the
        bounds take both); lits: the front's and back's Lit; undefined (P,): its vertices are
        REASON_UNDEFINED; droppable (P,); two_sided: the records keep the other face's bounds;
        reset (P,): lines, GL_LINE_RESET_TOKEN."""
        ctx = self.ctx
        assert ctx.feedback is not None
        n = sources.shape[1]

        primitive_back, primitive_either = use_back[:, None], either[:, None]
        face, also = _face(attrs, primitive_back), _face(attrs, primitive_either)
        ctx.feedback.primitives(kind, window, attrs[..., 3], face[..., PRIMARY], reset)
        source = sources.reshape(-1)
        known, at = source >= 0, np.maximum(source, 0)
        vertex_back, vertex_either = np.repeat(use_back, n), np.repeat(either, n)
        vertex_rows = rows[at, FRONT:BACK + FACE_COLUMNS]
        own, own_other = _face(vertex_rows, vertex_back, FRONT), _face(vertex_rows, vertex_either, FRONT)
        front, back = lits
        lit_reasons = front.reasons[at] if back is None else np.where(vertex_back, back.reasons[at], front.reasons[at])
        opposite = None
        if two_sided:
            theirs = _face(attrs, ~primitive_back).reshape(len(source), -1)
            own_opposite = _face(vertex_rows, ~vertex_back, FRONT)
            opposite = (theirs[:, PRIMARY_LO], theirs[:, PRIMARY_HI], own_opposite[:, PRIMARY_LO],
                        own_opposite[:, PRIMARY_HI])
        self.feedback_sources.append(VertexRecords(
            source,
            np.minimum(face[..., PRIMARY_LO], also[..., PRIMARY_LO]).reshape(-1, 4),
            np.maximum(face[..., PRIMARY_HI], also[..., PRIMARY_HI]).reshape(-1, 4),
            np.where(known, lit_reasons, 0).astype(np.int64) | np.where(np.repeat(undefined, n), REASON_UNDEFINED, 0),
            vertex_back, lits, own[:, PRIMARY],
            np.minimum(own[:, PRIMARY_LO], own_other[:, PRIMARY_LO]),
            np.maximum(own[:, PRIMARY_HI], own_other[:, PRIMARY_HI]),
            np.repeat(droppable, n), opposite, ctx.shade_model == enums.GL_FLAT))

    def _optional_feedback(self, attrs: np.ndarray, window: np.ndarray, use_back: bool, lit: Lit | None) -> None:
        """Keep a polygon the prediction culls but GL may return facing the other way (``use_back``
        the face it then takes): its vertices, droppable, in ``optional_feedback``."""
        face = _face(attrs, use_back)
        records = [VertexRecord(None, face[k, PRIMARY_LO].copy(), face[k, PRIMARY_HI].copy(), 0, lit, droppable=True,
                                flat=self.ctx.shade_model == enums.GL_FLAT) for k in range(len(attrs))]
        self.optional_feedback.append((window.copy(), face[:, PRIMARY].copy(), records))

    def _split_and_clip(self, whole: np.ndarray, clipped: np.ndarray, window: np.ndarray, use_back: bool,
                        plan: Plan | None) -> list[RasterPrimitive]:
        """A quad or polygon that reaches outside the view volume (§2.12, §3.5.1).

        GL may split it into triangles before clipping, or clip it and then split what is left:
        the colours of the clipped vertices differ.  whole: (n, k) its vertex rows, in the
        predicted split's order (a fan from row 0, as llvmpipe splits before clipping);
        clipped: (m, k) the polygon clipped, window: (m, 3) its window coordinates.  Returns the
        predicted fan's triangles, each clipped,
        then, bound only, the clipped polygon split any way and every other triangle of some
        triangulation clipped (beyond MAX_SPLIT_VERTICES vertices, the clipped polygon with every
        colour widened to the original's range instead: it holds both).
        """
        n = len(whole)
        fan = fan_triangles(n)
        pieces = [(clip_polygon(whole[list(t)], _widening(whole)), False) for t in fan]
        if n <= MAX_SPLIT_VERTICES:
            pieces += [(clip_polygon(whole[list(t)], _widening(whole)), True)
                       for t in itertools.combinations(range(n), 3) if t not in fan]
        else:                                   # C(n, 3) pieces: the whole range instead
            clipped = _widened_to_range(clipped, whole)
        prims = [self._raster_primitive("polygon", attrs, self.window(attrs[:, CLIP]), use_back, False, plan, bound_only,
                                        clipped=True)
                 for attrs, bound_only in pieces]
        prims.append(self._raster_primitive("polygon", clipped, window, use_back, True, plan, bound_only=True,
                                            clipped=True))
        return [prim for prim in prims if prim is not None]

    def _raster_primitive(self, kind: str, attrs: np.ndarray, window: np.ndarray, use_back: bool, split_free: bool,
                          plan: Plan | None, bound_only: bool = False, clipped: bool = False) -> RasterPrimitive | None:
        """One primitive's vertex rows (n, k), clipped (``clipped``) or not, and their window
        coordinates (n, 3) as the rasterizer takes them, with the face's colour sum and bounds,
        and per-pixel inputs when ``plan`` is given.  None for a polygon with fewer than three
        distinct vertices (it covers nothing).  A vertex that clipping repeated (at a corner of
        the volume) is dropped; one that the program repeated is kept: its colour is the
        colour of the triangles it is a corner of (a cone's apex in a quad of two vertices at
        one place and two normals takes the colour of the vertex the split gives it)."""
        ctx = self.ctx
        if kind == "polygon":
            distinct = np.any(attrs[:, CLIP] != np.roll(attrs[:, CLIP], 1, axis=0), axis=1)
            if np.count_nonzero(distinct) < 3:
                return None
            if clipped:
                attrs, window = attrs[distinct], window[distinct]
        face = _face(attrs, use_back)
        color, color_lo, color_hi = _colour_sum(face)
        shading = None
        if plan is not None:
            # The face's normal (negated for the back, §2.14.1) and material.
            material = GEOMETRY.stop + (MATERIAL_COLUMNS if use_back else 0)
            inputs = np.hstack([attrs[:, GEOMETRY], attrs[:, material:material + MATERIAL_COLUMNS]])
            if use_back:
                inputs[:, 3:6] *= -1
            if kind == "polygon":
                shading = PerPixel(plan, ctx.precision, inputs)
            else:
                # A point's fragments all have its inputs: lit once, normal renormalized.
                color, color_lo, color_hi = shade_fragments(plan, ctx.precision, inputs, np.zeros_like(inputs))
        moved = self.window_errors(attrs[:, CLIP], attrs[:, CLIP_ERROR])
        beyond = ctx.framebuffer.rasterizer.clipped_position_error()
        if clipped and kind == "polygon" and beyond:
            moved = moved + beyond
        return RasterPrimitive(kind=kind, window=window, clip_w=attrs[:, 3].copy(),  # type: ignore[arg-type]
                               color=color, color_lo=color_lo, color_hi=color_hi, split_free=split_free,
                               bound_only=bound_only, point_size=ctx.point_size, per_pixel=shading,
                               position_error=moved)

    def window_errors(self, clip: np.ndarray, error: np.ndarray) -> np.ndarray:
        """(n,) px: how far the window x and y (§2.11.1) of vertices with clip coordinates
        ``clip`` (n, 4), each within ``error`` (n, 4), may move (first order in the error:
        ``d(x/w) = (dx + |x/w| dw) / |w|``, times half the viewport)."""
        x, y, w, h = (float(v) for v in self.ctx.viewport)
        with np.errstate(divide="ignore", invalid="ignore"):
            ndc = np.abs(clip[:, :2] / clip[:, 3:4])
            moved = (error[:, :2] + ndc * error[:, 3:4]) / np.abs(clip[:, 3:4]) * (np.array([w, h]) / 2)
        return np.nan_to_num(moved.max(axis=1), nan=np.inf)

    def viewport(self, clip: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Of a batch's clip coordinates (N, 4): (N,) bool inside the view volume (§2.12,
        ``clip.inside_volume``), (N, 3) the window coordinates (``window``) and (N,) bool usable,
        inside and of finite window coordinates; float64 clip coordinates in one pass of the
        numba engine (``vertex_kernel.viewport``) where numba imports."""
        if clip.dtype == np.float64 and numba_imports():
            from . import vertex_kernel

            return vertex_kernel.viewport(clip, *self._window_transform())
        inside, window = inside_volume(clip), self.window(clip)
        return inside, window, inside & np.isfinite(window).all(axis=1)

    def _window_transform(self) -> tuple[float, float, float, float, float, float]:
        """The viewport's x, y and half width and height, the depth range's half width and
        middle (§2.11.1)."""
        x, y, w, h = (float(v) for v in self.ctx.viewport)
        near, far = self.ctx.depth_range
        return x, y, w / 2, h / 2, (far - near) / 2, (near + far) / 2

    def window(self, clip: np.ndarray) -> np.ndarray:
        """Clip (n, 4) -> window (n, 3): divide by w, then the viewport and depth range (§2.11.1);
        float64 clip coordinates by the numba engine (``vertex_kernel.window``) where numba imports."""
        x, y, half_width, half_height, half_depth, middle = self._window_transform()
        if clip.dtype == np.float64 and numba_imports():
            from . import vertex_kernel

            return vertex_kernel.window(clip, x, y, half_width, half_height, half_depth, middle)
        window = np.empty((len(clip), 3))
        clip_w = clip[:, 3]
        with np.errstate(divide="ignore", invalid="ignore"):     # a column at a time: quicker in numpy
            window[:, 0] = (clip[:, 0] / clip_w + 1) * half_width + x
            window[:, 1] = (clip[:, 1] / clip_w + 1) * half_height + y
            window[:, 2] = clip[:, 2] / clip_w * half_depth + middle
        return window
