"""Primitive assembly (§2.6.1): which vertices of a glBegin/glEnd form which primitives.

Each primitive is its vertex indices in winding order, its provoking vertex (whose colour flat
shading uses, §2.14.7: the last vertex of a line, triangle or quad, the first of a polygon) and
whether the implementation may split it into triangles as it likes (quads and polygons).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from . import enums
from .tiers import numba_imports

PRIMITIVE_MODES = (enums.GL_POINTS, enums.GL_LINES, enums.GL_LINE_STRIP, enums.GL_LINE_LOOP,
                   enums.GL_TRIANGLES, enums.GL_TRIANGLE_STRIP, enums.GL_TRIANGLE_FAN,
                   enums.GL_QUADS, enums.GL_QUAD_STRIP, enums.GL_POLYGON)


@dataclass(frozen=True)
class Assembled:
    kind: str                # "point", "line" or "polygon"
    indices: tuple[int, ...]
    provoking: int           # a vertex index (into the batch), not a position in ``indices``
    split_free: bool = False
    reset: bool = False      # lines: the first segment of a strip or loop (GL_LINE_RESET_TOKEN)


@dataclass(frozen=True)
class Primitives:
    """Every primitive that one draw's vertices form (§2.6.1), as arrays; P rows.

    kind: "point", "line" or "polygon" (one mode makes one kind); indices: (P, n) int64 vertex
    indices of each, in winding order; provoking: (P,) int64 each one's provoking vertex (a
    vertex index); split_free: whether the implementation may split them into triangles as it
    likes (quads and polygons); reset: (P,) bool, lines: the first segment of a strip or loop.
    """

    kind: str
    indices: np.ndarray
    provoking: np.ndarray
    split_free: bool
    reset: np.ndarray

    def __len__(self) -> int:
        return len(self.indices)

    def gathered(self, rows: np.ndarray) -> Primitives:
        """These primitives with each vertex index i replaced by ``rows[i]``."""
        return replace(self, indices=rows[self.indices], provoking=rows[self.provoking])

    def assembled(self, k: int) -> Assembled:
        """Primitive k on its own."""
        return Assembled(self.kind, tuple(int(i) for i in self.indices[k]), int(self.provoking[k]),
                         self.split_free, bool(self.reset[k]))


def _primitives(kind: str, indices: np.ndarray, provoking: np.ndarray, split_free: bool = False,
                reset: np.ndarray | None = None) -> Primitives:
    indices = np.asarray(indices, np.int64)
    return Primitives(kind, indices, np.asarray(provoking, np.int64), split_free,
                      np.zeros(len(indices), bool) if reset is None else reset)


def assemble(mode: int, count: int) -> Primitives:
    """The primitives that ``count`` vertices form in ``mode``; incomplete ones are dropped."""
    def starts(first: int, last: int, step: int) -> np.ndarray:   # the first vertex of each
        return np.arange(first, max(last, first), step, dtype=np.int64)[:, None]

    if mode == enums.GL_POINTS:
        i = starts(0, count, 1)
        return _primitives("point", i, i[:, 0])
    if mode == enums.GL_LINES:
        i = starts(0, count - 1, 2)
        return _primitives("line", i + [0, 1], i[:, 0] + 1, reset=np.ones(len(i), bool))
    if mode in (enums.GL_LINE_STRIP, enums.GL_LINE_LOOP):
        i = starts(0, count - 1, 1)
        indices, provoking = i + [0, 1], i[:, 0] + 1
        if mode == enums.GL_LINE_LOOP and count >= 2:
            indices, provoking = np.vstack([indices, [[count - 1, 0]]]), np.append(provoking, 0)
        return _primitives("line", indices, provoking, reset=np.arange(len(indices)) == 0)
    if mode == enums.GL_TRIANGLES:
        i = starts(0, count - 2, 3)
        return _primitives("polygon", i + [0, 1, 2], i[:, 0] + 2)
    if mode == enums.GL_TRIANGLE_STRIP:
        # Every other triangle is wound backwards so that all keep the strip's orientation.
        i = starts(0, count - 2, 1)
        odd = i % 2 == 1
        return _primitives("polygon", np.where(odd, i + [1, 0, 2], i + [0, 1, 2]), i[:, 0] + 2)
    if mode == enums.GL_TRIANGLE_FAN:
        i = starts(0, count - 2, 1)
        return _primitives("polygon", np.hstack([np.zeros_like(i), i + 1, i + 2]), i[:, 0] + 2)
    if mode == enums.GL_QUADS:
        i = starts(0, count - 3, 4)
        return _primitives("polygon", i + [0, 1, 2, 3], i[:, 0] + 3, split_free=True)
    if mode == enums.GL_QUAD_STRIP:
        i = starts(0, count - 3, 2)
        return _primitives("polygon", i + [0, 1, 3, 2], i[:, 0] + 3, split_free=True)
    if mode == enums.GL_POLYGON:
        whole = np.arange(count)[None, :] if count >= 3 else np.empty((0, 3), np.int64)
        return _primitives("polygon", whole, np.zeros(len(whole)), split_free=count > 3)
    raise ValueError(f"assemble: mode {mode} is not a primitive mode")


def signed_areas(window_xy: np.ndarray) -> np.ndarray:
    """``signed_area`` of many polygons: window_xy (..., n, 2); returns (...)."""
    x, y = window_xy[..., 0], window_xy[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)


def area_errors(window_xy: np.ndarray, moved: np.ndarray) -> np.ndarray:
    """``area_error`` of many polygons: window_xy (..., n, 2), moved (..., n); returns (...)."""
    x, y = window_xy[..., 0], window_xy[..., 1]
    def roll(a: np.ndarray, shift: int) -> np.ndarray:
        return np.roll(a, shift, axis=-1)
    terms = np.sum(np.abs(x * roll(y, -1)) + np.abs(roll(x, -1) * y), axis=-1)
    spans = np.abs(roll(x, -1) - roll(x, 1)) + np.abs(roll(y, -1) - roll(y, 1))
    reach = np.sum(moved * spans, axis=-1) / 2 + np.sum(moved * roll(moved, -1), axis=-1)
    return x.shape[-1] * 2.0**-24 * terms + reach        # a is half the sum: half of 2n units


def facings(window: np.ndarray, slack: np.ndarray, clip: np.ndarray, usable: np.ndarray, indices: np.ndarray,
            ccw: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The facing tests of P polygons at once, from their vertices' arrays: window (N, 3) px,
    slack (N,) px how far an implementation's x and y of each vertex may sit from the model's
    (the ``moved`` of ``area_errors``), clip (N, 4) clip coordinates, usable (N,) bool; indices
    (P, n) each polygon's vertices.  Returns (P,) bool each: front by §2.14.1's signed area
    (counter-clockwise front where ``ccw``; ``signed_areas``), ambiguous where that area is
    within ``area_errors`` of 0 (an implementation may find it facing either way), covers where
    at least three consecutive corners differ in clip coordinates (fewer cover nothing), and
    usable where every vertex is.  The numba engine (``facing_kernel``) for n < 8 where numba
    imports, bitwise this one."""
    if numba_imports() and indices.shape[1] < 8:
        from . import facing_kernel

        return facing_kernel.facings(np.ascontiguousarray(window, np.float64), np.ascontiguousarray(slack, np.float64),
                                     np.ascontiguousarray(clip, np.float64), np.ascontiguousarray(usable, np.bool_),
                                     np.ascontiguousarray(indices, np.int64), ccw)
    corners = window[indices][..., :2]
    area = signed_areas(corners)
    with np.errstate(invalid="ignore"):
        ambiguous = np.abs(area) <= area_errors(corners, slack[indices])
    clipped = clip[indices]
    distinct = np.any(clipped != np.roll(clipped, 1, axis=1), axis=2)                      # (P, n): corner k vs k - 1
    covers = np.count_nonzero(distinct, axis=1) >= 3
    return (area > 0) if ccw else (area < 0), ambiguous, covers, usable[indices].all(axis=1)


