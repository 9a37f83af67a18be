"""Coverage (§3.5.1): which pixel centres a convex polygon covers under the predicted rasterizer's
snapping and fill rule, and which some conforming rasterizer may cover (the band about each edge,
docs/BOUNDS.md, "Coverage"); numba's engine of both is ``coverage_kernel``."""

from __future__ import annotations

import numpy as np

from ..tiers import numba_imports
from .profiles import Rasterizer
from .rounding import position_error, snap_to_subpixel, snapped_positions

#: The largest reach (px) about a polygon whose centres are tested: any more passes every
#: buffer's edge (and a reach of NaN, from a vertex error of NaN, is taken as it).
MARGIN_CAP = 2.0**24


def fill_rule(edge: np.ndarray, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """§3.5.1 leaves open which pixel centres on an edge a polygon owns; this is llvmpipe's rule.

    For a counter-clockwise polygon in GL window coordinates (y up) a centre exactly on an edge
    belongs to it where the edge is a left edge (going down, dy < 0) or a bottom edge
    (horizontal, going right).  An edge of length zero (a vertex repeated, as clipping at a corner
    makes) bounds nothing.  edge: exact integer edge-function values at the centres; dx, dy: the
    edge's direction, broadcastable.  Returns bool, True where the centre is inside.
    """
    return (edge > 0) | ((edge == 0) & ((dy < 0) | ((dy == 0) & (dx >= 0))))



def polygon_cells(rasterizer: Rasterizer, x: np.ndarray, y: np.ndarray, moved: np.ndarray, width: int, height: int,
                  bounds: bool) -> tuple[np.ndarray, ...]:
    """The pixels of a width x height buffer whose centres ``covered_by_rasterizer`` says convex
    polygons x, y (P, n) cover or, with ``bounds``, ``coverage_band`` says some rasterizer may
    cover; moved (P, n) the vertices' ``RasterPrimitive.position_error``.

    The centres tested are those within r of each polygon's bounding box, r the farthest any of
    its vertices may sit from its exact position (``band_vertices``): the polygon a rasterizer
    draws has its vertices there, so it lies in the box widened by r (the band's edge tests
    alone reach further near a sharp vertex, docs/BOUNDS.md, "Coverage").  Returns polygon, x, y (F,) int64
    in (polygon, y, x) order, covered and certain (F,) bool and single (F,) int64
    (``coverage_band``'s); without ``bounds`` certain is covered and single -1.  The numba
    engine (``coverage_kernel``) for polygons of fewer than 8 vertices where numba imports,
    bitwise the numpy one (whose sums of 8 terms or more numpy takes pairwise).
    """
    if numba_imports() and x.shape[1] < 8:
        from . import coverage_kernel

        return coverage_kernel.run(x, y, moved, rasterizer.exact_snapping, rasterizer.subpixel_bits, width, height,
                                   bounds)
    band_x, band_y, error, sign = band_vertices(rasterizer, x, y, moved)
    reach = np.fmin((np.maximum(np.abs(band_x - x), np.abs(band_y - y)) + error).max(axis=1), MARGIN_CAP)[:, None]
    xy = np.stack([x, y], axis=-1)                                                           # (P, n, 2)
    first = np.maximum(np.ceil(xy.min(axis=1) - reach - 0.5).astype(np.int64), 0)           # (P, 2)
    last = np.minimum(np.floor(xy.max(axis=1) + reach - 0.5).astype(np.int64), [width - 1, height - 1])
    # The numpy engine: (P, H, W) arrays for the polygons of each box size (a power of two).
    size = np.maximum(4, 2 ** np.ceil(np.log2(np.maximum(last - first + 1, 1).max(axis=1))).astype(np.int64))
    parts = [_cells_of(rasterizer, x[rows], y[rows], moved[rows], first[rows], last[rows], int(side), bounds, rows)
             for side in np.unique(size) for rows in [np.flatnonzero(size == side)]]
    cells = [np.concatenate(arrays) for arrays in zip(*parts)]
    order = np.argsort(cells[0], kind="stable")
    return tuple(a[order] for a in cells)


def _cells_of(rasterizer: Rasterizer, x: np.ndarray, y: np.ndarray, moved: np.ndarray, first: np.ndarray,
              last: np.ndarray, side: int, bounds: bool, rows: np.ndarray) -> tuple[np.ndarray, ...]:
    """``polygon_cells`` of polygons ``rows`` whose cells fit in a square of ``side`` px, by
    numpy over (P, side, side)."""
    px = first[:, 0, None, None] + np.arange(side)[None, None, :] + np.zeros((1, side, 1), np.int64)  # (P, H, W)
    py = first[:, 1, None, None] + np.arange(side)[None, :, None] + np.zeros((1, 1, side), np.int64)
    in_range = (px <= last[:, 0, None, None]) & (py <= last[:, 1, None, None])
    covered = covered_by_rasterizer(rasterizer, x, y, px, py)
    if bounds:
        edges = np.arange(x.shape[1]), (np.arange(x.shape[1]) + 1) % x.shape[1]
        maybe, certain, single = coverage_band(rasterizer, x[:, None, None], y[:, None, None], moved[:, None, None],
                                               px + 0.5, py + 0.5, *edges)
    else:
        maybe, certain, single = covered, covered, np.full(covered.shape, -1)
    p, r, c = np.nonzero(in_range & (maybe | covered))
    return rows[p], px[p, r, c], py[p, r, c], covered[p, r, c], certain[p, r, c], single[p, r, c]


def snapped_counter_clockwise(rasterizer: Rasterizer, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """llvmpipe's snapped vertices of polygons x, y (P, n), counter-clockwise: sx, sy (P, n)
    int64 in units of 2^-bits px, and twice each one's signed area before reordering (P,)."""
    bits = rasterizer.subpixel_bits
    sx, sy = snap_to_subpixel(x, bits), snap_to_subpixel(y, bits)
    area = np.sum(sx * np.roll(sy, -1, axis=1) - np.roll(sx, -1, axis=1) * sy, axis=1)
    ccw = np.where(area[:, None] < 0, np.flip(np.arange(x.shape[1])), np.arange(x.shape[1]))  # (P, n)
    return np.take_along_axis(sx, ccw, axis=1), np.take_along_axis(sy, ccw, axis=1), area


def covered_by_rasterizer(rasterizer: Rasterizer, x: np.ndarray, y: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """§3.5.1 point sampling at pixel centres: the prediction, with the profile's snapping and llvmpipe's fill rule.

    x, y: (P, n) window coordinates of convex polygons; px, py: (P, H, W) pixel indices.
    Exact integer edge functions in units of 2^-bits px.  Returns (P, H, W) bool.
    """
    bits = rasterizer.subpixel_bits
    sx, sy, area = snapped_counter_clockwise(rasterizer, x, y)
    cx = (px << bits) + (1 << (bits - 1))
    cy = (py << bits) + (1 << (bits - 1))
    inside = np.broadcast_to((area != 0)[:, None, None], px.shape).copy()
    for k in range(x.shape[1]):
        ax, ay = sx[:, k, None, None], sy[:, k, None, None]
        bx, by = np.roll(sx, -1, axis=1)[:, k, None, None], np.roll(sy, -1, axis=1)[:, k, None, None]
        edge = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
        inside &= fill_rule(edge, bx - ax, by - ay)
    return inside


def band_vertices(rasterizer: Rasterizer, x: np.ndarray, y: np.ndarray, moved: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The positions (..., n) about which each vertex of polygons x, y (..., n) may sit, and
    within what error e (..., n) (``snapped_positions`` under exact snapping,
    ``position_error`` of the exact one otherwise; ``moved`` the vertex transform's), and
    each polygon's winding sign (...) of those positions, +1 or -1."""
    bits = rasterizer.subpixel_bits
    if rasterizer.exact_snapping:
        (x, error_x), (y, error_y) = snapped_positions(x, moved, bits), snapped_positions(y, moved, bits)
        error = np.maximum(error_x, error_y)
    else:
        magnitude = np.maximum(np.abs(x).max(axis=-1), np.abs(y).max(axis=-1))
        error = position_error(magnitude, bits)[..., None] + moved
    area = np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)
    return x, y, error, np.where(area < 0, -1.0, 1.0)


def coverage_band(
    rasterizer: Rasterizer, x: np.ndarray, y: np.ndarray, moved: np.ndarray, cx: np.ndarray, cy: np.ndarray, start: np.ndarray,
    end: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Which centres some conforming rasterizer may cover (maybe) and every one covers (certain).

    x, y: (..., n) exact window coordinates of convex polygons; moved: (..., n) their
    ``RasterPrimitive.position_error``; cx, cy: centres, broadcastable against ``x[..., 0]``;
    start, end: (E,) vertex indices of the edges to test.  Each vertex
    may sit anywhere within e of a position (``snapped_positions`` under exact snapping,
    ``position_error`` of the exact one otherwise); an edge function then moves by at most
    ``e_a |p - b|_1 + e_b |p - a|_1 + 2 e_a e_b`` (docs/BOUNDS.md, "Coverage").  With e = 0
    (the usual case under exact snapping) only a centre exactly on an edge is uncertain.
    Returns (maybe, certain), bool, and single, int64: the index k of the one edge
    (start[k], end[k]) a maybe-centre is uncertain of, -1 where it is certain or uncertain
    of several; all of the broadcast shape.
    """
    exact_x, exact_y = x, y
    x, y, error, sign = band_vertices(rasterizer, x, y, moved)
    maybe = np.ones(np.broadcast_shapes(cx.shape, x.shape[:-1]), bool)
    certain = maybe.copy()
    single = np.full(maybe.shape, -1, np.int64)
    unsure_count = np.zeros(maybe.shape, np.int64)
    for k, (a, b) in enumerate(zip(start, end)):
        ax, ay, bx, by = x[..., a], y[..., a], x[..., b], y[..., b]
        ea, eb = error[..., a], error[..., b]
        edge = sign * ((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))
        band = ea * (np.abs(cx - bx) + np.abs(cy - by)) + eb * (np.abs(cx - ax) + np.abs(cy - ay)) + 2 * ea * eb
        # An edge whose ends every implementation puts at one place bounds nothing: both snap
        # to one grid point surely (e = 0), or the program repeated the vertex (the same
        # window coordinates and error: the same vertex in every implementation).
        repeated = (exact_x[..., a] == exact_x[..., b]) & (exact_y[..., a] == exact_y[..., b]) & (ea == eb)
        point = (ax == bx) & (ay == by) & (((ea == 0) & (eb == 0)) | repeated)
        inside, sure = (edge >= -band) | point, (edge > band) | point
        maybe &= inside
        certain &= sure
        unsure = inside & ~sure
        single = np.where(unsure, k, single)
        unsure_count += unsure
    return maybe, certain, np.where(maybe & (unsure_count == 1), single, -1)
