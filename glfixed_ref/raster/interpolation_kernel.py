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

from .depth import DEPTH_MAX
from .rounding import CONSTANT_ROUNDINGS, FLOAT32_ROUNDOFF, PLANE_ROUNDINGS


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _minimum(a: float, b: float) -> float:
    """numpy.minimum of two floats: NaN if either is."""
    return a if (a <= b or a != a) else b


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _maximum(a: float, b: float) -> float:
    """numpy.maximum of two floats: NaN if either is."""
    return a if (a >= b or a != a) else b


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _window_error(coord: float) -> float:
    """``rounding.window_error``."""
    return 8 * FLOAT32_ROUNDOFF * (abs(coord) + 1.0)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _plane_error(tx: Any, ty: Any, moved_max: float, v0: float, v1: float, v2: float, cx: float,
                 cy: float) -> float:
    """``interpolation._plane_error`` of one channel of one triangle: values v0, v1, v2."""
    x0, y0 = tx[0], ty[0]
    dx1, dy1 = tx[1] - x0, ty[1] - y0
    dx2, dy2 = tx[2] - x0, ty[2] - y0
    det = abs(dx1 * dy2 - dx2 * dy1)
    scale = 1.0 / det if det != 0 else 0.0
    dv1, dv2 = v1 - v0, v2 - v0
    gx = (abs(dv1 * dy2) + abs(dv2 * dy1)) * scale
    gy = (abs(dv1 * dx2) + abs(dv2 * dx1)) * scale
    magnitude = abs(v0) + gx * (abs(cx) + abs(x0)) + gy * (abs(cy) + abs(y0))
    return PLANE_ROUNDINGS * FLOAT32_ROUNDOFF * magnitude + 2 * (gx + gy) * moved_max


