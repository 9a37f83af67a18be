"""The numba engine of interpolation: ``interpolation.candidate_values`` for Gouraud-shaded
fragments, in one pass of loops over (fragment, candidate triangle) instead of array expressions
over (F, T, 3, 4).

The arithmetic is ``interpolation.py``'s (and the ``coverage_band`` it calls), operation for
operation and in the same order, in IEEE double precision without contraction or reassociation
(``fastmath`` off): sums of three terms are taken in the order the numpy path writes them, and
``np.minimum``, ``np.maximum`` and ``np.argmax`` keep numpy's NaN rules.  So every answer is
bitwise the numpy path's (``tests/test_raster.py`` compares the two).

Imported only where numba imports (``tiers.numba_imports``).  Module-level and cached on disk
(``cache=True``), closing over nothing.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

from ..kernel_math import maximum, minimum
from .coverage_kernel import band_positions
from .depth import DEPTH_MAX
from .fragments import SPLIT, TIE, VERTEX
from .rounding import CONSTANT_ROUNDINGS, FLOAT32_ROUNDOFF, PLANE_ROUNDINGS

#: The fewest fragments worth a thread of their own.
THREAD_MINIMUM = 4096


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _plane(tx: Any, ty: Any, moved_max: float, v0: float, v1: float, v2: float, plane: Any) -> None:
    """What ``interpolation._plane_error`` of one channel of one triangle (values v0, v1, v2)
    takes of the triangle alone: fills plane (4,) with its |v0|, gx, gy and the moved vertices'
    term ``2 (gx + gy) moved_max`` (``_plane_error`` adds the centre's part)."""
    x0, y0 = tx[0], ty[0]
    dx1, dy1 = tx[1] - x0, ty[1] - y0
    dx2, dy2 = tx[2] - x0, ty[2] - y0
    det = abs(dx1 * dy2 - dx2 * dy1)
    scale = 1.0 / det if det != 0 else 0.0
    dv1, dv2 = v1 - v0, v2 - v0
    gx = (abs(dv1 * dy2) + abs(dv2 * dy1)) * scale
    gy = (abs(dv1 * dx2) + abs(dv2 * dx1)) * scale
    plane[0], plane[1], plane[2], plane[3] = abs(v0), gx, gy, 2 * (gx + gy) * moved_max


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _plane_error(plane: Any, x0: float, y0: float, cx: float, cy: float) -> float:
    """``interpolation._plane_error`` at the centre cx, cy of the plane ``_plane`` filled, of a
    triangle whose first vertex is x0, y0."""
    magnitude = plane[0] + plane[1] * (abs(cx) + abs(x0)) + plane[2] * (abs(cy) + abs(y0))
    return PLANE_ROUNDINGS * FLOAT32_ROUNDOFF * magnitude + plane[3]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _byte(value: float) -> np.uint8:
    """A float in [0, 255] (or NaN, which numpy's cast makes 0) as numpy's astype(uint8) gives it."""
    return np.uint8(0) if value != value else np.uint8(value)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _bound_byte(value: float, error: float, sign: float) -> np.uint8:
    """One end of ``rounding.rgba8_bounds``: rint(clip(value * 255 + sign * error * 255, 0, 255))."""
    scaled = value * 255.0 - error * 255.0 if sign < 0 else value * 255.0 + error * 255.0
    return _byte(np.rint(minimum(maximum(scaled, 0.0), 255.0)))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def interpolate_fragments(x: Any, y: Any, z: Any, clip_w: Any, moved: Any, color: Any, of: Any, triples: Any,
                          fan: Any, cx: Any, cy: Any, bounds: bool, exact_snapping: bool, bits: int, out_color: Any,
                          out_lo: Any, out_hi: Any, reasons: Any, out_depth: Any, depth_lo: Any, depth_hi: Any,
                          out_depth_err: Any) -> None:
    """``interpolation.interpolate`` of F fragments without per-pixel shading: x, y, z, clip_w,
    moved (P, n) and color (P, n, 3, 4) the polygons', of (F,) int64 each fragment's polygon,
    triples (T, 3) int64, fan (T,) bool, cx, cy (F,); fills its results: out_color, out_lo,
    out_hi (F, 4) uint8, reasons (F,) uint8, out_depth, depth_lo, depth_hi, out_depth_err (F,)
    float64.  Each candidate's values are ``interpolation.candidate_values``'."""
    count, candidates, n = len(cx), len(triples), x.shape[1]
    value, low, high, error = (np.empty((candidates, 4)), np.empty((candidates, 4)), np.empty((candidates, 4)),
                               np.empty((candidates, 4)))
    depth, depth_err, accepted = np.empty(candidates), np.empty(candidates), np.empty(candidates, np.bool_)
    distance, over_w, mu, lam = np.empty(candidates), np.empty(3), np.empty(3), np.empty(3)
    # What depends on the polygon and candidate triangle alone, kept while the fragments are of
    # one polygon (``coverage.polygon_cells`` gives them polygon after polygon).
    constant = np.empty(4, np.bool_)
    tx, ty, tz, tw, tm = (np.empty((candidates, 3)), np.empty((candidates, 3)), np.empty((candidates, 3)),
                          np.empty((candidates, 3)), np.empty((candidates, 3)))
    bx, by, be, point = np.empty((candidates, 3)), np.empty((candidates, 3)), np.empty((candidates, 3)), \
        np.empty((candidates, 3), np.bool_)
    area, sign, moved_max, opposite = np.empty(candidates), np.empty(candidates), np.empty(candidates), \
        np.empty((candidates, 3))
    planes = np.empty((candidates, 6, 4))     # 1/w, then c/w of each channel, then z
    current = -1
    for f in range(count):
        ccx, ccy, g = cx[f], cy[f], of[f]
        if g != current:
            current = g
            for c in range(4):       # a channel equal at every vertex, in the colour and both bounds
                constant[c] = True
                for s in range(3):
                    for v in range(n):
                        constant[c] &= color[g, v, s, c] == color[g, 0, 0, c]
            for t in range(candidates):
                for i in range(3):
                    v = triples[t, i]
                    tx[t, i], ty[t, i], tz[t, i], tw[t, i], tm[t, i] = x[g, v], y[g, v], z[g, v], clip_w[g, v], \
                        moved[g, v]
                area[t] = (tx[t, 1] - tx[t, 0]) * (ty[t, 2] - ty[t, 0]) - (tx[t, 2] - tx[t, 0]) * (ty[t, 1] - ty[t, 0])
                if bounds:
                    sign[t] = band_positions(tx, ty, tm, t, exact_snapping, bits, bx, by, be)
                    for i in range(3):
                        a, b = (i + 1) % 3, (i + 2) % 3
                        repeated = (tx[t, a] == tx[t, b]) & (ty[t, a] == ty[t, b]) & (be[t, a] == be[t, b])
                        point[t, i] = (bx[t, a] == bx[t, b]) & (by[t, a] == by[t, b]) & (
                            ((be[t, a] == 0) & (be[t, b] == 0)) | repeated)
                for i in range(3):
                    j, k = (i + 1) % 3, (i + 2) % 3
                    opposite[t, i] = np.hypot(tx[t, j] - tx[t, k], ty[t, j] - ty[t, k])
                moved_max[t] = maximum(maximum(tm[t, 0], tm[t, 1]), tm[t, 2])
                _plane(tx[t], ty[t], moved_max[t], 1.0 / tw[t, 0], 1.0 / tw[t, 1], 1.0 / tw[t, 2], planes[t, 0])
                for c in range(4):
                    if not constant[c]:
                        v0, v1, v2 = triples[t, 0], triples[t, 1], triples[t, 2]
                        _plane(tx[t], ty[t], moved_max[t], color[g, v0, 0, c] / tw[t, 0],
                               color[g, v1, 0, c] / tw[t, 1], color[g, v2, 0, c] / tw[t, 2], planes[t, 1 + c])
                _plane(tx[t], ty[t], moved_max[t], tz[t, 0], tz[t, 1], tz[t, 2], planes[t, 5])
        for t in range(candidates):
            nondegenerate = area[t] != 0
            safe_area = area[t] if nondegenerate else 1.0
            for i in range(3):
                j, k = (i + 1) % 3, (i + 2) % 3
                lam[i] = ((tx[t, j] - ccx) * (ty[t, k] - ccy) - (tx[t, k] - ccx) * (ty[t, j] - ccy)) / safe_area
                if not nondegenerate:
                    lam[i] = 0.0
            maybe = False
            if bounds:           # coverage_band's maybe of the triangle's edges (1, 2), (2, 0), (0, 1)
                maybe = True
                for i in range(3):
                    a, b = (i + 1) % 3, (i + 2) % 3
                    ax, ay, qx, qy, ea, eb = bx[t, a], by[t, a], bx[t, b], by[t, b], be[t, a], be[t, b]
                    edge = sign[t] * ((qx - ax) * (ccy - ay) - (qy - ay) * (ccx - ax))
                    band = ea * (abs(ccx - qx) + abs(ccy - qy)) + eb * (abs(ccx - ax) + abs(ccy - ay)) + 2 * ea * eb
                    maybe &= (edge >= -band) | point[t, i]
            accepted[t] = maybe and nondegenerate
            if nondegenerate:
                nearest = np.inf
                for i in range(3):
                    d = lam[i] * abs(area[t]) / (opposite[t, i] if opposite[t, i] > 0 else 1.0)
                    nearest = d if i == 0 else minimum(nearest, d)
                distance[t] = nearest
            else:
                distance[t] = -np.inf
            for i in range(3):
                over_w[i] = lam[i] / tw[t, i]
            denominator = (over_w[0] + over_w[1]) + over_w[2]
            for i in range(3):
                mu[i] = over_w[i] / (denominator if denominator != 0 else 1.0)
            x0, y0 = tx[t, 0], ty[t, 0]
            denominator_err = _plane_error(planes[t, 0], x0, y0, ccx, ccy)
            p0, p1, p2 = maximum(mu[0], 0.0), maximum(mu[1], 0.0), maximum(mu[2], 0.0)
            n0, n1, n2 = minimum(mu[0], 0.0), minimum(mu[1], 0.0), minimum(mu[2], 0.0)
            for c in range(4):
                v0, v1, v2 = triples[t, 0], triples[t, 1], triples[t, 2]
                c0, c1, c2 = color[g, v0, 0, c], color[g, v1, 0, c], color[g, v2, 0, c]
                lo0, lo1, lo2 = color[g, v0, 1, c], color[g, v1, 1, c], color[g, v2, 1, c]
                hi0, hi1, hi2 = color[g, v0, 2, c], color[g, v1, 2, c], color[g, v2, 2, c]
                exact = (mu[0] * c0 + mu[1] * c1) + mu[2] * c2
                value[t, c] = exact
                low[t, c] = ((p0 * lo0 + p1 * lo1) + p2 * lo2) + ((n0 * hi0 + n1 * hi1) + n2 * hi2)
                high[t, c] = ((p0 * hi0 + p1 * hi1) + p2 * hi2) + ((n0 * lo0 + n1 * lo1) + n2 * lo2)
                if constant[c]:
                    error[t, c] = CONSTANT_ROUNDINGS * FLOAT32_ROUNDOFF * abs(exact)
                else:
                    numerator_err = _plane_error(planes[t, 1 + c], x0, y0, ccx, ccy)
                    error[t, c] = (numerator_err + abs(exact) * denominator_err) / (
                        abs(denominator) if denominator != 0 else 1.0) + 2 * FLOAT32_ROUNDOFF * abs(exact)
            depth[t] = ((lam[0] * tz[t, 0] + lam[2] * tz[t, 2]) + lam[1] * tz[t, 1]) * DEPTH_MAX
            depth_err[t] = _plane_error(planes[t, 5], x0, y0, ccx, ccy) * DEPTH_MAX
        chosen, top = 0, -np.inf
        for t in range(candidates):
            d = distance[t] if fan[t] else -np.inf
            if t == 0 or d > top or (d != d and top == top):
                chosen, top = t, d
        accepted[chosen] = True
        exact_wide, vertex_wide, split_wide = False, False, False
        for c in range(4):
            chosen_value, chosen_error = value[chosen, c], error[chosen, c]
            scaled = minimum(maximum(np.float32(minimum(maximum(chosen_value, 0.0), 1.0)), np.float32(0)),
                             np.float32(1)) * np.float32(255)
            predicted = _byte(np.rint(scaled))
            exact_lo, exact_hi = _bound_byte(chosen_value, chosen_error, -1.0), _bound_byte(chosen_value, chosen_error, 1.0)
            own_lo = _bound_byte(low[chosen, c], chosen_error, -1.0)
            own_hi = _bound_byte(high[chosen, c], chosen_error, 1.0)
            lowest, highest, largest = np.inf, -np.inf, 0.0
            for t in range(candidates):
                if accepted[t]:
                    lowest, highest = minimum(lowest, low[t, c]), maximum(highest, high[t, c])
                    largest = maximum(largest, error[t, c])
            split_lo, split_hi = _bound_byte(lowest, largest, -1.0), _bound_byte(highest, largest, 1.0)
            exact_wide |= exact_lo != exact_hi
            vertex_wide |= (own_lo != exact_lo) | (own_hi != exact_hi)
            split_wide |= (split_lo != own_lo) | (split_hi != own_hi)
            out_color[f, c] = predicted
            out_lo[f, c], out_hi[f, c] = min(split_lo, predicted), max(split_hi, predicted)
        reasons[f] = (TIE if exact_wide else 0) | (VERTEX if vertex_wide else 0) | (SPLIT if split_wide else 0)
        nearest, farthest, largest = np.inf, -np.inf, 0.0
        for t in range(candidates):
            if accepted[t]:
                nearest, farthest = minimum(nearest, depth[t]), maximum(farthest, depth[t])
                largest = maximum(largest, depth_err[t])
        out_depth[f], depth_lo[f], depth_hi[f], out_depth_err[f] = depth[chosen], nearest, farthest, largest
