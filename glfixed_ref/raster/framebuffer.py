"""The framebuffer (§4): an RGBA8 colour buffer and a 24-bit depth buffer, each with the model's
prediction and its bounds; a draw's fragments resolved in primitive order by the depth test
(§4.1.5) and written (§4.1.6)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..tiers import numba_imports
from .depth import DEPTH_FUNCS, DEPTH_MAX, depth_counts_bounds, depth_keys, depth_relation, depth_relations
from .fragments import DEPTH, TIE, VERTEX, Fragments, merge_shared_edges
from .lines import line_fragments
from .points import point_fragments
from .polygons import polygon_fragments
from .primitives import Lines, Points, Polygons, RasterPrimitive
from .profiles import RASTERIZERS, Rasterizer, Target
from .rounding import FLOAT32_ROUNDOFF, color_to_rgba8, rgba8_bounds


def _in_draw_order(prims: Sequence[RasterPrimitive | Polygons | Points | Lines]
                   ) -> tuple[list[tuple[Polygons, np.ndarray]], list[tuple[Points, np.ndarray]],
                              list[tuple[Lines, np.ndarray]]]:
    """A draw's primitives numbered in order (a batch takes one number a primitive) and sorted by
    kind: the polygons as Polygons with their numbers (P,), those given one by one stacked by
    vertex count and shading; the points as Points, those given one by one stacked by size;
    the lines as Lines."""
    polygons: list[tuple[Polygons, np.ndarray]] = []
    points: list[tuple[Points, np.ndarray]] = []
    lines: list[tuple[Lines, np.ndarray]] = []
    singles: dict[tuple[str, float, bool], list[tuple[int, RasterPrimitive]]] = {}
    order = 0
    for item in prims:
        if isinstance(item, RasterPrimitive):
            size = float(len(item.window)) if item.kind == "polygon" else item.point_size
            singles.setdefault((item.kind, size, item.per_pixel is not None), []).append((order, item))
            order += 1
            continue
        numbers = np.arange(order, order + len(item), dtype=np.int64)
        order += len(item)
        if isinstance(item, Polygons):
            polygons.append((item, numbers))
        elif isinstance(item, Points):
            points.append((item, numbers))
        else:
            lines.append((item, numbers))
    for (kind, _, _), group in singles.items():
        numbers = np.array([o for o, _ in group], np.int64)
        given = [p for _, p in group]
        if kind == "polygon":
            polygons.append((Polygons.of(given), numbers))
        elif kind == "point":
            points.append((Points.of(given), numbers))
        else:
            lines.append((Lines.of(given), numbers))
    return polygons, points, lines


class Framebuffer:
    """An RGBA8 colour buffer and a 24-bit depth buffer, each with the model's prediction and bounds.

    width, height: pixels.  rasterizer: the choices of the predicted rasterizer (``Rasterizer``);
    the bounds admit every fill rule and split, and the snapping its profile allows.
    """

    def __init__(self, width: int, height: int, rasterizer: Rasterizer = RASTERIZERS["llvmpipe"],
                 bounds: bool = True) -> None:
        if width < 1 or height < 1:
            raise ValueError(f"Framebuffer: width and height must be >= 1; got {width}x{height}")
        self.width, self.height, self.rasterizer = width, height, rasterizer
        #: Whether the bounds are computed; without them only the prediction is (the same
        #: prediction): the pixels the predicted rasterizer covers, each from its fan triangle.
        self.with_bounds = bounds
        size = width * height
        self._color = np.zeros((size, 4), np.uint8)
        self._lo = np.zeros((size, 4), np.uint8)
        self._hi = np.zeros((size, 4), np.uint8)
        self._reasons = np.zeros(size, np.uint8)
        # A new framebuffer's contents are undefined until cleared (§4.2.3): the prediction is
        # what OSMesa and EGL pbuffers hold (zeros), the bounds admit anything.
        self._hi[:] = 255
        self._reasons[:] = VERTEX
        self._depth = np.zeros(size, np.int64)
        self._depth_lo = np.zeros(size, np.int64)
        self._depth_hi = np.full(size, np.int64(DEPTH_MAX))
        self._depth_key = np.zeros(size, np.int64)

    def clear(self, color: bool, depth: bool, clear_color: np.ndarray, clear_depth: float) -> None:
        """§4.2.3 glClear: set the colour buffer to ``clear_color`` and/or depth to ``clear_depth``.

        clear_color: (4,) float64 RGBA in [0, 1], already clamped; converted like fragments
        (§2.14.9).  clear_depth: in [0, 1], converted to fixed point.
        """
        if color:
            value = np.asarray(clear_color, np.float64).reshape(4)
            lo, hi = rgba8_bounds(value, value, FLOAT32_ROUNDOFF * value)
            self._color[:] = color_to_rgba8(value)
            self._lo[:], self._hi[:] = lo, hi
            self._reasons[:] = TIE if np.any(lo != hi) else 0
        if depth:
            counts = float(np.clip(clear_depth, 0.0, 1.0)) * DEPTH_MAX
            lo, hi = depth_counts_bounds(np.array(counts), np.array(0.0))
            self._depth[:] = np.int64(np.rint(counts))
            self._depth_lo[:], self._depth_hi[:] = lo, hi
            self._depth_key[:] = depth_keys(np.array([[[0.0, 0.0, float(clear_depth)]]]))[0]

    def draw(self, prims: Sequence[RasterPrimitive | Polygons | Points | Lines], depth_test: bool, depth_func: int,
             depth_mask: bool) -> None:
        """Rasterize ``prims`` in order: later primitives over earlier, depth-tested in order (a
        Polygons, Points or Lines stands for its primitives, in their order).

        depth_func: a GL enum (GL_LESS, GL_LEQUAL, ... all eight of §4.1.5).  The depth buffer is
        written only where the depth test is enabled, passes, and depth_mask is True.
        """
        if depth_func not in DEPTH_FUNCS:
            raise ValueError(f"Framebuffer.draw: depth_func {depth_func:#06x} is not one of GL_NEVER..GL_ALWAYS")
        polygons, points, lines = _in_draw_order(prims)
        target = Target(self.width, self.height, self.rasterizer, self.with_bounds)
        parts = polygon_fragments(target, polygons) + point_fragments(target, points) + line_fragments(target, lines)
        if not parts:
            return
        frags = Fragments.concatenate(parts)
        self._resolve(frags, merge_shared_edges(frags), depth_test, DEPTH_FUNCS[depth_func], depth_test and depth_mask)

    def undefined(self, window_xy: np.ndarray | None = None) -> None:
        """A primitive whose result the spec does not define was drawn: it may have touched any
        pixel and depth (NaN or infinite window coordinates; ``window_xy`` None), or any within
        the box of its vertices ``window_xy`` (n, 2) (a nonconvex polygon, which §2.6.1 confines
        only to their convex hull).  The prediction stays as drawn."""
        region = np.ones((self.height, self.width), bool)
        if window_xy is not None:
            x0, y0 = np.floor(window_xy.min(axis=0)).astype(np.int64) - 1
            x1, y1 = np.ceil(window_xy.max(axis=0)).astype(np.int64) + 1
            px, py = np.arange(self.width)[None, :], np.arange(self.height)[:, None]
            region = (px >= x0) & (px <= x1) & (py >= y0) & (py <= y1)
        pix = np.flatnonzero(region)
        self._lo[pix] = 0
        self._hi[pix] = 255
        self._reasons[pix] |= VERTEX
        self._depth_lo[pix] = 0
        self._depth_hi[pix] = DEPTH_MAX
        self._depth_key[pix] = 0

    def read(self, x: int, y: int, width: int, height: int) -> np.ndarray:
        """glReadPixels(GL_RGBA, GL_UNSIGNED_BYTE) of the prediction: (height, width, 4) uint8, row 0 bottom."""
        return self._window(self._color, x, y, width, height)

    def bounds(self, x: int, y: int, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
        """Every byte a conforming implementation may read back: (lo, hi), each (height, width, 4) uint8."""
        self._need_bounds("bounds")
        return self._window(self._lo, x, y, width, height), self._window(self._hi, x, y, width, height)

    def reasons(self, x: int, y: int, width: int, height: int) -> np.ndarray:
        """Why ``lo != hi``: (height, width) uint8 of EDGE | SPLIT | TIE | VERTEX | DEPTH; 0 where lo == hi."""
        self._need_bounds("reasons")
        wide = np.any(self._lo != self._hi, axis=1)
        return self._window(np.where(wide, self._reasons, 0).astype(np.uint8), x, y, width, height)

    def _need_bounds(self, function: str) -> None:
        if not self.with_bounds:
            raise ValueError(f"Framebuffer.{function}: this framebuffer computes no bounds (bounds=False); "
                             "make the Context with bounds=True to get them")

    def _window(self, data: np.ndarray, x: int, y: int, width: int, height: int) -> np.ndarray:
        if x < 0 or y < 0 or width < 0 or height < 0 or x + width > self.width or y + height > self.height:
            raise ValueError(
                f"Framebuffer: region x={x} y={y} {width}x{height} is outside the {self.width}x{self.height} buffer"
            )
        image = data.reshape((self.height, self.width) + data.shape[1:])
        return image[y : y + height, x : x + width].copy()


    # -- per-fragment operations ----------------------------------------------------------------

    def _resolve(self, frags: Fragments, rows: np.ndarray, depth_test: bool, passing: int, depth_write: bool) -> None:
        """§4.1.5 depth test and the colour write of the fragments ``rows`` (an index array), in
        primitive order at every pixel.

        Fragments are sorted by (pixel, primitive); round k applies every pixel's k-th fragment
        at once, so the loop runs as many times as the deepest pixel has fragments.  The numba
        engine (``resolve_kernel``), where numba imports, applies them one by one in that order:
        the same buffers.
        """
        sort = rows[np.lexsort((frags.order[rows], frags.pixel[rows]))]
        if numba_imports():
            from . import resolve_kernel

            resolve_kernel.resolve(sort, frags, depth_test, passing, depth_write,
                                   (self._color, self._lo, self._hi, self._reasons, self._depth, self._depth_lo,
                                    self._depth_hi, self._depth_key))
            return
        pixel = frags.pixel[sort]
        starts = np.flatnonzero(np.r_[True, pixel[1:] != pixel[:-1]])
        rank = np.arange(len(pixel)) - np.repeat(starts, np.diff(np.r_[starts, len(pixel)]))
        by_rank = sort[np.argsort(rank, kind="stable")]
        bounds = np.r_[0, np.cumsum(np.bincount(rank))]
        for k in range(len(bounds) - 1):
            self._apply(frags, by_rank[bounds[k] : bounds[k + 1]], depth_test, passing, depth_write)

    def _apply(self, frags: Fragments, rows: np.ndarray, depth_test: bool, passing: int, depth_write: bool) -> None:
        """Apply fragments ``rows`` (all at different pixels) to the buffers."""
        pix = frags.pixel[rows]
        if depth_test:
            same = (frags.depth_key[rows] == self._depth_key[pix]) & (self._depth_key[pix] != 0)
            predicted_depth = np.rint(frags.depth[rows]).astype(np.int64)
            relation = depth_relation(predicted_depth, self._depth[pix])
            possible = np.where(
                same,
                relation,
                depth_relations(frags.depth_lo[rows], frags.depth_hi[rows], self._depth_lo[pix], self._depth_hi[pix]),
            )
            passes = (relation & passing) != 0
            may_pass = (possible & passing) != 0
            must_pass = (possible & (7 ^ passing)) == 0
        else:
            passes = may_pass = must_pass = np.ones(len(rows), bool)
        written = frags.covered[rows] & passes
        must = frags.certain[rows] & must_pass
        may = may_pass & ~must

        self._color[pix[written]] = frags.color[rows[written]]
        lo, hi = frags.lo[rows], frags.hi[rows]
        self._lo[pix] = np.where(must[:, None], lo, np.where(may[:, None], np.minimum(self._lo[pix], lo), self._lo[pix]))
        self._hi[pix] = np.where(must[:, None], hi, np.where(may[:, None], np.maximum(self._hi[pix], hi), self._hi[pix]))
        why = frags.reasons[rows] | np.where(may & ~must_pass, DEPTH, 0).astype(np.uint8)
        self._reasons[pix] = np.where(must, why, np.where(may, self._reasons[pix] | why, self._reasons[pix]))
        if depth_write:
            self._depth[pix[written]] = np.rint(frags.depth[rows[written]]).astype(np.int64)
            dlo, dhi = frags.depth_lo[rows], frags.depth_hi[rows]
            self._depth_lo[pix] = np.where(must, dlo, np.where(may, np.minimum(self._depth_lo[pix], dlo), self._depth_lo[pix]))
            self._depth_hi[pix] = np.where(must, dhi, np.where(may, np.maximum(self._depth_hi[pix], dhi), self._depth_hi[pix]))
            self._depth_key[pix] = np.where(must, frags.depth_key[rows], np.where(may, 0, self._depth_key[pix]))