@numba.njit(cache=True, nogil=True, error_model="numpy")
def candidate_values(x: Any, y: Any, z: Any, clip_w: Any, moved: Any, color: Any, constant: Any, triples: Any,
                     fan: Any, cx: Any, cy: Any, bounds: bool, exact_snapping: bool, bits: int, value: Any,
                     low: Any, high: Any, error: Any, depth: Any, depth_err: Any, accepted: Any, best: Any) -> None:
    """Fill value, low, high, error (F, T, 4), depth, depth_err (F, T), accepted (F, T) bool and
    best (F,) int64 as ``interpolation.candidate_values`` does, for fragments without per-pixel
    shading: x, y, z, clip_w, moved (F, n), color (F, 3, n, 4), constant (F, 4) bool, triples
    (T, 3) int64, fan (T,) bool, cx, cy (F,)."""
    count, candidates = len(cx), len(triples)
    step = 2.0**-bits
    tx, ty, tz, tw, tm = np.empty(3), np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    bx, by, be = np.empty(3), np.empty(3), np.empty(3)
    lam, over_w, mu, distance = np.empty(3), np.empty(3), np.empty(3), np.empty(candidates)
    for f in range(count):
        ccx, ccy = cx[f], cy[f]
        for t in range(candidates):
            for i in range(3):
                v = triples[t, i]
                tx[i], ty[i], tz[i], tw[i], tm[i] = x[f, v], y[f, v], z[f, v], clip_w[f, v], moved[f, v]
            area = (tx[1] - tx[0]) * (ty[2] - ty[0]) - (tx[2] - tx[0]) * (ty[1] - ty[0])
            nondegenerate = area != 0
            safe_area = area if nondegenerate else 1.0
            for i in range(3):
                j, k = (i + 1) % 3, (i + 2) % 3
                lam[i] = ((tx[j] - ccx) * (ty[k] - ccy) - (tx[k] - ccx) * (ty[j] - ccy)) / safe_area
                if not nondegenerate:
                    lam[i] = 0.0
            maybe = False
            if bounds:           # coverage_band's maybe of the triangle's edges (1, 2), (2, 0), (0, 1)
                if exact_snapping:
                    for i in range(3):
                        ex, ey = _window_error(tx[i]) + tm[i], _window_error(ty[i]) + tm[i]
                        lo_x, hi_x = np.rint((tx[i] - ex) / step), np.rint((tx[i] + ex) / step)
                        lo_y, hi_y = np.rint((ty[i] - ey) / step), np.rint((ty[i] + ey) / step)
                        bx[i], by[i] = (lo_x + hi_x) * (step / 2), (lo_y + hi_y) * (step / 2)
                        be[i] = _maximum((hi_x - lo_x) * (step / 2), (hi_y - lo_y) * (step / 2))
                else:
                    magnitude = _maximum(_maximum(_maximum(abs(tx[0]), abs(tx[1])), abs(tx[2])),
                                         _maximum(_maximum(abs(ty[0]), abs(ty[1])), abs(ty[2])))
                    shared = 2.0 ** -(bits + 1) + _window_error(magnitude)
                    for i in range(3):
                        bx[i], by[i], be[i] = tx[i], ty[i], shared + tm[i]
                winding = ((bx[0] * by[1] - bx[1] * by[0]) + (bx[1] * by[2] - bx[2] * by[1])) + (
                    bx[2] * by[0] - bx[0] * by[2])
                sign = -1.0 if winding < 0 else 1.0
                maybe = True
                for i in range(3):
                    a, b = (i + 1) % 3, (i + 2) % 3
                    ax, ay, qx, qy, ea, eb = bx[a], by[a], bx[b], by[b], be[a], be[b]
                    edge = sign * ((qx - ax) * (ccy - ay) - (qy - ay) * (ccx - ax))
                    band = ea * (abs(ccx - qx) + abs(ccy - qy)) + eb * (abs(ccx - ax) + abs(ccy - ay)) + 2 * ea * eb
                    repeated = (tx[a] == tx[b]) & (ty[a] == ty[b]) & (ea == eb)
                    point = (ax == qx) & (ay == qy) & (((ea == 0) & (eb == 0)) | repeated)
                    maybe &= (edge >= -band) | point
            accepted[f, t] = maybe and nondegenerate
            if nondegenerate:
                nearest = np.inf
                for i in range(3):
                    j, k = (i + 1) % 3, (i + 2) % 3
                    opposite = np.hypot(tx[j] - tx[k], ty[j] - ty[k])
                    d = lam[i] * abs(area) / (opposite if opposite > 0 else 1.0)
                    nearest = d if i == 0 else _minimum(nearest, d)
                distance[t] = nearest
            else:
                distance[t] = -np.inf
            for i in range(3):
                over_w[i] = lam[i] / tw[i]
            denominator = (over_w[0] + over_w[1]) + over_w[2]
            for i in range(3):
                mu[i] = over_w[i] / (denominator if denominator != 0 else 1.0)
            moved_max = _maximum(_maximum(tm[0], tm[1]), tm[2])
            denominator_err = _plane_error(tx, ty, moved_max, 1.0 / tw[0], 1.0 / tw[1], 1.0 / tw[2], ccx, ccy)
            p0, p1, p2 = _maximum(mu[0], 0.0), _maximum(mu[1], 0.0), _maximum(mu[2], 0.0)
            n0, n1, n2 = _minimum(mu[0], 0.0), _minimum(mu[1], 0.0), _minimum(mu[2], 0.0)
            for c in range(4):
                v0, v1, v2 = triples[t, 0], triples[t, 1], triples[t, 2]
                c0, c1, c2 = color[f, 0, v0, c], color[f, 0, v1, c], color[f, 0, v2, c]
                lo0, lo1, lo2 = color[f, 1, v0, c], color[f, 1, v1, c], color[f, 1, v2, c]
                hi0, hi1, hi2 = color[f, 2, v0, c], color[f, 2, v1, c], color[f, 2, v2, c]
                exact = (mu[0] * c0 + mu[1] * c1) + mu[2] * c2
                value[f, t, c] = exact
                low[f, t, c] = ((p0 * lo0 + p1 * lo1) + p2 * lo2) + ((n0 * hi0 + n1 * hi1) + n2 * hi2)
                high[f, t, c] = ((p0 * hi0 + p1 * hi1) + p2 * hi2) + ((n0 * lo0 + n1 * lo1) + n2 * lo2)
                if constant[f, c]:
                    error[f, t, c] = CONSTANT_ROUNDINGS * FLOAT32_ROUNDOFF * abs(exact)
                else:
                    numerator_err = _plane_error(tx, ty, moved_max, c0 / tw[0], c1 / tw[1], c2 / tw[2], ccx, ccy)
                    error[f, t, c] = (numerator_err + abs(exact) * denominator_err) / (
                        abs(denominator) if denominator != 0 else 1.0) + 2 * FLOAT32_ROUNDOFF * abs(exact)
            depth[f, t] = ((lam[0] * tz[0] + lam[2] * tz[2]) + lam[1] * tz[1]) * DEPTH_MAX
            depth_err[f, t] = _plane_error(tx, ty, moved_max, tz[0], tz[1], tz[2], ccx, ccy) * DEPTH_MAX
        chosen, top = 0, -np.inf
        for t in range(candidates):
            d = distance[t] if fan[t] else -np.inf
            if t == 0 or d > top or (d != d and top == top):
                chosen, top = t, d
        best[f] = chosen
        accepted[f, chosen] = True
