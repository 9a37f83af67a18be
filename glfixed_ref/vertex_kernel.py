"""The numba engine of the vertex stage's passes over clip coordinates: the view-volume test
(§2.12, ``clip.inside_volume``) and the window coordinates (§2.11.1, ``Pipeline.window``),
together in one loop over the vertices (``viewport``, for ``Pipeline.viewport``) or the window
coordinates alone (``window``), instead of a dozen numpy passes and their temporaries.

The arithmetic is the numpy path's, operation for operation and in the same order, in IEEE
double precision without contraction (``fastmath`` off); a division by a zero w gives numpy's
infinities and NaNs (``error_model="numpy"``).  So both answers are bitwise the numpy path's
(``tests/test_model_pipeline.py`` compares the two).  Each vertex is its own, so the rows are cut
into ranges run on every core (``parallel.each``), each writing its own rows of the answer.

Imported only where numba imports (``tiers.numba_imports``).  Module-level and cached on disk
(``cache=True``), closing over nothing.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

from .parallel import each, ranges

#: Fewest vertices a range of one thread takes (a thread's hand-off costs some 20 us, a vertex
#: some 5 ns of either pass).
ROWS_MINIMUM = 16384


def viewport(clip: np.ndarray, x: float, y: float, half_width: float, half_height: float, half_depth: float,
             middle: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Of clip (N, 4) float64: (N,) bool inside the view volume, (N, 3) the window coordinates
    (``window``) and (N,) bool usable, inside and of finite window coordinates."""
    inside, out, usable = np.empty(clip.shape[0], np.bool_), np.empty((clip.shape[0], 3)), np.empty(clip.shape[0], np.bool_)
    each(lambda begin, end: _viewport_rows(clip, x, y, half_width, half_height, half_depth, middle, inside, out,
                                           usable, begin, end),
         ranges(clip.shape[0], ROWS_MINIMUM))
    return inside, out, usable


def window(clip: np.ndarray, x: float, y: float, half_width: float, half_height: float, half_depth: float,
           middle: float) -> np.ndarray:
    """(N, 3) float64 window coordinates of clip (N, 4) float64: (x_c / w_c + 1) half_width + x,
    (y_c / w_c + 1) half_height + y, z_c / w_c half_depth + middle (§2.11.1; the viewport's
    half extents, the depth range's half width and middle, px and depth units)."""
    out = np.empty((clip.shape[0], 3))
    each(lambda begin, end: _window_rows(clip, x, y, half_width, half_height, half_depth, middle, out, begin, end),
         ranges(clip.shape[0], ROWS_MINIMUM))
    return out


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _window_of(clip: Any, k: int, x: float, y: float, half_width: float, half_height: float, half_depth: float,
               middle: float) -> tuple[float, float, float]:
    """``window`` of row k."""
    w = clip[k, 3]
    return ((clip[k, 0] / w + 1) * half_width + x, (clip[k, 1] / w + 1) * half_height + y,
            clip[k, 2] / w * half_depth + middle)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _window_rows(clip: Any, x: float, y: float, half_width: float, half_height: float, half_depth: float,
                 middle: float, out: Any, begin: int, end: int) -> None:
    """``window`` of the rows [begin, end), into out."""
    for k in range(begin, end):
        out[k, 0], out[k, 1], out[k, 2] = _window_of(clip, k, x, y, half_width, half_height, half_depth, middle)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _viewport_rows(clip: Any, x: float, y: float, half_width: float, half_height: float, half_depth: float,
                   middle: float, inside: Any, out: Any, usable: Any, begin: int, end: int) -> None:
    """``viewport`` of the rows [begin, end), into inside, out and usable: -w <= x, y, z <= w,
    each tested as w + c >= 0 and w - c >= 0 (a NaN is outside)."""
    for k in range(begin, end):
        w = clip[k, 3]
        inside[k] = (w + clip[k, 0] >= 0) & (w - clip[k, 0] >= 0) & (w + clip[k, 1] >= 0) \
            & (w - clip[k, 1] >= 0) & (w + clip[k, 2] >= 0) & (w - clip[k, 2] >= 0)
        out[k, 0], out[k, 1], out[k, 2] = _window_of(clip, k, x, y, half_width, half_height, half_depth, middle)
        usable[k] = inside[k] & np.isfinite(out[k, 0]) & np.isfinite(out[k, 1]) & np.isfinite(out[k, 2])
