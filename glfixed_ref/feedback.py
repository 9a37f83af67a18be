"""Feedback mode (§5.3): primitives written to a buffer instead of being rasterized.

``FeedbackBuffer`` writes GL's token layout into a float32 array the caller owns: for each point
GL_POINT_TOKEN and a vertex, for each line GL_LINE_TOKEN or GL_LINE_RESET_TOKEN and two vertices,
for each polygon GL_POLYGON_TOKEN, the vertex count and the vertices; glPassThrough writes
GL_PASS_THROUGH_TOKEN and its value.  A vertex is window x, y (GL_2D); x, y, z (GL_3D); x, y, z
and RGBA (GL_3D_COLOR); x, y, z, w and RGBA (GL_4D_COLOR), w being 1/w_clip... as §5.3 gives
it: the clip w.  Once the buffer is full, nothing more is written and glRenderMode returns -1.
"""

from __future__ import annotations

import numpy as np

from . import enums
from .parallel import each, ranges
from .tiers import numba_imports

#: Feedback types (§5.3 Table 5.2): (has z, has w, has colour).
FEEDBACK_TYPES = {
    enums.GL_2D: (False, False, False),
    enums.GL_3D: (True, False, False),
    enums.GL_3D_COLOR: (True, False, True),
    enums.GL_3D_COLOR_TEXTURE: (True, False, True),
    enums.GL_4D_COLOR_TEXTURE: (True, True, True),
}
_TEXTURE_TYPES = (enums.GL_3D_COLOR_TEXTURE, enums.GL_4D_COLOR_TEXTURE)
#: Each primitive's token (§5.3, Figure 5.2): a line's first segment of a strip or loop takes
#: GL_LINE_RESET_TOKEN instead.
_TOKENS = {"point": enums.GL_POINT_TOKEN, "line": enums.GL_LINE_TOKEN, "polygon": enums.GL_POLYGON_TOKEN}


