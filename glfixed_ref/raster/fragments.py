"""Fragments: every (primitive, pixel) pair some conforming rasterizer may produce, with the
prediction and the bound at each, why a bound is wide (the reason bits), and the rule of shared
edges (§3.5.1)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

EDGE = 1
SPLIT = 2
TIE = 4
VERTEX = 8
DEPTH = 16
FACING = 32
#: The reason bits by name, for reports.
REASON_NAMES: dict[int, str] = {EDGE: "edge", SPLIT: "split", TIE: "tie", VERTEX: "vertex", DEPTH: "depth",
                                FACING: "facing"}



@dataclass
class Fragments:
    """Every (primitive, pixel) pair that some conforming rasterizer may produce; F rows.

    pixel: (F,) flat index ``y * width + x``.  order: (F,) the primitive's index in the draw.
    covered: (F,) llvmpipe's rule covers the pixel (the prediction); certain: (F,) every
        conforming rasterizer does.  color, lo, hi: (F, 4) uint8, the predicted byte and the bound.
    reasons: (F,) uint8 bit mask.  depth: (F,) float64 predicted depth in counts (z * DEPTH_MAX);
        depth_lo, depth_hi: (F,) int64, the fixed-point depths any implementation may store;
        depth_key: (F,) int64, equal for fragments whose depth is bitwise the same by invariance
        (the same primitive drawn again, or a constant depth), 0 for none.
    edge_key: (F,) int64, for a fragment uncertain only because its centre is near one edge, that
        edge's identity (its two exact endpoints, either way round), 0 for none; edge_side: (F,)
        int8, on which side of that edge (taken in a fixed direction) its polygon lies.
    """

    pixel: np.ndarray
    order: np.ndarray
    covered: np.ndarray
    certain: np.ndarray
    color: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    reasons: np.ndarray
    depth: np.ndarray
    depth_lo: np.ndarray
    depth_hi: np.ndarray
    depth_key: np.ndarray
    edge_key: np.ndarray
    edge_side: np.ndarray

    @staticmethod
    def concatenate(parts: Sequence[Fragments]) -> Fragments:
        """The fragments of ``parts``, one after the other (the one part itself where there is one)."""
        if len(parts) == 1:
            return parts[0]
        names = Fragments.__dataclass_fields__
        return Fragments(**{name: np.concatenate([getattr(p, name) for p in parts]) for name in names})

    def take(self, rows: np.ndarray) -> Fragments:
        """The fragments ``rows`` (an index or a mask)."""
        return Fragments(**{name: getattr(self, name)[rows] for name in Fragments.__dataclass_fields__})



#: Odd 64-bit multipliers of the hash of coordinates (FNV-style mixing, one per column in turn).
_HASH = [np.uint64(m) for m in (0x100000001B3, 0x9E3779B97F4A7C15, 0xC2B2AE3D27D4EB4F, 0x165667B19E3779F9)]


def hash_rows(values: np.ndarray) -> np.ndarray:
    """A 64-bit hash of each row's float64 bits, wrapping: values (P, m); returns (P,) int64."""
    key = np.zeros(len(values), np.uint64)
    with np.errstate(over="ignore"):
        for column in range(values.shape[1]):
            bits = np.ascontiguousarray(values[:, column], np.float64).view(np.uint64)
            key = (key ^ bits) * _HASH[column % len(_HASH)]
    return key.view(np.int64)


def edge_identities(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each polygon edge's identity and the polygon's side of it.

    x, y: (P, n) exact window coordinates; edge k runs from vertex k to k + 1.  Returns key (P, n)
    int64, equal for edges with the same two endpoints either way round (never 0), and side
    (P, n) int8: +1 where the polygon lies left of the edge taken from its smaller endpoint
    (lexicographically) to its larger, -1 where it lies right.
    """
    bx, by = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
    forward = (x < bx) | ((x == bx) & (y < by))
    area = np.sum(x * by - bx * y, axis=1)
    side = np.where(forward, 1, -1) * np.where(area < 0, -1, 1)[:, None]
    ends = np.stack([np.where(forward, x, bx), np.where(forward, y, by), np.where(forward, bx, x),
                     np.where(forward, by, y)], axis=-1)
    key = hash_rows(ends.reshape(-1, 4)).reshape(x.shape)
    return key | 1, side.astype(np.int8)


def merge_shared_edges(frags: Fragments) -> np.ndarray:
    """§3.5.1: "if two polygons lie on either side of a common edge (with identical endpoints) on
    which a fragment center lies, then exactly one of the polygons results in the production of
    the fragment".  Two fragments at one pixel, each uncertain only of the same edge, from polygons
    on either side of it, and consecutive in that pixel's primitive order, become one: certainly
    written, with the prediction of the one llvmpipe's rule covers and the hull of both bounds.
    The later fragment takes the merged values, in place (``frags`` is a draw's own), and the
    earlier is dropped: returns the rows (F',) int64 of the fragments kept, in order.
    """
    every = np.arange(len(frags.pixel))
    candidates = np.flatnonzero(frags.edge_key != 0)
    if len(candidates) < 2:
        return every
    by_pixel = np.lexsort((frags.order, frags.pixel))
    rank = np.empty(len(by_pixel), np.int64)
    rank[by_pixel] = np.arange(len(by_pixel))       # consecutive in a pixel's order <=> ranks differ by 1
    c = candidates[np.lexsort((frags.order[candidates], frags.edge_key[candidates], frags.pixel[candidates]))]
    group = np.r_[True, (frags.pixel[c][1:] != frags.pixel[c][:-1]) | (frags.edge_key[c][1:] != frags.edge_key[c][:-1])]
    size = np.diff(np.r_[np.flatnonzero(group), len(c)])
    pairs = np.flatnonzero(group)[size == 2]
    first, later = c[pairs], c[pairs + 1]
    ok = (frags.edge_side[first] != frags.edge_side[later]) & (rank[later] == rank[first] + 1)
    first, later = first[ok], later[ok]
    if not len(first):
        return every
    own = frags.covered[first]                      # the earlier one is llvmpipe's
    for name in ("color", "depth", "depth_key"):
        values = getattr(frags, name)
        values[later] = np.where(own[:, None] if values.ndim == 2 else own, values[first], values[later])
    frags.covered[later] |= own
    frags.certain[later] = True
    differ = np.any((frags.lo[first] != frags.lo[later]) | (frags.hi[first] != frags.hi[later]), axis=1)
    frags.lo[later] = np.minimum(frags.lo[first], frags.lo[later])
    frags.hi[later] = np.maximum(frags.hi[first], frags.hi[later])
    frags.reasons[later] = ((frags.reasons[first] | frags.reasons[later]) & ~np.uint8(EDGE)) | np.where(differ, EDGE, 0).astype(np.uint8)
    frags.depth_lo[later] = np.minimum(frags.depth_lo[first], frags.depth_lo[later])
    frags.depth_hi[later] = np.maximum(frags.depth_hi[first], frags.depth_hi[later])
    keep = np.ones(len(frags.pixel), bool)
    keep[first] = False
    return np.flatnonzero(keep)