def signed_area(window_xy: np.ndarray) -> float:
    """a = 1/2 sum x_i y_(i+1) - x_(i+1) y_i over a polygon's window coordinates (§3.5.1).

    window_xy: (n, 2).  Positive for counter-clockwise winding.
    """
    return float(signed_areas(window_xy))


def area_error(window_xy: np.ndarray, moved: np.ndarray) -> float:
    """How far an implementation's signed area (``signed_area``) of a polygon may lie from the
    model's: where |a| is no more than this, the polygon may face either way (§3.5.1).

    window_xy: (n, 2) px.  moved: (n,) px, how far each vertex's x and y may sit from the
    model's (the rounding of the vertex and viewport transforms, snapping).  The sum, evaluated
    in float32, is off by up to 2n units of 2^-24 of its terms' magnitudes; moving vertex i by
    e_i changes it by at most e_i (|x_(i+1) - x_(i-1)| + |y_(i+1) - y_(i-1)|) / 2, and two
    neighbours together by e_i e_(i+1) more.
    """
    return float(area_errors(window_xy, moved))


#: Turns smaller than this, relative to the edges' lengths, count as straight in ``is_convex``.
STRAIGHT = 1e-9


def is_convex(window_xy: np.ndarray) -> bool:
    """Whether a polygon's window coordinates (n, 2) form a convex polygon: every turn the
    same way (or straight) and one turn around in all.  §2.6.1: "Only convex polygons are
    guaranteed to be drawn correctly by the GL.  If a specified polygon is nonconvex when
    projected onto the window, then the rendered polygon need only lie within the convex hull
    of the projected vertices defining its boundary" (and the same rules apply to quads)."""
    edges = np.roll(window_xy, -1, axis=0) - window_xy
    edges = edges[np.any(edges != 0, axis=1)]            # a repeated vertex is no edge
    return len(edges) < 3 or bool(_convex_edges(edges))


