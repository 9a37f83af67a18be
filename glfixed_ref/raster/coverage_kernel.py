"""The numba engine of the rasterizer's coverage: ``coverage.polygon_cells``'s two coverage tests
over every polygon's cells, in one pass of loops instead of array expressions over (P, H, W),
writing only the cells it keeps.

The arithmetic is ``coverage.py``'s, operation for operation and in the same order, in IEEE double
precision without contraction or reassociation (``fastmath`` off); a term that depends only on a
polygon, a row or a column is computed once for it, which changes no result.  So every answer is
bitwise the numpy path's (``tests/test_raster.py`` compares the two on random and degenerate
polygons):

- llvmpipe's coverage (``coverage.covered_by_rasterizer``): exact integer edge functions of
  the snapped vertices, counter-clockwise, at the centres, and ``fill_rule``;
- the band (``coverage.coverage_band``): each edge function of the vertices within e of
  their positions, which the caller has already snapped (exact snapping) or not, is ``maybe``
  where it is at least ``-band``, ``certain`` above ``band``; an edge whose two ends every
  implementation puts at one place bounds nothing.

Imported only where numba imports (``tiers.numba_imports``); without it ``coverage.py`` evaluates the
same tests with numpy.  Module-level and cached on disk (``cache=True``), closing over nothing.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np


@numba.njit(cache=True, nogil=True, error_model="numpy")
def polygon_cells(sx: Any, sy: Any, bits: int, x: Any, y: Any, exact_x: Any, exact_y: Any, error: Any, sign: Any,
                  first_x: Any, first_y: Any, last_x: Any, last_y: Any, bounds: bool, polygon: Any, cell_x: Any,
                  cell_y: Any, covered: Any, certain: Any, single: Any) -> int:
    """The cells of P convex n-gons that llvmpipe's rule covers or (with ``bounds``) some
    rasterizer may cover, written in (polygon, y, x) order into polygon, cell_x, cell_y (F,)
    int64, covered, certain (F,) bool and single (F,) int64; returns F.

    sx, sy: (P, n) int64 snapped vertices, counter-clockwise (``bits`` sub-pixel bits); x, y:
    (P, n) float64 the band's vertex positions, error (P, n) their error, exact_x, exact_y (P, n)
    the exact window coordinates, sign (P,) +1 or -1 for the winding of x, y (``coverage_band``'s
    arguments, edges k to k + 1); first_x ... last_y (P,) int64 each polygon's cells, inclusive.
    Without ``bounds`` certain is covered and single -1."""
    count, n = x.shape
    half = 1 << (bits - 1)
    dx, dy = np.empty(n, np.int64), np.empty(n, np.int64)
    row_edge = np.empty(n, np.int64)
    ex, ey, row_term = np.empty(n), np.empty(n), np.empty(n)
    row_abs_a, row_abs_b = np.empty(n), np.empty(n)
    point = np.empty(n, np.bool_)
    out = 0
    for p in range(count):
        area = 0
        for k in range(n):
            j = (k + 1) % n
            area += sx[p, k] * sy[p, j] - sx[p, j] * sy[p, k]
            dx[k], dy[k] = sx[p, j] - sx[p, k], sy[p, j] - sy[p, k]
            ex[k], ey[k] = x[p, j] - x[p, k], y[p, j] - y[p, k]
            ea, eb = error[p, k], error[p, j]
            repeated = (exact_x[p, k] == exact_x[p, j]) & (exact_y[p, k] == exact_y[p, j]) & (ea == eb)
            point[k] = (x[p, k] == x[p, j]) & (y[p, k] == y[p, j]) & (((ea == 0) & (eb == 0)) | repeated)
        for py in range(first_y[p], last_y[p] + 1):
            cy_fixed = (py << bits) + half
            cy = py + 0.5
            for k in range(n):
                j = (k + 1) % n
                row_edge[k] = dx[k] * (cy_fixed - sy[p, k])
                row_term[k] = ex[k] * (cy - y[p, k])
                row_abs_a[k] = abs(cy - y[p, k])
                row_abs_b[k] = abs(cy - y[p, j])
            for px in range(first_x[p], last_x[p] + 1):
                cx_fixed = (px << bits) + half
                cx = px + 0.5
                inside = area != 0
                for k in range(n):
                    edge = row_edge[k] - dy[k] * (cx_fixed - sx[p, k])
                    inside &= (edge > 0) | ((edge == 0) & ((dy[k] < 0) | ((dy[k] == 0) & (dx[k] >= 0))))
                if not bounds:
                    if inside:
                        polygon[out], cell_x[out], cell_y[out] = p, px, py
                        covered[out], certain[out], single[out] = True, True, -1
                        out += 1
                    continue
                is_maybe, is_certain, edge_of, unsure_count = True, True, -1, 0
                for k in range(n):
                    j = (k + 1) % n
                    ea, eb = error[p, k], error[p, j]
                    edge = sign[p] * (row_term[k] - ey[k] * (cx - x[p, k]))
                    band = ea * (abs(cx - x[p, j]) + row_abs_b[k]) + eb * (abs(cx - x[p, k]) + row_abs_a[k]) + 2 * ea * eb
                    within, sure = (edge >= -band) | point[k], (edge > band) | point[k]
                    is_maybe &= within
                    is_certain &= sure
                    if within and not sure:
                        edge_of = k
                        unsure_count += 1
                if is_maybe or inside:
                    polygon[out], cell_x[out], cell_y[out] = p, px, py
                    covered[out], certain[out] = inside, is_certain
                    single[out] = edge_of if is_maybe and unsure_count == 1 else -1
                    out += 1
    return out


def run(sx: np.ndarray, sy: np.ndarray, bits: int, x: np.ndarray, y: np.ndarray, exact_x: np.ndarray,
        exact_y: np.ndarray, error: np.ndarray, sign: np.ndarray, first_x: np.ndarray, first_y: np.ndarray,
        last_x: np.ndarray, last_y: np.ndarray, bounds: bool
        ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``polygon_cells`` into new arrays: (polygon, x, y, covered, certain, single), each (F,)."""
    cells = int(np.sum(np.maximum(last_x - first_x + 1, 0) * np.maximum(last_y - first_y + 1, 0)))
    polygon, cell_x, cell_y, single = (np.empty(cells, np.int64) for _ in range(4))
    covered, certain = np.empty(cells, np.bool_), np.empty(cells, np.bool_)
    x, y, exact_x, exact_y, error, sign = (np.ascontiguousarray(a, np.float64)
                                           for a in (x, y, exact_x, exact_y, error, sign))
    first_x, first_y, last_x, last_y = (np.ascontiguousarray(a, np.int64) for a in (first_x, first_y, last_x, last_y))
    count = polygon_cells(np.ascontiguousarray(sx, np.int64), np.ascontiguousarray(sy, np.int64), bits,
                          x, y, exact_x, exact_y, error, sign, first_x, first_y, last_x, last_y, bounds,
                          polygon, cell_x, cell_y, covered, certain, single)
    return tuple(a[:count] for a in (polygon, cell_x, cell_y, covered, certain, single))  # type: ignore[return-value]
