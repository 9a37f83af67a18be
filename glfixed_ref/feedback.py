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

    def _write(self, values: list[float]) -> None:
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

    def vertex_values(self, window: np.ndarray, clip_w: float, color: np.ndarray) -> list[float]:
        """One vertex's values for this buffer's type; window (3,), colour (4,)."""
        has_z, has_w, has_color = FEEDBACK_TYPES[self.kind]
        values = [float(window[0]), float(window[1])]
        if has_z:
            values.append(float(window[2]))
        if has_w:
            values.append(float(clip_w))
        if has_color:
            values.extend(float(c) for c in color)
        if self.kind in _TEXTURE_TYPES:
            # The texture coordinates' default: vertices do not carry glTexCoord's values through
            # the pipeline (not modelled; the suite's feedback is GL_3D_COLOR, replay.py).
            values.extend((0.0, 0.0, 0.0, 1.0))
        return values

    def primitive(self, kind: str, window: np.ndarray, clip_w: np.ndarray, color: np.ndarray,
                  reset: bool = False) -> None:
        """Write one clipped primitive: window (n, 3), clip_w (n,), color (n, 4)."""
        if kind == "point":
            head = [float(enums.GL_POINT_TOKEN)]
        elif kind == "line":
            head = [float(enums.GL_LINE_RESET_TOKEN if reset else enums.GL_LINE_TOKEN)]
        else:
            head = [float(enums.GL_POLYGON_TOKEN), float(len(window))]
        values = head
        for i in range(len(window)):
            values.extend(self.vertex_values(window[i], clip_w[i], color[i]))
        self._write(values)

    def pass_through(self, token: float) -> None:
        self._write([float(enums.GL_PASS_THROUGH_TOKEN), float(np.float32(token))])
