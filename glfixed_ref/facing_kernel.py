"""The numba engine of ``assembly.facings``: a draw's polygons' facing tests in one loop over the
polygons, reading their vertices through the index array instead of gathered (P, n) copies.

The arithmetic is ``assembly.py``'s (``signed_areas``, ``area_errors``), operation for operation
and in the same order, in IEEE double precision without contraction or reassociation
(``fastmath`` off); numpy's sums of fewer than 8 terms run in order from 0, as these do.  So every
answer is bitwise the numpy engine's (``tests/test_model_pipeline.py`` compares the two on random,
degenerate and non-finite polygons).

Imported only where numba imports (``tiers.numba_imports``); module-level and cached on disk
(``cache=True``), closing over nothing.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _fill(window: Any, slack: Any, clip: Any, usable: Any, indices: Any, ccw: bool, front: Any, ambiguous: Any,
          covers: Any, every: Any) -> None:
    count, n = indices.shape
    scale = n * 2.0**-24
    for p in range(count):
        area = 0.0
        terms = 0.0
        reach_spans = 0.0
        reach_pairs = 0.0
        distinct = 0
        ok = True
        for k in range(n):
            i, j, h = indices[p, k], indices[p, (k + 1) % n], indices[p, (k - 1) % n]
            x, y, xj, yj = window[i, 0], window[i, 1], window[j, 0], window[j, 1]
            area += x * yj - xj * y
            terms += abs(x * yj) + abs(xj * y)
            spans = abs(xj - window[h, 0]) + abs(yj - window[h, 1])
            reach_spans += slack[i] * spans
            reach_pairs += slack[i] * slack[j]
            if (clip[i, 0] != clip[h, 0] or clip[i, 1] != clip[h, 1] or clip[i, 2] != clip[h, 2]
                    or clip[i, 3] != clip[h, 3]):
                distinct += 1
            ok = ok and usable[i]
        area = 0.5 * area
        front[p] = area > 0 if ccw else area < 0
        ambiguous[p] = abs(area) <= scale * terms + (reach_spans / 2 + reach_pairs)
        covers[p] = distinct >= 3
        every[p] = ok


def facings(window: np.ndarray, slack: np.ndarray, clip: np.ndarray, usable: np.ndarray, indices: np.ndarray,
            ccw: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``assembly.facings`` (its arguments contiguous: float64, bool, int64)."""
    out = tuple(np.empty(len(indices), np.bool_) for _ in range(4))
    _fill(window, slack, clip, usable, indices, ccw, *out)
    return out  # type: ignore[return-value]
