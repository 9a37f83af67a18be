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

from ..kernel_math import maximum, minimum
from ..parallel import each, parts, ranges
from .coverage import MARGIN_CAP
from .rounding import FLOAT32_ROUNDOFF


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def window_error(coord: float) -> float:
    """``rounding.window_error``."""
    return 8 * FLOAT32_ROUNDOFF * (abs(coord) + 1.0)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def band_positions(x: Any, y: Any, moved: Any, p: int, exact_snapping: bool, bits: int, band_x: Any, band_y: Any,
                   error: Any) -> float:
    """``coverage.band_vertices`` of the polygon in row p of x, y, moved (P, n): fills row p of
    band_x, band_y, error (P, n) and returns the winding sign of its band_x, band_y, +1.0 or
    -1.0 (rows indexed in place: a row's view would cost two atomic reference counts)."""
    n = x.shape[1]
    step = 2.0**-bits
    if exact_snapping:
        for i in range(n):
            ex, ey = window_error(x[p, i]) + moved[p, i], window_error(y[p, i]) + moved[p, i]
            lo_x, hi_x = np.rint((x[p, i] - ex) / step), np.rint((x[p, i] + ex) / step)
            lo_y, hi_y = np.rint((y[p, i] - ey) / step), np.rint((y[p, i] + ey) / step)
            band_x[p, i], band_y[p, i] = (lo_x + hi_x) * (step / 2), (lo_y + hi_y) * (step / 2)
            error[p, i] = maximum((hi_x - lo_x) * (step / 2), (hi_y - lo_y) * (step / 2))
    else:
        largest_x, largest_y = abs(x[p, 0]), abs(y[p, 0])
        for i in range(1, n):
            largest_x, largest_y = maximum(largest_x, abs(x[p, i])), maximum(largest_y, abs(y[p, i]))
        shared = 2.0 ** -(bits + 1) + window_error(maximum(largest_x, largest_y))
        for i in range(n):
            band_x[p, i], band_y[p, i], error[p, i] = x[p, i], y[p, i], shared + moved[p, i]
    area = 0.0                           # numpy's sum of fewer than 8 terms: in order, from 0
    for i in range(n):
        j = (i + 1) % n
        area += band_x[p, i] * band_y[p, j] - band_x[p, j] * band_y[p, i]
    return -1.0 if area < 0 else 1.0