def are_convex(window_xy: np.ndarray) -> np.ndarray:
    """``is_convex`` of many quads: window_xy (P, 4, 2); returns (P,) bool.  A quad with a vertex
    repeated has three edges or fewer left, a triangle or less: convex."""
    edges = np.roll(window_xy, -1, axis=1) - window_xy
    repeated = np.any(np.all(edges == 0, axis=2), axis=1)
    with np.errstate(invalid="ignore"):
        return repeated | _convex_edges(edges)


def _convex_edges(edges: np.ndarray) -> np.ndarray:
    """Whether the closed chains of edges (..., m, 2), none of length 0, turn one way only (or
    go straight), once around: (...) bool."""
    following = np.roll(edges, -1, axis=-2)
    cross = edges[..., 0] * following[..., 1] - edges[..., 1] * following[..., 0]
    lengths = np.hypot(edges[..., 0], edges[..., 1]) * np.hypot(following[..., 0], following[..., 1])
    turns = np.where(np.abs(cross) <= STRAIGHT * lengths, 0.0, np.sign(cross))
    one_way = ~(np.any(turns > 0, axis=-1) & np.any(turns < 0, axis=-1))
    heading = np.arctan2(edges[..., 1], edges[..., 0])
    turning = np.sum(np.angle(np.exp(1j * (np.roll(heading, -1, axis=-1) - heading))), axis=-1)
    return one_way & (np.abs(turning) < 3 * np.pi)        # 2 pi once around; a star winds 4 pi


def is_planar(clip: np.ndarray) -> bool:
    """Whether polygon vertices (n, 4) in homogeneous (clip) coordinates lie in one plane: the
    4-vectors span at most three dimensions (a projective map keeps planes), to 1e-7 of the
    largest singular value."""
    if len(clip) < 4 or not np.all(np.isfinite(clip)):
        return True
    singular = np.linalg.svd(clip, compute_uv=False)
    return bool(singular[3] <= 1e-7 * singular[0])

