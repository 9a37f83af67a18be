"""Polygon fragments (§3.5.1): a draw's convex polygons grouped by vertex count, split freedom and
box size, each group's coverage over its boxes and its colour and depth at the centres some
rasterizer may cover."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..tiers import numba_imports
from .coverage import compiled_coverage, coverage_band, covered_by_rasterizer
from .depth import depth_counts_bounds, depth_keys
from .fragments import EDGE, FACING, SPLIT, Fragments, edge_identities
from .interpolation import interpolate
from .primitives import MAX_SPLIT_VERTICES, Polygons, candidate_triangles
from .profiles import Target
from .rounding import FLOAT32_ROUNDOFF, PLANE_ROUNDINGS, interpolation_vertices, rgba8_bounds


def _box_size(extent: np.ndarray) -> np.ndarray:
    """Pixels of square box to hold a polygon of that extent (P, 2) (with a margin of a pixel
    either side): the next power of two, at least 4, so that few boxes share a size (each size
    is one group of array operations); returns (P,)."""
    size = np.ceil(extent.max(axis=-1)).astype(np.int64) + 3
    return np.maximum(4, 2 ** np.ceil(np.log2(np.maximum(size, 1))).astype(np.int64))


def polygon_fragments(target: Target, batches: Sequence[tuple[Polygons, np.ndarray]]) -> list[Fragments]:
    """Group polygons by vertex count, shading, split freedom and bounding-box size; rasterize
    each group at once.  batches: each Polygons with its polygons' orders in the draw (P,)."""
    by_kind: dict[tuple[int, bool], list[tuple[Polygons, np.ndarray]]] = {}
    for polys, orders in batches:
        by_kind.setdefault((polys.window.shape[1], polys.per_pixel is not None), []).append((polys, orders))
    fragments = []
    for (n, _), parts in by_kind.items():
        polys = Polygons.concatenate([p for p, _ in parts])
        orders = np.concatenate([o for _, o in parts])
        xy = polys.window[..., :2]
        box = _box_size(xy.max(axis=1) - xy.min(axis=1))                 # (P,)
        # One integer per (split freedom, box size, bound only), ordered as those triples are.
        keys = ((polys.split_free & (n > 3)).astype(np.int64) << 40) | (box << 1) | polys.bound_only
        unique, group = np.unique(keys, return_inverse=True)
        for j, key in enumerate(unique.tolist()):
            split_free, side, bound_only = key >> 40, (key >> 1) & ((1 << 39) - 1), key & 1
            if bound_only and not target.bounds:
                continue                              # they only widen the bounds
            rows = np.flatnonzero(group == j)
            fragments.append(_polygon_group(target, polys.take(rows), orders[rows], n, bool(split_free), int(side),
                                                 int(side), bool(bound_only)))
    return fragments


def _polygon_group(target: Target, polys: Polygons, orders: np.ndarray, n: int, split_free: bool, bw: int, bh: int,
                   bound_only: bool) -> Fragments:
    """Fragments of P convex n-gons whose bounding boxes fit in bw x bh pixels; orders (P,)
    their places in the draw.

    Coverage is evaluated over each polygon's box, (P, H, W); colour and depth only at the F
    centres some rasterizer may cover.  Polygons shaded per pixel share the plan of one draw.
    """
    window, clip_w, moved = polys.window, polys.clip_w, polys.position_error     # (P, n, 3), (P, n), (P, n)
    color = np.stack([polys.color, polys.color_lo, polys.color_hi], axis=1)    # (P, 3, n, 4)
    x, y, z = window[..., 0], window[..., 1], window[..., 2]
    ox = np.floor(x.min(axis=1) - 1).astype(np.int64)  # (P,) box origin, pixels
    oy = np.floor(y.min(axis=1) - 1).astype(np.int64)
    px = ox[:, None, None] + np.arange(bw)[None, None, :] + np.zeros((1, bh, 1), np.int64)  # (P, H, W)
    py = oy[:, None, None] + np.arange(bh)[None, :, None] + np.zeros((1, 1, bw), np.int64)
    inside_buffer = (px >= 0) & (px < target.width) & (py >= 0) & (py < target.height)

    if numba_imports():
        covered, maybe, certain, single = compiled_coverage(target.rasterizer, x, y, moved, ox, oy, bh, bw)
    else:
        covered = covered_by_rasterizer(target.rasterizer, x, y, px, py)
        edges = np.arange(n), (np.arange(n) + 1) % n
        maybe, certain, single = coverage_band(target.rasterizer, x[:, None, None], y[:, None, None], moved[:, None, None],
                                                     px + 0.5, py + 0.5, *edges)
    if not target.bounds:
        maybe, certain, single = covered, covered, np.full(covered.shape, -1)
    p, r, c = np.nonzero(inside_buffer & (maybe | covered))
    certain, single = certain[p, r, c], single[p, r, c]
    optional = polys.optional[p]
    if bound_only:
        covered[:] = False
        certain[:] = False
        single[:] = -1
    edge = np.where(certain, 0, EDGE).astype(np.uint8)
    certain &= ~optional
    single = np.where(optional, -1, single)
    edge_keys, edge_sides = edge_identities(x, y)
    shared = single >= 0
    edge_key = np.where(shared, edge_keys[p, np.maximum(single, 0)], 0)
    edge_side = np.where(shared, edge_sides[p, np.maximum(single, 0)], 0).astype(np.int8)

    triples, fan = candidate_triangles(n, split_free and target.bounds)
    shading = None if polys.per_pixel is None else (polys.per_pixel, polys.attributes[p])  # type: ignore[index]
    ix, iy, imoved = interpolation_vertices(target.rasterizer, x[p], y[p], moved[p])
    frag = interpolate(
            target,
        ix, iy, z[p], clip_w[p], imoved, color[p], triples, fan, px[p, r, c] + 0.5, py[p, r, c] + 0.5, shading
    )
    if split_free and n > MAX_SPLIT_VERTICES and polys.per_pixel is None:
        low, high = color[p, 1].min(axis=1), color[p, 2].max(axis=1)  # (F, 4) the vertex colours' hull
        hull_lo, hull_hi = rgba8_bounds(low, high, PLANE_ROUNDINGS * FLOAT32_ROUNDOFF * np.abs(high))
        widened = np.any((hull_lo < frag["lo"]) | (hull_hi > frag["hi"]), axis=1)
        frag["lo"], frag["hi"] = np.minimum(frag["lo"], hull_lo), np.maximum(frag["hi"], hull_hi)
        frag["reasons"] = frag["reasons"] | np.where(widened, SPLIT, 0).astype(np.uint8)
    keys = depth_keys(window)
    return Fragments(
        pixel=py[p, r, c] * target.width + px[p, r, c],
        order=orders[p],
        covered=covered[p, r, c],
        certain=certain,
        color=frag["color"],
        lo=frag["lo"],
        hi=frag["hi"],
        reasons=frag["reasons"] | (polys.bound_reason[p] if bound_only
                                   else edge | np.where(optional, FACING, 0).astype(np.uint8)),
        depth=frag["depth"],
        depth_lo=depth_counts_bounds(frag["depth_lo"], frag["depth_err"])[0],
        depth_hi=depth_counts_bounds(frag["depth_hi"], frag["depth_err"])[1],
        depth_key=keys[p],
        edge_key=edge_key,
        edge_side=edge_side,
    )
