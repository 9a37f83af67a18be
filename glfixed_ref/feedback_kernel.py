"""The numba engine of feedback's buffer write (§5.3): ``FeedbackBuffer.indexed_primitives``'s
primitives written in one loop straight from the vertices' arrays, where the numpy path gathers
each primitive's window coordinates, clip w and colours into arrays of their own and writes the
buffer a column at a time (``FeedbackBuffer._fill``).

No arithmetic: every value is a float64 or float32 one rounded once to the buffer's float32 (as
numpy's assignment rounds it), the tokens and a polygon's vertex count are exact.  So the buffer
is bitwise the numpy path's (``tests/test_model_pipeline.py`` compares the two).

Imported only where numba imports (``tiers.numba_imports``).  Module-level and cached on disk
(``cache=True``), closing over nothing.
"""

from __future__ import annotations

from typing import Any

import numba

#: Fewest primitives a thread's range of ``FeedbackBuffer.indexed_primitives`` takes (a thread's
#: hand-off costs some 20 us, a point's values some 10 ns).
PRIMITIVES_MINIMUM = 8192


@numba.njit(cache=True, nogil=True, error_model="numpy")
def fill(out: Any, token: float, reset_token: float, reset: Any, polygon: bool, window: Any, clip: Any, front: Any,
         back: Any, sources: Any, colour_sources: Any, use_back: Any, has_z: bool, has_w: bool, has_color: bool,
         texture: bool) -> None:
    """P primitives of n vertices into out (P, stride) float32: each one's token (``reset_token``
    where ``reset`` (P,) bool is True; an empty ``reset`` for none), with ``polygon`` its vertex
    count n, then each vertex's window x, y (z with ``has_z``), clip w (``has_w``), RGBA
    (``has_color``) and the texture coordinates' default (0, 0, 0, 1; ``texture``), Table 5.2.

    window (N, 3), clip (N, 4): the vertices' window and clip coordinates; front, back (N, 4): each
    face's colours (back may be front); sources, colour_sources (P, n) int64: each vertex's row and
    the row whose colours it takes; use_back (P,) bool: the primitive takes the back's colours."""
    n = sources.shape[1]
    first = 2 if polygon else 1
    stride = (out.shape[1] - first) // n
    for p in range(sources.shape[0]):
        out[p, 0] = reset_token if reset.shape[0] and reset[p] else token
        if polygon:
            out[p, 1] = n
        from_back = use_back[p]
        for v in range(n):
            row, colour = sources[p, v], colour_sources[p, v]
            at = first + v * stride
            out[p, at], out[p, at + 1] = window[row, 0], window[row, 1]
            at += 2
            if has_z:
                out[p, at] = window[row, 2]
                at += 1
            if has_w:
                out[p, at] = clip[row, 3]
                at += 1
            if has_color:
                for c in range(4):      # (no array chosen per primitive: a reference count each)
                    out[p, at + c] = back[colour, c] if from_back else front[colour, c]
                at += 4
            if texture:
                out[p, at], out[p, at + 1], out[p, at + 2], out[p, at + 3] = 0.0, 0.0, 0.0, 1.0
