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

#: Feedback types (§5.3 Table 5.2): (has z, has w, has colour).
FEEDBACK_TYPES = {
    enums.GL_2D: (False, False, False),
    enums.GL_3D: (True, False, False),
    enums.GL_3D_COLOR: (True, False, True),
    enums.GL_3D_COLOR_TEXTURE: (True, False, True),
    enums.GL_4D_COLOR_TEXTURE: (True, True, True),
}
_TEXTURE_TYPES = (enums.GL_3D_COLOR_TEXTURE, enums.GL_4D_COLOR_TEXTURE)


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
        stride = (2 if kind == "polygon" else 1) + n * self.vertex_values
        fits = min(count, (len(self.values) - self.count) // stride)
        whole, cut = slice(0, fits), slice(fits, fits + 1)
        self._fill(self.values[self.count:self.count + fits * stride].reshape(fits, stride), kind,
                   window[whole], clip_w[whole], color[whole], None if reset is None else reset[whole])
        self.count += fits * stride
        if fits < count:
            partial = np.empty((1, stride), np.float32)
            self._fill(partial, kind, window[cut], clip_w[cut], color[cut], None if reset is None else reset[cut])
            self._write(partial[0])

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
        if kind == "point":
            out[:, 0] = enums.GL_POINT_TOKEN
        elif kind == "line":
            out[:, 0] = enums.GL_LINE_TOKEN
            if reset is not None:
                out[reset, 0] = enums.GL_LINE_RESET_TOKEN
        else:
            out[:, 0], out[:, 1] = enums.GL_POLYGON_TOKEN, n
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
