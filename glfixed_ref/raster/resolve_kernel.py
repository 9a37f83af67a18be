"""The numba engine of ``Framebuffer._resolve``: the depth test (§4.1.5) and the colour write
(§4.1.6) of a draw's fragments, one fragment after another in (pixel, primitive) order, instead
of numpy rounds over each pixel's k-th fragment.

Pixels are independent and each one's fragments are applied in the same order either way, with
``Framebuffer._apply``'s rules written out for one fragment: so every buffer ends bitwise as the
numpy engine leaves it (``tests/test_raster.py`` compares the two).  A predicted depth becomes an
integer as numpy's ``astype(np.int64)`` does on this machine's x86-64: a NaN or one out of range
becomes -2^63.

Imported only where numba imports (``tiers.numba_imports``); module-level and cached on disk
(``cache=True``), closing over nothing.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numba
import numpy as np

from .depth import EQUAL_BIT, GREATER_BIT, LESS_BIT
from .fragments import DEPTH, Fragments

_INT64_MIN = -(2**63)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _counts(depth: float) -> int:
    """``np.rint(depth).astype(np.int64)`` of one depth (counts)."""
    rounded = np.rint(depth)
    if not (-9.223372036854775808e18 <= rounded < 9.223372036854775808e18):
        return _INT64_MIN
    return int(rounded)


def resolve(sort: np.ndarray, frags: Fragments, depth_test: bool, passing: int, depth_write: bool,
            buffers: Sequence[np.ndarray]) -> None:
    """Apply ``frags`` in the order ``sort`` (F,) to ``buffers`` (``Framebuffer``'s colour, lo,
    hi, reasons, depth, depth_lo, depth_hi and depth_key arrays), as ``Framebuffer._apply`` does."""
    pixel, covered, certain, color, lo, hi, reasons, depth, depth_lo, depth_hi, depth_key = (
        np.ascontiguousarray(a) for a in (frags.pixel, frags.covered, frags.certain, frags.color, frags.lo, frags.hi,
                                          frags.reasons, frags.depth, frags.depth_lo, frags.depth_hi, frags.depth_key))
    _resolve(sort, pixel, covered, certain, color, lo, hi, reasons, depth, depth_lo, depth_hi, depth_key, depth_test,
             passing, depth_write, *buffers)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _resolve(sort: Any, pixel: Any, covered: Any, certain: Any, color: Any, lo: Any, hi: Any, reasons: Any, depth: Any,
            depth_lo: Any, depth_hi: Any, depth_key: Any, depth_test: bool, passing: int, depth_write: bool,
            buffer_color: Any, buffer_lo: Any, buffer_hi: Any, buffer_reasons: Any, buffer_depth: Any,
            buffer_depth_lo: Any, buffer_depth_hi: Any, buffer_depth_key: Any) -> None:
    for f in sort:
        pix = pixel[f]
        passes = may_pass = must_pass = True
        if depth_test:
            predicted, stored = _counts(depth[f]), buffer_depth[pix]
            relation = LESS_BIT if predicted < stored else (EQUAL_BIT if predicted == stored else GREATER_BIT)
            possible = relation
            if not (depth_key[f] == buffer_depth_key[pix] and buffer_depth_key[pix] != 0):
                possible = ((LESS_BIT if depth_lo[f] < buffer_depth_hi[pix] else 0)
                            | (EQUAL_BIT if depth_lo[f] <= buffer_depth_hi[pix] and buffer_depth_lo[pix] <= depth_hi[f]
                               else 0)
                            | (GREATER_BIT if depth_hi[f] > buffer_depth_lo[pix] else 0))
            passes = (relation & passing) != 0
            may_pass = (possible & passing) != 0
            must_pass = (possible & (7 ^ passing)) == 0
        written = covered[f] and passes
        must = certain[f] and must_pass
        may = may_pass and not must
        if written:
            buffer_color[pix, :] = color[f, :]
        for c in range(4):
            if must:
                buffer_lo[pix, c], buffer_hi[pix, c] = lo[f, c], hi[f, c]
            elif may:
                buffer_lo[pix, c] = min(buffer_lo[pix, c], lo[f, c])
                buffer_hi[pix, c] = max(buffer_hi[pix, c], hi[f, c])
        why = reasons[f] | (DEPTH if may and not must_pass else 0)
        if must:
            buffer_reasons[pix] = why
        elif may:
            buffer_reasons[pix] |= why
        if depth_write:
            if written:
                buffer_depth[pix] = _counts(depth[f])
            if must:
                buffer_depth_lo[pix], buffer_depth_hi[pix] = depth_lo[f], depth_hi[f]
                buffer_depth_key[pix] = depth_key[f]
            elif may:
                buffer_depth_lo[pix] = min(buffer_depth_lo[pix], depth_lo[f])
                buffer_depth_hi[pix] = max(buffer_depth_hi[pix], depth_hi[f])
                buffer_depth_key[pix] = 0
