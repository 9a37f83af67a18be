"""Polygon fragments (§3.5.1): a draw's convex polygons grouped by vertex count, split freedom and
box size, each group's coverage over its boxes and its colour and depth at the centres some
rasterizer may cover."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .coverage import polygon_cells
from .depth import depth_counts_bounds, depth_keys
from .fragments import EDGE, FACING, SPLIT, Fragments, edge_identities
from .interpolation import Corners, interpolate
from .primitives import MAX_SPLIT_VERTICES, Polygons, candidate_triangles
from .profiles import Target
from .rounding import FLOAT32_ROUNDOFF, PLANE_ROUNDINGS, interpolation_vertices, rgba8_bounds


def polygon_fragments(target: Target, batches: Sequence[tuple[Polygons, np.ndarray]]) -> list[Fragments]:
    """Group polygons by vertex count, shading and split freedom; rasterize each group at once
    (without bounds, leaving out those that only widen them).  batches: each Polygons with its
    polygons' orders in the draw (P,)."""
    by_kind: dict[tuple[int, bool], list[tuple[Polygons, np.ndarray]]] = {}
    for polys, orders in batches:
        by_kind.setdefault((polys.window.shape[1], polys.per_pixel is not None), []).append((polys, orders))
    fragments = []
    for (n, _), parts in by_kind.items():
        polys = Polygons.concatenate([p for p, _ in parts])
        orders = np.concatenate([o for _, o in parts])
        if not target.bounds and polys.bound_only.any():
            kept = np.flatnonzero(~polys.bound_only)
            polys, orders = polys.take(kept), orders[kept]
        split_free = polys.split_free & (n > 3)
        for free in (False, True):
            rows = np.flatnonzero(split_free == free)
            if len(rows):
                part = polys if len(rows) == len(polys) else polys.take(rows)
                fragments.append(_polygon_group(target, part, orders[rows], n, free))
    return fragments


def _polygon_group(target: Target, polys: Polygons, orders: np.ndarray, n: int, split_free: bool) -> Fragments:
    """Fragments of P convex n-gons; orders (P,) their places in the draw.  Those ``bound_only``
    only widen the bounds: none of their fragments is covered or certain.

    Coverage is evaluated at the centres about each polygon's bounding box
    (``coverage.polygon_cells``); colour and depth only at the F centres some rasterizer may
    cover.  Polygons shaded per pixel share the plan of one draw.
    """
    window, clip_w, moved = polys.window, polys.clip_w, polys.position_error     # (P, n, 3), (P, n), (P, n)
    color = polys.colors                                                         # (P, n, 3, 4)
    x, y, z = window[..., 0], window[..., 1], window[..., 2]
    p, cell_x, cell_y, covered, certain, single = polygon_cells(target.rasterizer, x, y, moved, target.width,
                                                                target.height, target.bounds)
    optional, bound_only = polys.optional[p], polys.bound_only[p]
    covered &= ~bound_only
    certain &= ~bound_only
    edge = np.where(certain, 0, EDGE).astype(np.uint8)
    certain &= ~optional
    single = np.where(optional | bound_only, -1, single)
    # The one edge a fragment is uncertain of, where it is one: identified for merge_shared_edges.
    shared = np.flatnonzero(single >= 0)
    of_shared, polygon = np.unique(p[shared], return_inverse=True)
    edge_keys, edge_sides = edge_identities(x[of_shared], y[of_shared])
    edge_key, edge_side = np.zeros(len(p), np.int64), np.zeros(len(p), np.int8)
    edge_key[shared], edge_side[shared] = edge_keys[polygon, single[shared]], edge_sides[polygon, single[shared]]

    triples, fan = candidate_triangles(n, split_free and target.bounds)
    shading = None if polys.per_pixel is None else (polys.per_pixel, polys.attributes[p])  # type: ignore[index]
    ix, iy, imoved = interpolation_vertices(target.rasterizer, x, y, moved)
    frag = interpolate(target, Corners(ix, iy, z, clip_w, imoved, color), p, triples, fan, cell_x + 0.5, cell_y + 0.5,
                       shading)
    if split_free and n > MAX_SPLIT_VERTICES and polys.per_pixel is None:
        low, high = color[p, :, 1].min(axis=1), color[p, :, 2].max(axis=1)  # (F, 4) the vertex colours' hull
        hull_lo, hull_hi = rgba8_bounds(low, high, PLANE_ROUNDINGS * FLOAT32_ROUNDOFF * np.abs(high))
        widened = np.any((hull_lo < frag["lo"]) | (hull_hi > frag["hi"]), axis=1)
        frag["lo"], frag["hi"] = np.minimum(frag["lo"], hull_lo), np.maximum(frag["hi"], hull_hi)
        frag["reasons"] = frag["reasons"] | np.where(widened, SPLIT, 0).astype(np.uint8)
    keys = depth_keys(window)
    return Fragments(
        pixel=cell_y * target.width + cell_x,
        order=orders[p],
        covered=covered,
        certain=certain,
        color=frag["color"],
        lo=frag["lo"],
        hi=frag["hi"],
        reasons=frag["reasons"] | np.where(bound_only, polys.bound_reason[p],
                                           edge | np.where(optional, FACING, 0).astype(np.uint8)).astype(np.uint8),
        depth=frag["depth"],
        depth_lo=depth_counts_bounds(frag["depth_lo"], frag["depth_err"])[0],
        depth_hi=depth_counts_bounds(frag["depth_hi"], frag["depth_err"])[1],
        depth_key=keys[p],
        edge_key=edge_key,
        edge_side=edge_side,
    )
