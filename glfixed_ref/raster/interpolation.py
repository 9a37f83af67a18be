"""Interpolation (§3.5.1, eq. 3.4): a fragment's colour and depth from its polygon's vertices,
perspective-correct, over every triangle the polygon may be split into, with the float32 error of
the plane equations (docs/BOUNDS.md, "Interpolation"); a per-pixel shaded polygon's inputs are
interpolated instead and lit by its fragment stage (``primitives.FragmentShader``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..parallel import each, ranges
from ..tiers import numba_imports
from .coverage import coverage_band
from .depth import DEPTH_MAX
from .fragments import SPLIT, TIE, VERTEX
from .primitives import FragmentShader
from .profiles import Target
from .rounding import CONSTANT_ROUNDINGS, FLOAT32_ROUNDOFF, PLANE_ROUNDINGS, color_to_rgba8, rgba8_bounds


@dataclass(frozen=True)
class Corners:
    """The vertices of P polygons of n each, as interpolation takes them: x, y, z, clip_w, moved
    (P, n) their window x, y (px), z, clip w and ``RasterPrimitive.position_error`` (px); color
    (P, n, 3, 4) their best, lowest and highest colours."""

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    clip_w: np.ndarray
    moved: np.ndarray
    color: np.ndarray

    def take(self, rows: np.ndarray) -> Corners:
        """The polygons ``rows`` (an index array), in that order."""
        return Corners(self.x[rows], self.y[rows], self.z[rows], self.clip_w[rows], self.moved[rows], self.color[rows])


def interpolate(target: Target, corners: Corners, of: np.ndarray, triples: np.ndarray, fan: np.ndarray,
                cx: np.ndarray, cy: np.ndarray, shading: tuple[FragmentShader, np.ndarray] | None = None
                ) -> dict[str, np.ndarray]:
    """§3.5.1 eq. 3.4 (perspective-correct barycentric interpolation) over candidate triangles.

    P polygons: ``corners``.  F fragments: of (F,) each one's polygon; cx, cy: (F,) its centre.  triples: (T, 3)
    the candidate triangles; fan: (T,) which ones llvmpipe uses.  The prediction comes from the
    fan triangle holding the centre; the bounds from every candidate that may hold it.
    shading: per-pixel shading's (FragmentShader of the draw, (F, n, K) each fragment's vertex
    inputs): the inputs are interpolated instead of the colours and lit at each fragment
    (``shading.py``).  Returns (F,) arrays: color, lo, hi (F, 4) uint8, reasons uint8, depth
    (predicted counts), depth_lo, depth_hi, depth_err (counts).
    """
    if shading is None and numba_imports():
        from . import interpolation_kernel

        count = len(cx)
        out: dict[str, np.ndarray] = {"color": np.empty((count, 4), np.uint8), "lo": np.empty((count, 4), np.uint8),
               "hi": np.empty((count, 4), np.uint8), "reasons": np.empty(count, np.uint8),
               **{name: np.empty(count) for name in ("depth", "depth_lo", "depth_hi", "depth_err")}}
        x, y, z, clip_w, moved, color, cx, cy = (np.ascontiguousarray(a, np.float64) for a in (
            corners.x, corners.y, corners.z, corners.clip_w, corners.moved, corners.color, cx, cy))
        of, triples, fan = np.ascontiguousarray(of, np.int64), np.ascontiguousarray(triples, np.int64), \
            np.ascontiguousarray(fan)

        def fragments(begin: int, end: int) -> None:       # each range fills its own rows
            interpolation_kernel.interpolate_fragments(
                x, y, z, clip_w, moved, color, of[begin:end], triples, fan, cx[begin:end], cy[begin:end],
                target.bounds, target.rasterizer.exact_snapping, target.rasterizer.subpixel_bits,
                *(values[begin:end] for values in out.values()))

        each(fragments, ranges(count, interpolation_kernel.THREAD_MINIMUM))
        return out
    value, low, high, error, depth, depth_err, accepted, best = candidate_values(
        target, corners.take(of), triples, fan, cx, cy, shading)
    rows = np.arange(len(cx))
    chosen = value[rows, best]
    predicted = color_to_rgba8(np.clip(chosen, 0, 1))
    exact_lo, exact_hi = rgba8_bounds(chosen, chosen, error[rows, best])
    own_lo, own_hi = rgba8_bounds(low[rows, best], high[rows, best], error[rows, best])
    held = accepted[..., None]
    split_lo, split_hi = rgba8_bounds(
        np.min(np.where(held, low, np.inf), axis=1),
        np.max(np.where(held, high, -np.inf), axis=1),
        np.max(np.where(held, error, 0.0), axis=1),
    )
    reasons = (
        np.where(np.any(exact_lo != exact_hi, axis=-1), TIE, 0)
        | np.where(np.any((own_lo != exact_lo) | (own_hi != exact_hi), axis=-1), VERTEX, 0)
        | np.where(np.any((split_lo != own_lo) | (split_hi != own_hi), axis=-1), SPLIT, 0)
    ).astype(np.uint8)
    return {
        "color": predicted,
        "lo": np.minimum(split_lo, predicted),
        "hi": np.maximum(split_hi, predicted),
        "reasons": reasons,
        "depth": depth[rows, best],
        "depth_lo": np.min(np.where(accepted, depth, np.inf), axis=1),
        "depth_hi": np.max(np.where(accepted, depth, -np.inf), axis=1),
        "depth_err": np.max(np.where(accepted, depth_err, 0.0), axis=1),
    }


def candidate_values(target: Target, corners: Corners, triples: np.ndarray, fan: np.ndarray, cx: np.ndarray,
                     cy: np.ndarray, shading: tuple[FragmentShader, np.ndarray] | None = None
                     ) -> tuple[np.ndarray, ...]:
    """Each fragment's colour and depth in each of its candidate triangles, by numpy: the
    arguments are ``interpolate``'s, ``corners`` each fragment's polygon's (F rows);
    ``interpolation_kernel`` is numba's engine of the same, without per-pixel shading.

    Returns value, low, high, error (F, T, 4): the colour, its lowest and highest value from the
    vertex bounds, and the float32 error of evaluating it; depth, depth_err (F, T) in counts;
    accepted (F, T) bool, the candidates that may hold the centre; best (F,) the fan triangle
    that holds it (the prediction's).  Sums of three terms are written out, in the order the
    numba engine takes them too.
    """
    tx, ty, tz, tw, tm = (np.take(v, triples, axis=1)
                          for v in (corners.x, corners.y, corners.z, corners.clip_w, corners.moved))  # (F, T, 3)
    color = corners.color
    tc = np.take(color, triples, axis=1).transpose(0, 3, 1, 2, 4)  # (F, 3, T, 3, 4): best, lowest, highest
    ccx, ccy = cx[:, None], cy[:, None]  # (F, 1)
    area = (tx[..., 1] - tx[..., 0]) * (ty[..., 2] - ty[..., 0]) - (tx[..., 2] - tx[..., 0]) * (ty[..., 1] - ty[..., 0])
    nondegenerate = area != 0  # (F, T)
    safe_area = np.where(nondegenerate, area, 1.0)
    # lam[i]: twice the signed area of (p, v_{i+1}, v_{i+2}) over twice the triangle's.
    lam = np.stack(
        [
            ((tx[..., j] - ccx) * (ty[..., k] - ccy) - (tx[..., k] - ccx) * (ty[..., j] - ccy)) / safe_area
            for j, k in ((1, 2), (2, 0), (0, 1))
        ],
        axis=-1,
    )  # (F, T, 3)
    lam = np.where(nondegenerate[..., None], lam, 0.0)
    maybe = (coverage_band(target.rasterizer, tx, ty, tm, ccx, ccy, np.array([1, 2, 0]), np.array([2, 0, 1]))[0]
             if target.bounds else np.zeros(tx.shape[:2], bool))
    # signed distance (px) of the centre inside each edge; the edge opposite v_i is v_{i+1} v_{i+2}
    opposite = np.hypot(np.roll(tx, -1, axis=-1) - np.roll(tx, -2, axis=-1), np.roll(ty, -1, axis=-1) - np.roll(ty, -2, axis=-1))
    distance = np.min(lam * np.abs(area)[..., None] / np.where(opposite > 0, opposite, 1.0), axis=-1)
    distance = np.where(nondegenerate, distance, -np.inf)
    best = np.argmax(np.where(fan, distance, -np.inf), axis=1)  # (F,) the fan triangle holding the centre
    accepted = (maybe & nondegenerate) | (np.arange(len(triples)) == best[:, None])  # (F, T)

    # perspective-correct weights (§3.5.1, eq. 3.4 with 1/w)
    over_w = lam / tw
    denominator = (over_w[..., 0] + over_w[..., 1]) + over_w[..., 2]  # (F, T)
    mu = over_w / np.where(denominator != 0, denominator, 1.0)[..., None]
    if shading is None:
        mu_pos, mu_neg = np.maximum(mu, 0), np.minimum(mu, 0)
        value = _weighted(mu, tc[:, 0])  # (F, T, 4)
        low = _weighted(mu_pos, tc[:, 1]) + _weighted(mu_neg, tc[:, 2])
        high = _weighted(mu_pos, tc[:, 2]) + _weighted(mu_neg, tc[:, 1])
        error = _interpolation_error(tx, ty, tm, tw, tc[:, 0], value, denominator, ccx, ccy)
        # A channel equal at every vertex is interpolated as a constant (exactly, under GL_FLAT;
        # within the roundings of c*(1/w)/(1/w) when smooth).
        constant = np.all(color == color[:, :1, :1], axis=(1, 2))[:, None, :]  # (F, 1, 4)
        error = np.where(constant, CONSTANT_ROUNDINGS * FLOAT32_ROUNDOFF * np.abs(value), error)
    else:
        value, low, high, error = _shade_per_pixel(shading, triples, accepted, mu, denominator, tx, ty, tm, tw, ccx, ccy)
    depth = ((lam[..., 0] * tz[..., 0] + lam[..., 2] * tz[..., 2]) + lam[..., 1] * tz[..., 1]) * DEPTH_MAX
    depth_err = _plane_error(tx, ty, tm, tz[..., None], ccx, ccy)[..., 0] * DEPTH_MAX
    return value, low, high, error, depth, depth_err, accepted, best


def _weighted(weights: np.ndarray, values: np.ndarray) -> np.ndarray:
    """sum_i weights_i values_i of (F, T, 3) weights and (F, T, 3, C) values, (F, T, C),
    summed in vertex order."""
    w = weights[..., None]
    return (w[..., 0, :] * values[..., 0, :] + w[..., 1, :] * values[..., 1, :]) + w[..., 2, :] * values[..., 2, :]


def _interpolation_error(
    tx: np.ndarray,
    ty: np.ndarray,
    moved: np.ndarray,
    tw: np.ndarray,
    values: np.ndarray,
    value: np.ndarray,
    denominator: np.ndarray,
    cx: np.ndarray,
    cy: np.ndarray,
) -> np.ndarray:
    """Float32 error of a perspective-correct attribute ``(sum a_i/w_i l_i) / (sum l_i/w_i)``.

    tx, ty, moved, tw: (F, T, 3) triangle vertices, their position errors (px) and clip w;
    values: (F, T, 3, C) the attribute
    at the vertices; value: (F, T, C) its exact interpolation; denominator: (F, T) the exact
    sum of l_i / w_i; cx, cy: (F, 1) centres.  The two planes' errors (``_plane_error``), the
    division's, and the final rounding (docs/BOUNDS.md, "Interpolation").  Returns (F, T, C).
    """
    numerator_err = _plane_error(tx, ty, moved, values / tw[..., None], cx, cy)
    denominator_err = _plane_error(tx, ty, moved, (1.0 / tw)[..., None], cx, cy)
    return (numerator_err + np.abs(value) * denominator_err) / np.where(denominator != 0, np.abs(denominator), 1.0)[
        ..., None
    ] + 2 * FLOAT32_ROUNDOFF * np.abs(value)


def _shade_per_pixel(
    shading: tuple[FragmentShader, np.ndarray],
    triples: np.ndarray,
    accepted: np.ndarray,
    mu: np.ndarray,
    denominator: np.ndarray,
    tx: np.ndarray,
    ty: np.ndarray,
    moved: np.ndarray,
    tw: np.ndarray,
    cx: np.ndarray,
    cy: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Phong shading's colours at every accepted (fragment, candidate triangle) pair.

    shading: the draw's FragmentShader and (F, n, K) vertex inputs; triples (T, 3); accepted (F, T);
    mu (F, T, 3) perspective-correct weights, denominator (F, T) their sum before division;
    tx, ty, moved, tw (F, T, 3); cx, cy (F, 1).  The inputs are interpolated with ``mu`` (within
    ``_interpolation_error``) and lit by ``shading.shade_fragments``, whose bound holds both the
    lighting's and the interpolation's error.  Returns value, low, high, error (F, T, 4):
    error is only the float32 roundings of the colour sum itself (docs/BOUNDS.md, "Per-pixel");
    pairs not accepted are 0.
    """
    per_pixel, inputs = shading
    vertex_inputs = np.take(inputs, triples, axis=1)  # (F, T, 3, K)
    value, low, high = (np.zeros(accepted.shape + (4,)) for _ in range(3))
    rows = np.nonzero(accepted)
    with np.errstate(all="ignore"):  # NaN and Inf inputs are undefined (light_vertices says so), not errors
        interpolated = np.einsum("fti,ftik->ftk", mu, vertex_inputs)
        input_err = _interpolation_error(tx, ty, moved, tw, vertex_inputs, interpolated, denominator, cx, cy)
        if len(rows[0]):
            value[rows], low[rows], high[rows] = per_pixel.shade(interpolated[rows], input_err[rows])
    return value, low, high, 2 * FLOAT32_ROUNDOFF * np.abs(value)


def _plane_error(
    tx: np.ndarray, ty: np.ndarray, moved: np.ndarray, values: np.ndarray, cx: np.ndarray, cy: np.ndarray
) -> np.ndarray:
    """Float32 error of evaluating an attribute's plane ``a0 + dadx*x + dady*y`` at a centre.

    tx, ty, moved: (F, T, 3) triangle vertices and their position errors (px); values:
    (F, T, 3, C) the attribute at each vertex; cx, cy: (F, 1) pixel centres.  The set-up
    extrapolates a0 to the window origin, so the error scales with
    ``|a(v0)| + |dadx| (|x| + |x0|) + |dady| (|y| + |y0|)``, where |dadx| and |dady| are
    bounded by the sums of the products in Cramer's rule; vertices that move by e move the
    plane by at most ``2 (|dadx| + |dady|) e`` at a centre in or near the triangle
    (docs/BOUNDS.md, "Interpolation").  Returns (F, T, C) absolute errors.
    """
    x0, y0 = tx[..., 0], ty[..., 0]
    dx1, dy1 = tx[..., 1] - x0, ty[..., 1] - y0
    dx2, dy2 = tx[..., 2] - x0, ty[..., 2] - y0
    det = np.abs(dx1 * dy2 - dx2 * dy1)
    scale = np.where(det != 0, 1.0 / np.where(det != 0, det, 1.0), 0.0)[..., None]  # degenerate: unused
    dv1, dv2 = values[..., 1, :] - values[..., 0, :], values[..., 2, :] - values[..., 0, :]
    gx = (np.abs(dv1 * dy2[..., None]) + np.abs(dv2 * dy1[..., None])) * scale
    gy = (np.abs(dv1 * dx2[..., None]) + np.abs(dv2 * dx1[..., None])) * scale
    magnitude = (
        np.abs(values[..., 0, :])
        + gx * (np.abs(cx) + np.abs(x0))[..., None]
        + gy * (np.abs(cy) + np.abs(y0))[..., None]
    )
    return PLANE_ROUNDINGS * FLOAT32_ROUNDOFF * magnitude + 2 * (gx + gy) * moved.max(axis=-1)[..., None]