class FeedbackBuffer:
    """The buffer given by glFeedbackBuffer and the count of values written so far."""

    def __init__(self, size: int, kind: int) -> None:
        self.values = np.zeros(size, dtype=np.float32)
        self.kind = kind
        self.count = 0
        self.overflow = False

    def reset(self) -> None:
        self.count = 0
        self.overflow = False

    def _write(self, values: np.ndarray | list[float]) -> None:
        if self.overflow:
            return
        room = len(self.values) - self.count
        if len(values) > room:
            self.values[self.count:] = values[:room]
            self.count = len(self.values)
            self.overflow = True
            return
        self.values[self.count:self.count + len(values)] = values
        self.count += len(values)

    def primitives(self, kind: str, window: np.ndarray, clip_w: np.ndarray, color: np.ndarray,
                   reset: np.ndarray | None = None) -> None:
        """Write P clipped primitives of n vertices each, in order: window (P, n, 3), clip_w
        (P, n), color (P, n, 4); reset (P,) bool, for lines: GL_LINE_RESET_TOKEN (the first
        segment of a strip or loop).  Each vertex is written as this buffer's type lays it out
        (Table 5.2), the values rounded to the buffer's float32 once.  The primitives that fit
        are written in place; the one that does not is cut where the buffer ends."""
        if self.overflow:
            return
        count, n = window.shape[:2]
        stride, fits = self._room(kind, count, n)
        whole, cut = slice(0, fits), slice(fits, fits + 1)
        self._fill(self.values[self.count:self.count + fits * stride].reshape(fits, stride), kind,
                   window[whole], clip_w[whole], color[whole], None if reset is None else reset[whole])
        self.count += fits * stride
        if fits < count:
            partial = np.empty((1, stride), np.float32)
            self._fill(partial, kind, window[cut], clip_w[cut], color[cut], None if reset is None else reset[cut])
            self._write(partial[0])

    def indexed_primitives(self, kind: str, window: np.ndarray, clip: np.ndarray, front: np.ndarray,
                           back: np.ndarray | None, sources: np.ndarray, colour_sources: np.ndarray,
                           use_back: np.ndarray, reset: np.ndarray | None = None) -> None:
        """``primitives`` of P primitives of n vertices each whose values are rows of the
        vertices' arrays: window (N, 3), clip (N, 4) (w its last column), front and back (N, 4)
        each face's colours (back None: the front's alone); sources (P, n) int64 each vertex's
        row, colour_sources (P, n) the row whose colours it takes, use_back (P,) bool the
        primitive takes the back's; reset as ``primitives`` takes it.  Where numba imports, the
        primitives that fit are written in one pass (``feedback_kernel.fill``), bitwise what
        numpy's gathers and ``primitives`` write."""
        def numpy_path(at: slice) -> None:
            colour_at = colour_sources[at]
            colours = front[colour_at] if back is None else \
                np.where(use_back[at, None, None], back[colour_at], front[colour_at])
            self.primitives(kind, window[sources[at]], clip[sources[at], 3], colours,
                            None if reset is None else reset[at])

        if self.overflow or not numba_imports():
            numpy_path(slice(None))
            return
        from . import feedback_kernel

        count, n = sources.shape
        stride, fits = self._room(kind, count, n)
        has_z, has_w, has_color = FEEDBACK_TYPES[self.kind]
        out = self.values[self.count:self.count + fits * stride].reshape(fits, stride)

        def fill(begin: int, end: int) -> None:     # each range of primitives writes its own rows
            rows = slice(begin, end)
            feedback_kernel.fill(out[rows], _TOKENS[kind], enums.GL_LINE_RESET_TOKEN,
                                 np.zeros(0, bool) if reset is None else reset[rows], kind == "polygon", window,
                                 clip, front, front if back is None else back, sources[rows], colour_sources[rows],
                                 use_back[rows], has_z, has_w, has_color, self.kind in _TEXTURE_TYPES)

        each(fill, ranges(fits, feedback_kernel.PRIMITIVES_MINIMUM))
        self.count += fits * stride
        if fits < count:
            numpy_path(slice(fits, fits + 1))      # the one cut where the buffer ends

    def _room(self, kind: str, count: int, n: int) -> tuple[int, int]:
        """The values one of ``count`` primitives of n vertices takes (its token, a polygon's
        vertex count, its vertices), and how many of them the buffer has room for."""
        stride = (2 if kind == "polygon" else 1) + n * self.vertex_values
        return stride, min(count, (len(self.values) - self.count) // stride)

    @property
    def vertex_values(self) -> int:
        """How many values this buffer's type writes a vertex (Table 5.2)."""
        has_z, has_w, has_color = FEEDBACK_TYPES[self.kind]
        return 2 + has_z + has_w + 4 * has_color + 4 * (self.kind in _TEXTURE_TYPES)

    def _fill(self, out: np.ndarray, kind: str, window: np.ndarray, clip_w: np.ndarray, color: np.ndarray,
              reset: np.ndarray | None) -> None:
        """P primitives into out (P, stride), a column at a time (numpy is quicker so): each one's
        token (and a polygon's vertex count), then its vertices' values; arguments as
        ``primitives`` takes them."""
        count, n = window.shape[:2]
        out[:, 0] = _TOKENS[kind]
        if kind == "line" and reset is not None:
            out[reset, 0] = enums.GL_LINE_RESET_TOKEN
        if kind == "polygon":
            out[:, 1] = n
        vertices = out[:, 2 if kind == "polygon" else 1:].reshape(count, n, self.vertex_values)
        has_z, has_w, has_color = FEEDBACK_TYPES[self.kind]
        columns: list[np.ndarray | float] = [window[..., 0], window[..., 1]]
        columns += [window[..., 2]] if has_z else []
        columns += [clip_w] if has_w else []
        columns += [color[..., c] for c in range(4)] if has_color else []
        if self.kind in _TEXTURE_TYPES:
            # The texture coordinates' default: vertices do not carry glTexCoord's values through
            # the pipeline (not modelled; the suite's feedback is GL_3D_COLOR, replay.py).
            columns += [0.0, 0.0, 0.0, 1.0]
        for at, values in enumerate(columns):
            vertices[..., at] = values

    def pass_through(self, token: float) -> None:
        self._write([float(enums.GL_PASS_THROUGH_TOKEN), float(np.float32(token))])
