"""Rasterization (§3) to an RGBA8 framebuffer (§4): coverage, FLAT/SMOOTH colour, depth, and per-pixel bounds.

The model predicts what Mesa's llvmpipe writes (its best guess) and, beside it, the interval
``[lo, hi]`` of every byte a conforming GL implementation may write at each pixel.  The error
analysis behind each widening is in ``docs/BOUNDS.md``; each rule below names its section of the
GL 1.5 specification.

Coordinates are GL window coordinates: x to the right, y up, pixel ``(i, j)`` has its centre at
``(i + 1/2, j + 1/2)``; window z in [0, 1].  Lines of width 1 are drawn with the diamond-exit
rule as the prediction and, since §3.4.1 lets an implementation move each fragment by a unit,
bounds that admit every such rule (``lines.py``).

Why a bound is wide is recorded per pixel as a bit mask (``Framebuffer.reasons``):

- ``EDGE``: a pixel centre within snapping (or arithmetic) error of an edge, or of a point's
  square: some rasterizers cover it, others do not.
- ``SPLIT``: inside a smooth quad or polygon, where the triangulation is the implementation's
  choice (§3.5.1).
- ``TIE``: the exact colour is within float32 error of a rounding tie of the RGBA8 conversion
  (§2.14.9), or of the interpolation's arithmetic.
- ``VERTEX``: the vertex colours themselves are uncertain (lighting error, 0^0, spot cutoff).
- ``DEPTH``: a depth comparison within rounding of a tie (§4.1.5): the fragment may or may not
  be written.
- ``FACING``: the polygon's signed area is within rounding of 0 (§3.5.1): it may face either way,
  so it may be culled, or take the other face's colours.

The stages, one module each, in the order a draw passes them:

- ``profiles``: the choices the spec leaves open, as each measured driver makes them (``Rasterizer``);
- ``primitives``: what the pipeline hands over (``RasterPrimitive``, ``Polygons``) and the
  splits a polygon allows; ``rounding``: float32 roundoff, snapping, the RGBA8 conversion;
- ``coverage``, ``interpolation``: which centres a polygon covers, and its colour and depth
  there, each with a numba engine bitwise its numpy one (``coverage_kernel``,
  ``interpolation_kernel``: loops over a draw's polygons and fragments, used where numba
  imports); ``polygons``, ``points``, ``lines``: each kind's fragments (``fragments.Fragments``);
- ``depth``, ``framebuffer``: the depth test and the writes, in primitive order at every pixel.

Per-pixel shading plugs in as a fragment stage (``primitives.FragmentShader``): the rasterizer
interpolates a polygon's inputs and hands them to it; it never imports the lighting code.
"""

from .depth import DEPTH_FUNCS, DEPTH_MAX
from .fragments import DEPTH, EDGE, FACING, REASON_NAMES, SPLIT, TIE, VERTEX
from .framebuffer import Framebuffer
from .points import point_widths
from .primitives import MAX_SPLIT_VERTICES, FragmentShader, Lines, Points, Polygons, RasterPrimitive, fan_triangles
from .profiles import RASTERIZERS, Rasterizer, Target, rasterizer_of
from .rounding import FLOAT32_ROUNDOFF, color_to_rgba8, position_error, rgba8_bounds, snap_to_subpixel

__all__ = ["DEPTH", "DEPTH_FUNCS", "DEPTH_MAX", "EDGE", "FACING", "FLOAT32_ROUNDOFF", "MAX_SPLIT_VERTICES",
           "RASTERIZERS", "REASON_NAMES", "SPLIT", "TIE", "VERTEX", "FragmentShader", "Framebuffer", "Lines", "Points", "Polygons",
           "RasterPrimitive", "Rasterizer", "Target", "color_to_rgba8", "fan_triangles", "point_widths",
           "position_error", "rasterizer_of", "rgba8_bounds", "snap_to_subpixel"]