@numba.njit(cache=True, nogil=True, error_model="numpy")
def polygon_setup(x: Any, y: Any, moved: Any, exact_snapping: bool, bits: int, width: int, height: int, sx: Any,
                  sy: Any, band_x: Any, band_y: Any, error: Any, sign: Any, first_x: Any, first_y: Any, last_x: Any,
                  last_y: Any) -> None:
    """What ``polygon_cells`` takes of P convex polygons x, y, moved (P, n), n < 8, as
    ``coverage.polygon_cells`` computes it: fills sx, sy (P, n) int64 (``snapped_counter_clockwise``),
    band_x, band_y, error (P, n) and sign (P,) (``band_vertices``), and first_x ... last_y (P,)
    int64 each polygon's cells, inclusive, inside the buffer."""
    count, n = x.shape
    scale = 2.0**bits
    for p in range(count):
        area = 0
        for k in range(n):
            sx[p, k] = np.int64(np.rint(np.float64(np.float32(x[p, k])) * scale))
            sy[p, k] = np.int64(np.rint(np.float64(np.float32(y[p, k])) * scale))
        for k in range(n):
            j = (k + 1) % n
            area += sx[p, k] * sy[p, j] - sx[p, j] * sy[p, k]
        if area < 0:                     # counter-clockwise: the vertices reversed
            for k in range(n // 2):
                j = n - 1 - k
                sx[p, k], sx[p, j] = sx[p, j], sx[p, k]
                sy[p, k], sy[p, j] = sy[p, j], sy[p, k]
        sign[p] = band_positions(x, y, moved, p, exact_snapping, bits, band_x, band_y, error)
        reach = maximum(abs(band_x[p, 0] - x[p, 0]), abs(band_y[p, 0] - y[p, 0])) + error[p, 0]
        low_x, low_y, high_x, high_y = x[p, 0], y[p, 0], x[p, 0], y[p, 0]
        for k in range(1, n):
            reach = maximum(reach, maximum(abs(band_x[p, k] - x[p, k]), abs(band_y[p, k] - y[p, k])) + error[p, k])
            low_x, low_y = minimum(low_x, x[p, k]), minimum(low_y, y[p, k])
            high_x, high_y = maximum(high_x, x[p, k]), maximum(high_y, y[p, k])
        if not reach <= MARGIN_CAP:      # NaN too
            reach = MARGIN_CAP
        first_x[p] = max(np.int64(np.ceil(low_x - reach - 0.5)), 0)
        first_y[p] = max(np.int64(np.ceil(low_y - reach - 0.5)), 0)
        last_x[p] = min(np.int64(np.floor(high_x + reach - 0.5)), width - 1)
        last_y[p] = min(np.int64(np.floor(high_y + reach - 0.5)), height - 1)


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


#: The fewest cells (pixel centres tested) worth a thread of their own.
THREAD_MINIMUM = 16384
#: The fewest polygons whose setup (``polygon_setup``) is worth a thread of their own.
SETUP_MINIMUM = 2048


def run(x: np.ndarray, y: np.ndarray, moved: np.ndarray, exact_snapping: bool, bits: int, width: int, height: int,
        bounds: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``coverage.polygon_cells`` of polygons x, y, moved (P, n), n < 8, by ``polygon_setup`` (the
    polygons cut into ranges of about as many each) and ``polygon_cells`` (into ranges of about as
    many cells each) on the threads (``parallel.each``), their cells joined in polygon order: (polygon, x, y, covered, certain,
    single), each (F,)."""
    x, y, moved = (np.ascontiguousarray(a, np.float64) for a in (x, y, moved))
    count, n = x.shape
    sx, sy = np.empty((count, n), np.int64), np.empty((count, n), np.int64)
    band_x, band_y, error, sign = np.empty((count, n)), np.empty((count, n)), np.empty((count, n)), np.empty(count)
    first_x, first_y, last_x, last_y = (np.empty(count, np.int64) for _ in range(4))
    def setup(begin: int, end: int) -> None:        # each range of polygons fills its own rows
        part = slice(begin, end)
        polygon_setup(x[part], y[part], moved[part], exact_snapping, bits, width, height, sx[part], sy[part],
                      band_x[part], band_y[part], error[part], sign[part], first_x[part], first_y[part], last_x[part],
                      last_y[part])

    each(setup, ranges(count, SETUP_MINIMUM))
    cells = np.cumsum(np.maximum(last_x - first_x + 1, 0) * np.maximum(last_y - first_y + 1, 0))
    total = int(cells[-1]) if count else 0
    # Each range ends at the first polygon past its share of the cells.
    share = parts(total, THREAD_MINIMUM)
    ends = [int(np.searchsorted(cells, total * k // share, side="right")) for k in range(1, share)] + [count]
    cut = list(zip([0, *ends[:-1]], ends))

    def cells_of(begin: int, end: int) -> tuple[np.ndarray, ...]:
        size = int(cells[end - 1] - (cells[begin - 1] if begin else 0)) if end > begin else 0
        polygon, cell_x, cell_y, single = (np.empty(size, np.int64) for _ in range(4))
        covered, certain = np.empty(size, np.bool_), np.empty(size, np.bool_)
        part = slice(begin, end)
        found = polygon_cells(sx[part], sy[part], bits, band_x[part], band_y[part], x[part], y[part], error[part],
                              sign[part], first_x[part], first_y[part], last_x[part], last_y[part], bounds,
                              polygon, cell_x, cell_y, covered, certain, single)
        return (polygon[:found] + begin, cell_x[:found], cell_y[:found], covered[:found], certain[:found],
                single[:found])

    found = each(cells_of, cut)
    return tuple(np.concatenate(arrays) for arrays in zip(*found)) if len(found) > 1 else found[0]  # type: ignore[return-value]
