"""The rasterizer's arithmetic: float32 roundoff, colour conversion to RGBA8 (§2.14.9) and its
bounds, and vertex snapping to the sub-pixel grid (§3.5.1) with the errors it allows."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .profiles import Rasterizer

#: Unit roundoff of IEEE float32, the arithmetic of the drivers' rasterizers.
FLOAT32_ROUNDOFF = 2.0**-24
#: Rounding errors of one plane-equation evaluation ``a0 + dadx*x + dady*y`` and of its set-up,
#: in units of FLOAT32_ROUNDOFF times the terms' magnitudes (docs/BOUNDS.md, "Interpolation").
PLANE_ROUNDINGS = 8
#: Roundings of a constant channel (c * (1/w) / (1/w), then * 255), in FLOAT32_ROUNDOFF * |c|.
CONSTANT_ROUNDINGS = 4


def color_to_rgba8(color: np.ndarray) -> np.ndarray:
    """§2.14.9: convert colour components in [0, 1] to 8-bit fixed point, as Mesa does.

    The spec asks for rounding to nearest of ``c * (2^8 - 1)``; llvmpipe and softpipe compute
    ``round_half_even(float32(clamp(c) * 255))`` in float32.  color: any shape, float; returns
    the same shape, uint8.
    """
    scaled = np.clip(np.asarray(color, dtype=np.float32), 0, 1) * np.float32(255)
    return np.rint(scaled).astype(np.uint8)


def rgba8_bounds(low: np.ndarray, high: np.ndarray, error: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """§2.14.9: every 8-bit value a colour in ``[low - error, high + error]`` may convert to.

    Rounding to nearest is monotone, so the bytes are those of the interval's ends; an exact
    value within ``error`` of a tie admits both neighbours.  low, high: (..., 4) float64 colours
    in [0, 1]; error: broadcastable to them, the absolute error of the implementation's arithmetic
    in colour units.  Returns (lo, hi), uint8.
    """
    lo = np.rint(np.clip(low * 255.0 - error * 255.0, 0.0, 255.0))
    hi = np.rint(np.clip(high * 255.0 + error * 255.0, 0.0, 255.0))
    return lo.astype(np.uint8), hi.astype(np.uint8)


def snap_to_subpixel(coord: np.ndarray, subpixel_bits: int) -> np.ndarray:
    """llvmpipe's vertex snapping: float32 window coordinates to 1/2^bits px, round half even.

    coord: any shape, window x or y in pixels; returns int64 in units of 2^-bits px.  The spec
    leaves sub-pixel precision to the implementation (§3.5.1); the bounds allow for any snapping
    of up to half a step (``position_error``).
    """
    scaled = np.asarray(coord, dtype=np.float32).astype(np.float64) * 2.0**subpixel_bits
    return np.rint(scaled).astype(np.int64)


def window_error(coord_magnitude: np.ndarray) -> np.ndarray:
    """How far (px) an implementation's float32 window coordinate may sit from the model's
    float64 one: rounding of the viewport transform, a few units in the last place."""
    return 8 * FLOAT32_ROUNDOFF * (np.abs(coord_magnitude) + 1.0)


def position_error(coord_magnitude: np.ndarray, subpixel_bits: int) -> np.ndarray:
    """How far (px, per coordinate) an implementation's vertex may sit from the model's under
    any snapping: half a sub-pixel step, plus ``window_error``."""
    return 2.0 ** -(subpixel_bits + 1) + window_error(coord_magnitude)


def snapped_positions(coord: np.ndarray, moved: np.ndarray, subpixel_bits: int) -> tuple[np.ndarray, np.ndarray]:
    """Where exact snapping may put a vertex coordinate: the midpoint (px) of the 2^-bits grid
    points that ``coord`` within ``window_error`` + ``moved`` rounds to, and their half-spread
    (px; 0 unless the coordinate is within that error of a snapping tie).  coord, moved: the
    same shape, float64 px (``moved``: RasterPrimitive.position_error)."""
    error = window_error(coord) + moved
    step = 2.0**-subpixel_bits
    lo, hi = np.rint((coord - error) / step), np.rint((coord + error) / step)
    return (lo + hi) * (step / 2), (hi - lo) * (step / 2)



def interpolation_vertices(rasterizer: Rasterizer, x: np.ndarray, y: np.ndarray,
                           moved: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The window x, y (px) a polygon's colours and depth are interpolated against (§3.5.1
    eq. 3.4), and how far (px, per vertex) an implementation's may sit from them: ``x, y,
    moved`` themselves where the driver sets up its planes from its window coordinates
    (``Rasterizer.interpolated_at`` "window"); the midpoints of ``snapped_positions`` and their
    half-spread where it interpolates over its snapped vertices ("snapped"); the window ones
    within ``moved`` plus ``position_error`` where either may be ("either").  x, y, moved: the
    same shape, the last axis a polygon's vertices."""
    if rasterizer.interpolated_at == "window":
        return x, y, moved
    bits = rasterizer.subpixel_bits
    if rasterizer.interpolated_at == "either":
        return x, y, moved + position_error(np.maximum(np.abs(x), np.abs(y)), bits)
    (sx, ex), (sy, ey) = snapped_positions(x, moved, bits), snapped_positions(y, moved, bits)
    return sx, sy, np.maximum(ex, ey)
