"""Clipping against the view volume -w <= x, y, z <= w (§2.12, §2.14.8).

Vertices are rows of an attribute array whose first four columns are clip coordinates (x, y, z,
w); every other column (colours, their bounds) is interpolated with the same parameter t, as
§2.14.8 says of colours.  Polygons use Sutherland-Hodgman, one plane at a time, which keeps a
convex polygon convex and its winding unchanged.
"""

from __future__ import annotations

import numpy as np

# Each plane as (axis, sign): inside where w + sign * coord >= 0, i.e. -w <= coord (sign +1)
# and coord <= w (sign -1).
_PLANES = [(axis, sign) for axis in range(3) for sign in (1.0, -1.0)]


def plane_distances(clip: np.ndarray) -> np.ndarray:
    """(n, 6) signed distances of clip coordinates (n, 4) to the six planes; inside is >= 0."""
    return np.stack([clip[:, 3] + sign * clip[:, axis] for axis, sign in _PLANES], axis=1)


def inside_volume(clip: np.ndarray) -> np.ndarray:
    """(n,) True where a vertex is inside every plane: each of ``plane_distances`` >= 0, taken
    a column at a time into two scratch arrays (numpy is quicker so than across rows of four).
    ``Pipeline.viewport`` runs it with the window coordinates in one pass of the numba engine
    (``vertex_kernel.viewport``) where numba imports."""
    w = clip[:, 3]
    inside = np.ones(len(clip), bool)
    distance, ahead = np.empty(len(clip)), np.empty(len(clip), bool)
    for axis, sign in _PLANES:
        (np.add if sign > 0 else np.subtract)(w, clip[:, axis], out=distance)
        inside &= np.greater_equal(distance, 0, out=ahead)
    return inside


#: Unit roundoff of float32, the arithmetic of an implementation's clipping.
_U = 2.0**-24

#: Which columns hold intervals ((lo, hi) column slices) and which the clip coordinates'
#: rounding error (a slice of 4): ``Widening`` says how a float32 implementation's t may move them.
Widening = tuple[tuple[tuple[slice, slice], ...], slice]


def _t_error(a: np.ndarray, b: np.ndarray, da: float, db: float, axis: int, error: slice) -> float:
    """How far a float32 implementation's t = d_a / (d_a - d_b) may sit from the model's for the
    edge from row a to row b: each distance d = w + sign * coord carries its coordinates'
    rounding error (the ``error`` columns) and two roundings of its own, and the quotient moves
    by |d_b| e_a + |d_a| e_b over (d_a - d_b)^2, then rounds."""
    ea = a[error][3] + a[error][axis] + 2 * _U * (abs(a[3]) + abs(a[axis]))
    eb = b[error][3] + b[error][axis] + 2 * _U * (abs(b[3]) + abs(b[axis]))
    t = da / (da - db)
    return (abs(db) * ea + abs(da) * eb) / (da - db) ** 2 + 4 * _U * abs(t)


def _cut(a: np.ndarray, b: np.ndarray, t: float, dt: float, widening: Widening | None) -> np.ndarray:
    """The vertex at t on the edge a-b: every column interpolated (§2.14.8), and where
    ``widening`` is given, each interval and the clip coordinates' error widened by what t
    within dt may change (a linear column moves by dt times its change along the edge)."""
    row = a + t * (b - a)
    if widening is not None:
        intervals, error = widening
        step = np.abs(b - a)
        for lo, hi in intervals:
            row[lo] -= dt * step[lo]
            row[hi] += dt * step[hi]
        row[error] += dt * step[:4]
    return row


def clip_polygon(attrs: np.ndarray, widening: Widening | None = None) -> np.ndarray:
    """Clip one polygon (n, k) to the view volume; returns (m, k), m = 0 when nothing is left.
    ``widening``: the interval and error columns that a vertex clipping makes widens by its t's
    float32 error (``_t_error``); None interpolates every column as it is."""
    poly = attrs
    for axis, sign in _PLANES:
        if len(poly) == 0:
            break
        d = poly[:, 3] + sign * poly[:, axis]
        if np.all(d >= 0):
            continue
        out = []
        for i in range(len(poly)):
            j = (i + 1) % len(poly)
            if d[i] >= 0:
                out.append(poly[i])
            if (d[i] >= 0) != (d[j] >= 0):
                t = d[i] / (d[i] - d[j])
                dt = 0.0 if widening is None else _t_error(poly[i], poly[j], d[i], d[j], axis, widening[1])
                out.append(_cut(poly[i], poly[j], t, dt, widening))
        poly = np.array(out) if out else np.empty((0, attrs.shape[1]))
    return poly


def clip_line(attrs: np.ndarray, widening: Widening | None = None) -> np.ndarray:
    """Clip one segment (2, k); returns (2, k) or (0, k) when it lies outside.  ``widening`` as
    in ``clip_polygon``."""
    t0, t1, dt0, dt1 = 0.0, 1.0, 0.0, 0.0
    d = plane_distances(attrs[:, :4])
    for p, (axis, _) in enumerate(_PLANES):
        a, b = d[0, p], d[1, p]
        if a < 0 and b < 0:
            return np.empty((0, attrs.shape[1]))
        dt = 0.0 if widening is None or (a >= 0 and b >= 0) else _t_error(attrs[0], attrs[1], a, b, axis, widening[1])
        if a < 0 and a / (a - b) > t0:
            t0, dt0 = a / (a - b), dt
        elif b < 0 and a / (a - b) < t1:
            t1, dt1 = a / (a - b), dt
    if t0 > t1:
        return np.empty((0, attrs.shape[1]))
    return np.stack([_cut(attrs[0], attrs[1], t0, dt0, widening), _cut(attrs[0], attrs[1], t1, dt1, widening)])
