"""What the rasterizer takes: a primitive after clipping, facing and culling (``RasterPrimitive``),
a draw's convex polygons as arrays (``Polygons``), the triangles a polygon may be split into
(§3.5.1), and the fragment stage a per-pixel shaded polygon carries (``FragmentShader``)."""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import ClassVar, Literal, Protocol, TypeVar

import numpy as np

from .fragments import SPLIT


class FragmentShader(Protocol):
    """Per-pixel shading as a fragment stage (``shading.PerPixel``): what a polygon's vertices
    carry instead of colours, and how interpolated values become a fragment's colour.

    attributes: (n, K) the vertex inputs that the rasterizer interpolates perspective-correctly.
    """

    @property
    def attributes(self) -> np.ndarray: ...

    def shade(self, inputs: np.ndarray, error: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Colours of F fragments from their interpolated inputs (F, K), each within ``error``
        (F, K): value, low, high (F, 4)."""
        ...


@dataclass(frozen=True)
class RasterPrimitive:
    """One primitive after clipping, facing and culling, ready to rasterize.

    kind: "point", "line" (a segment of width 1: its two ends) or "polygon"
        (a convex polygon, n >= 3, vertices in order, either orientation).
    window: (n, 3) float64 window x, y (pixels, origin bottom-left) and z in [0, 1].
    clip_w: (n,) float64 clip-space w of each vertex, for perspective-correct interpolation.
    color: (n, 4) float64 RGBA in [0, 1], the model's best colour of each vertex, clamped and of
        the right face; under GL_FLAT every row is the provoking vertex's colour.
    color_lo, color_hi: (n, 4) float64, ``color_lo <= color <= color_hi``: the lowest and highest
        colour the spec allows at each vertex.
    split_free: True for quads and polygons: the implementation may triangulate any way.
    point_size: the point size (kind "point"), >= 1.
    per_pixel: for a lit polygon under ``Context.shading = "phong"``, the inputs that the
        rasterizer interpolates and lights at each fragment (``shading.py``); None (the colours
        above are interpolated, Gouraud shading) otherwise.
    bound_only: True for another way an implementation may rasterize part of the drawing than
        the predicted one (a quad clipped, then split, where the prediction splits it first; a
        polygon facing the other way): its fragments only widen the bounds, with the reason
        ``bound_reason``, and never write the prediction.
    optional: True for a polygon the implementation may leave out, its area being within
        rounding of 0 (it may find it zero, or facing the way it culls; FACING): its fragments
        are written in the prediction, but not surely.
    position_error: (n,) px, how far an implementation's window x and y of each vertex may sit
        from ``window`` through the rounding of the vertex transform (large where its terms
        cancel); the viewport transform's own rounding (``window_error``) comes on top.  None: 0.
    """

    kind: Literal["point", "line", "polygon"]
    window: np.ndarray
    clip_w: np.ndarray
    color: np.ndarray
    color_lo: np.ndarray
    color_hi: np.ndarray
    split_free: bool
    point_size: float = 1.0
    per_pixel: FragmentShader | None = None
    bound_only: bool = False
    position_error: np.ndarray | None = None
    optional: bool = False
    bound_reason: int = SPLIT

    def moved(self) -> np.ndarray:
        """(n,) ``position_error``, zeros where None."""
        return np.zeros(len(self.window)) if self.position_error is None else np.asarray(self.position_error, float)

    def __post_init__(self) -> None:
        n = len(self.window)
        minimum = {"point": 1, "line": 2, "polygon": 3}.get(self.kind)
        if minimum is None:
            raise ValueError(f"RasterPrimitive.kind: got {self.kind!r}; expected 'point', 'line' or 'polygon'")
        if n < minimum:
            raise ValueError(f"RasterPrimitive: a {self.kind} needs at least {minimum} vertices; got {n}")
        expected = {"window": (n, 3), "clip_w": (n,), "color": (n, 4), "color_lo": (n, 4), "color_hi": (n, 4)}
        if self.position_error is not None:
            expected["position_error"] = (n,)
        for name, shape in expected.items():
            got = np.shape(getattr(self, name))
            if got != shape:
                raise ValueError(f"RasterPrimitive.{name}: expected shape {shape} for {n} vertices; got {got}")


@dataclass(frozen=True)
class Polygons:
    """P convex polygons of n vertices each, in draw order: RasterPrimitive's polygons as arrays.

    window: (P, n, 3) window x, y (px) and z; clip_w: (P, n); colors: (P, n, 3, 4) each
    vertex's color, color_lo and color_hi; position_error: (P, n) px;
    split_free, bound_only, optional: (P,) bool; bound_reason: (P,) uint8; each as
    RasterPrimitive's field of the same name.  per_pixel:
    the draw's per-pixel shading (its plan and tier; every polygon is shaded so), with
    attributes (P, n, K) each polygon's vertex inputs; None for Gouraud shading.
    """

    window: np.ndarray
    clip_w: np.ndarray
    colors: np.ndarray
    position_error: np.ndarray
    split_free: np.ndarray
    bound_only: np.ndarray
    optional: np.ndarray
    bound_reason: np.ndarray
    per_pixel: FragmentShader | None = None
    attributes: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.window)

    @staticmethod
    def of(prims: Sequence[RasterPrimitive]) -> Polygons:
        """Polygons of the same vertex count, all shaded per pixel or none, stacked."""
        def stack(name: str) -> np.ndarray:
            return np.stack([getattr(p, name) for p in prims])
        shading = prims[0].per_pixel
        colors = np.stack([np.stack([p.color, p.color_lo, p.color_hi], axis=1) for p in prims])
        return Polygons(stack("window"), stack("clip_w"), colors, np.stack([p.moved() for p in prims]), stack("split_free"), stack("bound_only"),
                        stack("optional"), stack("bound_reason").astype(np.uint8), shading,
                        None if shading is None else np.stack([p.per_pixel.attributes for p in prims]))  # type: ignore[union-attr]

    @staticmethod
    def concatenate(parts: Sequence[Polygons]) -> Polygons:
        """Polygons of the same vertex count and shading, one after the other."""
        if len(parts) == 1:
            return parts[0]
        arrays = {name: np.concatenate([getattr(p, name) for p in parts]) for name in _POLYGON_ARRAYS}
        attributes = None if parts[0].per_pixel is None else np.concatenate([p.attributes for p in parts if p.attributes is not None])
        return Polygons(**arrays, per_pixel=parts[0].per_pixel, attributes=attributes)

    def take(self, rows: np.ndarray | slice) -> Polygons:
        """The polygons ``rows`` (an index array, a mask or a slice)."""
        arrays = {name: getattr(self, name)[rows] for name in _POLYGON_ARRAYS}
        return Polygons(**arrays, per_pixel=self.per_pixel,
                        attributes=None if self.attributes is None else self.attributes[rows])


class _Rows:
    """A batch of primitives as arrays with a row each (``ROWS`` names them): taken in part or
    joined whole."""

    ROWS: ClassVar[tuple[str, ...]]

    def __len__(self) -> int:
        return len(getattr(self, self.ROWS[0]))

    def take(self: R, rows: np.ndarray | slice) -> R:
        """The primitives ``rows`` (an index array, a mask or a slice)."""
        return replace(self, **{name: getattr(self, name)[rows] for name in self.ROWS})  # type: ignore[type-var]

    @classmethod
    def concatenate(cls: type[R], parts: Sequence[R]) -> R:
        """Batches of one kind (and one size, for points), one after the other."""
        if len(parts) == 1:
            return parts[0]
        return replace(parts[0], **{name: np.concatenate([getattr(p, name) for p in parts]) for name in cls.ROWS})  # type: ignore[type-var]


R = TypeVar("R", bound=_Rows)


@dataclass(frozen=True)
class Points(_Rows):
    """P points of one size, in draw order: RasterPrimitive's points as arrays.

    window: (P, 3) window x, y (px) and z; color, color_lo, color_hi: (P, 4); position_error:
    (P,) px; size: the point size (>= 1), as RasterPrimitive's fields of those names.
    """

    window: np.ndarray
    color: np.ndarray
    color_lo: np.ndarray
    color_hi: np.ndarray
    position_error: np.ndarray
    size: float
    ROWS: ClassVar[tuple[str, ...]] = ("window", "color", "color_lo", "color_hi", "position_error")

    @staticmethod
    def of(prims: Sequence[RasterPrimitive]) -> Points:
        """Points of one size given one by one, stacked."""
        return Points(np.stack([p.window[0] for p in prims]), np.stack([p.color[0] for p in prims]),
                      np.stack([p.color_lo[0] for p in prims]), np.stack([p.color_hi[0] for p in prims]),
                      np.stack([p.moved()[0] for p in prims]), prims[0].point_size)


@dataclass(frozen=True)
class Lines(_Rows):
    """L line segments of width 1, in draw order: RasterPrimitive's lines as arrays.

    window: (L, 2, 3) its ends' window x, y (px) and z; clip_w: (L, 2); color, color_lo,
    color_hi: (L, 2, 4); position_error: (L, 2) px; as RasterPrimitive's fields of those names.
    """

    window: np.ndarray
    clip_w: np.ndarray
    color: np.ndarray
    color_lo: np.ndarray
    color_hi: np.ndarray
    position_error: np.ndarray
    ROWS: ClassVar[tuple[str, ...]] = ("window", "clip_w", "color", "color_lo", "color_hi", "position_error")

    @staticmethod
    def of(prims: Sequence[RasterPrimitive]) -> Lines:
        """Segments given one by one, stacked."""
        def stack(name: str) -> np.ndarray:
            return np.stack([getattr(p, name)[:2] for p in prims])
        return Lines(stack("window"), stack("clip_w"), stack("color"), stack("color_lo"), stack("color_hi"),
                     np.stack([p.moved()[:2] for p in prims]))


_POLYGON_ARRAYS = ("window", "clip_w", "colors", "position_error", "split_free", "bound_only", "optional",
                   "bound_reason")



#: A split-free polygon with more vertices than this takes the spec's own bound, any convex
#: combination of its vertex colours (§3.5.1), instead of the hull over every triangle of some
#: triangulation (C(n, 3) candidates at every fragment).  Under per-pixel shading such a polygon's
#: bound follows the predicted fan only.
MAX_SPLIT_VERTICES = 8


def fan_triangles(n: int) -> list[tuple[int, int, int]]:
    """The fan from vertex 0 of a convex n-gon: (0, 1, 2), (0, 2, 3), ..."""
    return [(0, i, i + 1) for i in range(1, n - 1)]


@functools.cache
def candidate_triangles(n: int, split_free: bool) -> tuple[np.ndarray, np.ndarray]:
    """The triangles an implementation may split a convex n-gon into (§3.5.1).

    llvmpipe splits ``glBegin`` quads and polygons as a fan from vertex 0 (v0-v2 for a quad);
    softpipe and ``glDrawElements`` quads take v1-v3.  Where the split is free, every triangle of
    some triangulation may hold a pixel: in a convex polygon that is every triple of vertices
    (up to MAX_SPLIT_VERTICES vertices; beyond, the fan, and the caller widens to the hull).
    Returns (triples (T, 3) int64, fan (T,) bool: the triangle is in llvmpipe's fan).
    """
    fan = fan_triangles(n)
    every = split_free and 3 < n <= MAX_SPLIT_VERTICES
    triples = list(itertools.combinations(range(n), 3)) if every else fan
    return np.array(triples, dtype=np.int64), np.array([t in fan for t in triples])

