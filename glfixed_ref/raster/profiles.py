"""Rasterizer profiles: the choices the spec leaves to an implementation, as one driver makes them,
and the target a draw rasterizes into."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal


@dataclass(frozen=True)
class Rasterizer:
    """The choices the spec leaves to the implementation, as one driver makes them.

    The prediction follows them; the bounds admit every choice (docs/BOUNDS.md).
    name: the driver.  subpixel_bits: the precision of vertex snapping (§3.5.1 leaves it open).
    exact_snapping: the driver snaps float32 window coordinates to the nearest 1/2^bits px, so
        coverage is open only at centres exactly on an edge (the fill rule) and near vertices
        within float32 error of a snapping tie; False: any snapping within half a step (softpipe
        rasterizes in floating point).
    quads_from_v1: when GL_QUADS are split along v1-v3 (a fan from v1) rather than v0-v2:
        "always", "never", or "elements-or-clipping" (in glDrawElements, and in a draw with a
        vertex outside the view volume).
    interpolated_at: the vertex positions eq. 3.4's barycentric coordinates are taken against
        (§3.5.1 gives the polygon's window coordinates; GL_SUBPIXEL_BITS is, in the glGet
        reference page's words, the bits "of subpixel resolution that are used to position
        rasterized geometry in window coordinates", so an implementation may interpolate over
        its snapped polygon): "window" (llvmpipe and softpipe set up their
        planes from the float32 window coordinates), "snapped" (SwiftShader: from the vertices
        snapped to 1/2^bits px, round to nearest, which needs ``exact_snapping``), or "either"
        (a driver the model has not measured: the positions may sit anywhere within
        ``position_error`` of the window ones).  ``rounding.interpolation_vertices``.
    guard_band: the driver rasterizes a polygon that the view volume cuts in x or y from its own
        vertices outside the viewport (a guard band: the fragments are those of the clipped
        polygon of §2.12, within snapping): the model's clipped polygon is the same plane, but its vertices are not the
        ones the driver snaps, so they may sit a whole sub-pixel step from what exact snapping
        of them gives (half a step for the driver's snapping of its vertices, half for the
        model's of its own; ``clipped_position_error``).  Any snapping ("generic") admits it already.
    The fill rule is llvmpipe's (``fill_rule``) for every profile.
    """

    name: str
    subpixel_bits: int = 8
    exact_snapping: bool = True
    quads_from_v1: Literal["always", "never", "elements-or-clipping"] = "elements-or-clipping"
    interpolated_at: Literal["window", "snapped", "either"] = "window"
    guard_band: bool = False

    def clipped_position_error(self) -> float:
        """px: how much further than the vertex transform's rounding a vertex of a clipped
        polygon may sit from the driver's (``guard_band``); 0 where the driver clips as the model."""
        return 2.0 ** -self.subpixel_bits if self.guard_band else 0.0

    def quad_from_v1(self, elements: bool, clipping: bool) -> bool:
        """Whether a GL_QUADS quad of a draw is split along v1-v3 (measured for each driver)."""
        return self.quads_from_v1 == "always" or (self.quads_from_v1 == "elements-or-clipping"
                                                  and (elements or clipping))


#: The measured profiles (Mesa 22.3.6): llvmpipe's immediate-mode quads take v0-v2 unless its
#: draw module clips; softpipe's always take v1-v3 (it rasterizes in floating point: 8 bits is
#: the snapping the bounds are built around, not its own).  SwiftShader 5.0.0 (under ANGLE's
#: ES 1.1 on Vulkan) snaps to 1/16 px, round to nearest, and interpolates over the snapped
#: vertices in float32 (docs/BOUNDS.md, "Interpolation"; ES has no quads).  "generic" is for an
#: implementation the model has not measured (a GPU, say): the least sub-pixel precision GL
#: allows (GL_SUBPIXEL_BITS is at least 4, glGet) with any snapping within half its step, for
#: coverage and interpolation alike.
RASTERIZERS: dict[str, Rasterizer] = {r.name: r for r in (
    Rasterizer("llvmpipe"),
    Rasterizer("softpipe", exact_snapping=False, quads_from_v1="always"),
    Rasterizer("swiftshader", subpixel_bits=4, quads_from_v1="never", interpolated_at="snapped",
               guard_band=True),
    Rasterizer("generic", subpixel_bits=4, exact_snapping=False, quads_from_v1="never", interpolated_at="either"),
)}


def rasterizer_of(rasterizer: Rasterizer | str) -> Rasterizer:
    """The Rasterizer named by ``rasterizer`` (a key of RASTERIZERS), or ``rasterizer`` itself."""
    if isinstance(rasterizer, Rasterizer):
        return rasterizer
    if rasterizer not in RASTERIZERS:
        raise ValueError(f"rasterizer {rasterizer!r}: expected one of {', '.join(RASTERIZERS)}, or a Rasterizer")
    return RASTERIZERS[rasterizer]



@dataclass(frozen=True)
class Target:
    """What a draw rasterizes into: the framebuffer's width and height (pixels), the predicted
    rasterizer's choices, and whether the bounds are computed (without them, the same prediction
    alone: the pixels the predicted rasterizer covers, each from its fan triangle)."""

    width: int
    height: int
    rasterizer: Rasterizer
    bounds: bool = True
