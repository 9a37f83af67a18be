"""Unit tests of glfixed_ref.raster: expected values worked by hand from the spec's equations.

Pixel (i, j) has its centre at (i + 1/2, j + 1/2) (§3.5.1); colours convert as
round_half_even(float32(c) * 255) (§2.14.9, Mesa's rounding); exact values come from
fractions.Fraction, never from the code under test.
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest

from glfixed_ref import enums
from glfixed_ref.raster import (
    DEPTH,
    EDGE,
    RASTERIZERS,
    SPLIT,
    TIE,
    VERTEX,
    Framebuffer,
    RasterPrimitive,
    color_to_rgba8,
    coverage,
    rgba8_bounds,
)
from glfixed_ref.raster.depth import DEPTH_FUNCS

BLACK = np.zeros(4)


def polygon(xy, colors, z=0.5, w=None, split_free=None, lo=None, hi=None) -> RasterPrimitive:
    xy = np.asarray(xy, float)
    n = len(xy)
    colors = np.broadcast_to(np.asarray(colors, float), (n, 4)).copy()
    zs = np.broadcast_to(np.asarray(z, float), (n,))
    return RasterPrimitive(
        "polygon",
        np.column_stack([xy, zs]),
        np.ones(n) if w is None else np.asarray(w, float),
        colors,
        colors if lo is None else np.asarray(lo, float),
        colors if hi is None else np.asarray(hi, float),
        n > 3 if split_free is None else split_free,
    )


def point(x, y, size, color=(1, 0, 0, 1)) -> RasterPrimitive:
    c = np.asarray([color], float)
    return RasterPrimitive("point", np.array([[x, y, 0.5]]), np.ones(1), c, c, c, False, size)


def render(prims, size=(8, 8), depth_test=False, func=enums.GL_LESS, mask=True, clear=BLACK, rasterizer="llvmpipe"):
    fb = Framebuffer(*size, RASTERIZERS[rasterizer])
    fb.clear(True, True, clear, 1.0)
    fb.draw(prims, depth_test, func, mask)
    w, h = size
    lo, hi = fb.bounds(0, 0, w, h)
    return fb.read(0, 0, w, h), lo, hi, fb.reasons(0, 0, w, h)


def rne255(c: Fraction) -> int:
    """Round 255 * c to nearest, ties to even, exactly."""
    return round(255 * c)  # Python's round on a Fraction is exact and rounds half to even


def test_triangle_covers_the_centres_inside_it():
    # Inside: x, y > 0.6 and x + y < 5.2; centres i + 1/2 give i, j >= 1 and i + j <= 4.
    image, lo, hi, why = render([polygon([(0.6, 0.6), (4.6, 0.6), (0.6, 4.6)], (1, 0, 0, 1))])
    expected = {(i, j) for i in range(8) for j in range(8) if i >= 1 and j >= 1 and i + j <= 4}
    covered = {(i, j) for j, i in zip(*np.nonzero(image[..., 0]))}
    assert covered == expected
    assert np.all(lo == hi) and np.all(why == 0)
    assert image[1, 1].tolist() == [255, 0, 0, 255]


def _edge_function(a, b, p) -> Fraction:
    """(b - a) x (p - a), exactly: > 0 where p is left of a -> b (inside a counter-clockwise polygon)."""
    (ax, ay), (bx, by), (px, py) = ([Fraction(c) for c in v] for v in (a, b, p))
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)


def test_exact_snapping_decides_a_centre_a_fraction_of_a_step_from_an_edge():
    # The left edge b -> a runs from x = 2.5 - 1/256 at the top to 2.5 + 1/256 at the bottom;
    # every coordinate is on llvmpipe's 1/256 grid, so snapping moves nothing.  At y = 3.5 the
    # edge is at x = 2.5 + 1/256 - (2/256)(3.25/7.5) = 2.5 + 1/1920: the centre (2.5, 3.5) is
    # outside by less than half a step (1/512).
    a, b, c = (2.5 + 1 / 256, 0.25), (2.5 - 1 / 256, 7.75), (7.5, 4.0)
    centre = (2.5, 3.5)
    edge = _edge_function(b, a, centre)
    length = ((Fraction(a[0]) - Fraction(b[0])) ** 2 + (Fraction(a[1]) - Fraction(b[1])) ** 2) ** 0.5
    assert edge < 0 and abs(edge) / length < Fraction(1, 512)
    triangle = polygon([a, c, b], (0, 1, 0, 1))
    # llvmpipe snaps exactly: the exact edge function decides, the pixel is surely clear.
    image, lo, hi, why = render([triangle])
    assert image[3, 2].tolist() == [0, 0, 0, 0] and why[3, 2] == 0 and lo[3, 2].tolist() == hi[3, 2].tolist()
    assert image[3, 3].tolist() == [0, 255, 0, 255] and why[3, 3] == 0
    # Any snapping within half a step (softpipe's profile) may move the edge past the centre.
    image, lo, hi, why = render([triangle], rasterizer="softpipe")
    assert why[3, 2] == EDGE and lo[3, 2].tolist() == [0, 0, 0, 0] and hi[3, 2].tolist() == [0, 255, 0, 255]


def test_generic_profile_admits_the_least_subpixel_precision():
    # GL_SUBPIXEL_BITS may be as low as 4 (glGet): snapping to 1/16 px moves a vertex by up to
    # 1/32 px.  A vertical edge at x = 2.5 + 1/64 leaves the centres at x = 2.5 clear under 8-bit
    # snapping (llvmpipe's, exact) and under any 8-bit one (softpipe's profile: within 1/512 px),
    # but a 4-bit snapping may round it to 2.5, where the fill rule covers them.
    x = 2.5 + 1 / 64
    quad = polygon([(x, 0.25), (7.5, 0.25), (7.5, 7.75), (x, 7.75)], (0, 1, 0, 1))
    for rasterizer in ("llvmpipe", "softpipe"):
        image, lo, hi, why = render([quad], rasterizer=rasterizer)
        assert np.all(why[1:7, 2] == 0) and image[3, 2].tolist() == [0, 0, 0, 0]
    image, lo, hi, why = render([quad], rasterizer="generic")
    assert np.all(why[1:7, 2] == EDGE)
    assert lo[3, 2].tolist() == [0, 0, 0, 0] and hi[3, 2].tolist() == [0, 255, 0, 255]
    assert np.all(why[1:7, 3] == 0) and image[3, 3].tolist() == [0, 255, 0, 255]


def test_a_vertex_on_a_snapping_tie_leaves_its_edges_open():
    # x = 2.5 + 1/512 is halfway between the grid points 640/256 = 2.5 and 641/256: a float32
    # evaluation of the viewport transform may round it either way, then snap it to 2.5 (the
    # centres at x = 2.5 on this left edge, covered by the fill rule) or to 2.50390625 (outside).
    x = 2.5 + 1 / 512
    quad = polygon([(x, 0.25), (7.5, 0.25), (7.5, 7.75), (x, 7.75)], (0, 1, 0, 1))
    image, lo, hi, why = render([quad])
    assert np.all(why[1:7, 2] == EDGE)
    assert lo[3, 2].tolist() == [0, 0, 0, 0] and hi[3, 2].tolist() == [0, 255, 0, 255]
    assert np.all(why[1:7, 3] == 0) and image[3, 3].tolist() == [0, 255, 0, 255]


def test_fill_rule_on_a_shared_vertical_edge_and_a_bottom_edge():
    red, green = (1, 0, 0, 1), (0, 1, 0, 1)
    left = polygon([(0.7, 1.0), (2.5, 1.0), (2.5, 3.0), (0.7, 3.0)], red)
    right = polygon([(2.5, 1.0), (4.5, 1.0), (4.5, 3.0), (2.5, 3.0)], green)
    image, lo, hi, why = render([left, right])
    # Column 2's centres (x = 2.5) lie on the shared edge: llvmpipe gives them to the polygon
    # whose left edge it is (the right one); another rasterizer may give them to the left one, but
    # exactly one of the two produces the fragment (§3.5.1), so never the clear colour.
    assert image[1, 2].tolist() == [0, 255, 0, 255]
    assert lo[1, 2].tolist() == [0, 0, 0, 255] and hi[1, 2].tolist() == [255, 255, 0, 255]  # red or green
    assert why[1, 2] == EDGE
    # Columns 1 and 3 are certain; column 4's centres (4.5) lie on the right polygon's right edge.
    assert image[1, 1].tolist() == [255, 0, 0, 255] and why[1, 1] == 0
    assert image[1, 3].tolist() == [0, 255, 0, 255] and why[1, 3] == 0
    assert image[1, 4].tolist() == [0, 0, 0, 0] and why[1, 4] == EDGE
    assert lo[1, 4].tolist() == [0, 0, 0, 0] and hi[1, 4].tolist() == [0, 255, 0, 255]  # an outer edge: clear or green

    # A bottom edge at y = 1.5 owns the centres on it; the top edge at y = 3.5 does not.
    image, _, _, why = render([polygon([(1.0, 1.5), (3.0, 1.5), (3.0, 3.5), (1.0, 3.5)], red)])
    assert image[1, 1, 0] == 255 and image[3, 1, 0] == 0
    assert why[1, 1] == EDGE and why[3, 1] == EDGE and why[2, 1] == 0


def test_rgba8_conversion_rounds_half_even_and_bounds_admit_both_neighbours_of_a_tie():
    # 0.5 * 255 = 127.5 exactly in float32: ties to even give 128; the spec allows 127 or 128.
    assert color_to_rgba8(np.array([0.5, 0.2, 1.0, 0.0])).tolist() == [128, 51, 255, 0]
    lo, hi = rgba8_bounds(np.array([0.5, 0.2]), np.array([0.5, 0.2]), np.array([1e-7, 1e-7]))
    assert lo.tolist() == [127, 51] and hi.tolist() == [128, 51]
    # The ties measured on Mesa (docs/RESULTS.md, "Mesa as measured"): 10.5 -> 10, 11.5 -> 12, 254.5 -> 254 (float32 products exact here)
    assert np.rint(np.float32([10.5, 11.5, 254.5])).tolist() == [10, 12, 254]


def test_flat_tie_widens_the_bound_and_says_why():
    image, lo, hi, why = render([polygon([(0.7, 0.7), (6.3, 0.7), (0.7, 6.3)], (0.5, 0.2, 0, 1))])
    assert image[2, 2].tolist() == [128, 51, 0, 255]
    assert lo[2, 2].tolist() == [127, 51, 0, 255] and hi[2, 2].tolist() == [128, 51, 0, 255]
    assert why[2, 2] == TIE


def test_smooth_interpolation_at_pixel_centres_matches_exact_fractions():
    # Red is 1 at v1 = (4, 0) only: red = lambda_1 = x / 4 (ortho, w = 1).
    colors = [(0, 0, 0, 1), (1, 0, 0, 1), (0, 0, 0, 1)]
    image, lo, hi, why = render([polygon([(0, 0), (4, 0), (0, 4)], colors)])
    for i in range(3):  # centres (0.5, 0.5), (1.5, 0.5), (2.5, 0.5): 31.875, 95.625, 159.375
        expected = rne255(Fraction(2 * i + 1, 8))
        assert image[0, i, 0] == expected == lo[0, i, 0] == hi[0, i, 0]
    assert [rne255(Fraction(k, 8)) for k in (1, 3, 5)] == [32, 96, 159]


def test_smooth_interpolation_is_perspective_correct():
    # Same triangle, clip w = (1, 3, 1).  At (0.5, 0.5): lambda = (3/4, 1/8, 1/8), and
    # red = (lambda_1 / 3) / (lambda_0 + lambda_1 / 3 + lambda_2) = (1/24) / (22/24) = 1/22.
    colors = [(0, 0, 0, 1), (1, 0, 0, 1), (0, 0, 0, 1)]
    image, lo, hi, why = render([polygon([(0, 0), (4, 0), (0, 4)], colors, w=[1, 3, 1])])
    assert image[0, 0, 0] == rne255(Fraction(1, 22)) == 12  # screen-linear would give 32
    assert lo[0, 0, 0] == hi[0, 0, 0] == 12
    # At (1.5, 0.5): lambda = (1/2, 3/8, 1/8), red = (1/8) / (3/4) = 1/6, 255/6 = 42.5: a tie.
    assert lo[0, 1, 0] == 42 and hi[0, 1, 0] == 43 and why[0, 1] & TIE


def test_quad_split_freedom_widens_the_bound_inside():
    # Red 1 at v0 only.  At (1.5, 0.5): split v0-v2 (llvmpipe's glBegin) puts the centre in
    # (v0, v1, v2), red = 1 - x/4 = 5/8 -> 159.375 -> 159; split v1-v3 puts it in (v0, v1, v3),
    # red = 1 - x/4 - y/4 = 1/2 -> 127.5 -> 127 or 128.
    xy = [(0, 0), (4, 0), (4, 4), (0, 4)]
    colors = [(1, 0, 0, 1), (0, 0, 0, 1), (0, 0, 0, 1), (0, 0, 0, 1)]
    image, lo, hi, why = render([polygon(xy, colors)])
    assert image[0, 1, 0] == rne255(Fraction(5, 8)) == 159
    assert lo[0, 1, 0] == 127 and hi[0, 1, 0] == 159
    assert why[0, 1] & SPLIT
    # The same quad where the split is fixed (split_free=False): only the fan's value.
    image, lo, hi, why = render([polygon(xy, colors, split_free=False)])
    assert lo[0, 1, 0] == hi[0, 1, 0] == 159 and not why[0, 1] & SPLIT


def test_vertex_colour_range_carries_into_the_bound():
    xy = [(0.7, 0.7), (6.3, 0.7), (0.7, 6.3)]
    c = np.array([[0.2, 0, 0, 1]] * 3)
    image, lo, hi, why = render([polygon(xy, c, lo=c - [0.01, 0, 0, 0], hi=c + [0.01, 0, 0, 0])])
    # 255 * (0.2 -+ 0.01) = 48.45 .. 53.55 -> 48 .. 54
    assert image[2, 2, 0] == 51 and lo[2, 2, 0] == 48 and hi[2, 2, 0] == 54
    assert why[2, 2] == VERTEX


@pytest.mark.parametrize(
    "size, pixels",
    [
        (1, {(2, 3)}),  # floor(x_w), floor(y_w)
        (2, {(i, j) for i in (1, 2) for j in (3, 4)}),  # centre (floor(2.8), floor(4.2)) = (2, 4)
        (3, {(i, j) for i in (1, 2, 3) for j in (2, 3, 4)}),  # centre (2.5, 3.5)
    ],
)
def test_points_cover_the_square_of_their_rounded_size(size, pixels):
    image, lo, hi, why = render([point(2.3, 3.7, size)])
    covered = {(i, j) for j, i in zip(*np.nonzero(image[..., 0]))}
    assert covered == pixels
    assert np.all(lo == hi) and np.all(why == 0)


def test_point_on_a_pixel_boundary_admits_either_pixel():
    image, lo, hi, why = render([point(3.0, 2.6, 1)])
    assert hi[2, 2, 0] == hi[2, 3, 0] == 255 and lo[2, 2, 0] == lo[2, 3, 0] == 0
    assert why[2, 2] == why[2, 3] == EDGE


FULL = [(0, 0), (8, 0), (8, 8), (0, 8)]
RED, GREEN = (1, 0, 0, 1), (0, 1, 0, 1)


@pytest.mark.parametrize(
    "func, passes",  # passes: (second nearer, equal, second farther)
    [
        (enums.GL_NEVER, (False, False, False)),
        (enums.GL_LESS, (True, False, False)),
        (enums.GL_EQUAL, (False, True, False)),
        (enums.GL_LEQUAL, (True, True, False)),
        (enums.GL_GREATER, (False, False, True)),
        (enums.GL_NOTEQUAL, (True, False, True)),
        (enums.GL_GEQUAL, (False, True, True)),
        (enums.GL_ALWAYS, (True, True, True)),
    ],
)
def test_depth_functions(func, passes):
    for z2, expect in zip((0.25, 0.5, 0.75), passes):
        first, second = polygon(FULL, RED, z=0.5), polygon(FULL, GREEN, z=z2)
        # The first quad passes GL_LESS against the cleared 1.0; the second meets it at z = 0.5.
        fb = Framebuffer(8, 8)
        fb.clear(True, True, BLACK, 1.0)
        fb.draw([first], True, enums.GL_LESS, True)
        fb.draw([second], True, func, True)
        lo, hi = fb.bounds(0, 0, 8, 8)
        want = GREEN if expect else RED
        assert fb.read(0, 0, 8, 8)[4, 4].tolist() == [255 * v for v in want]
        assert np.all(lo == hi), (func, z2)


def test_depth_mask_and_disabled_test_leave_the_depth_buffer_alone():
    fb = Framebuffer(8, 8)
    fb.clear(True, True, BLACK, 1.0)
    fb.draw([polygon(FULL, RED, z=0.5)], True, enums.GL_LESS, False)  # no depth write
    fb.draw([polygon(FULL, GREEN, z=0.75)], True, enums.GL_LESS, True)  # passes against 1.0
    assert fb.read(0, 0, 8, 8)[4, 4].tolist() == [0, 255, 0, 255]
    fb.draw([polygon(FULL, RED, z=0.9)], False, enums.GL_LESS, True)  # no test: drawn, no write
    fb.draw([polygon(FULL, GREEN, z=0.8)], True, enums.GL_LESS, True)  # 0.8 vs 0.75 fails
    assert fb.read(0, 0, 8, 8)[4, 4].tolist() == [255, 0, 0, 255]


def test_depth_near_tie_widens_the_bound():
    # 0.5 + 2^-26 is a quarter of a 24-bit step from 0.5: either outcome of GL_LESS is allowed.
    image, lo, hi, why = render(
        [polygon(FULL, RED, z=0.5), polygon(FULL, GREEN, z=0.5 - 2.0**-26)], depth_test=True
    )
    assert lo[4, 4].tolist() == [0, 0, 0, 255] and hi[4, 4].tolist() == [255, 255, 0, 255]
    assert why[4, 4] == DEPTH


def test_same_primitive_drawn_twice_compares_exactly():
    # Invariance: a redraw has bitwise the same depths, so GL_LESS fails and GL_LEQUAL passes.
    tri = [(0.3, 0.2), (7.7, 1.1), (2.2, 7.4)]
    for func, want in ((enums.GL_LESS, 255), (enums.GL_LEQUAL, 0)):
        first = polygon(tri, RED, z=[0.2, 0.7, 0.4])
        second = polygon(tri, GREEN, z=[0.2, 0.7, 0.4])
        fb = Framebuffer(8, 8)
        fb.clear(True, True, BLACK, 1.0)
        fb.draw([first], True, enums.GL_LESS, True)
        fb.draw([second], True, func, True)
        lo, hi = fb.bounds(0, 0, 8, 8)
        assert fb.read(0, 0, 8, 8)[3, 3, 0] == want
        assert lo[3, 3, 0] == hi[3, 3, 0] == want


def test_a_line_is_drawn_and_bad_input_is_named():
    """A segment (0, 0)-(8, 8) passes through the centres (c + 1/2, c + 1/2): the diamond-exit
    rule (§3.4.1) produces those of c = 0..7 (p_b = (8, 8) is 1 from (7.5, 7.5), outside its
    diamond), and no other (the centres beside them are at L1 distance 1)."""
    c = np.ones((2, 4))
    line = RasterPrimitive("line", np.array([[0, 0, 0.5], [8, 8, 0.5]]), np.ones(2), c, c, c, False)
    image, *_ = render([line])
    assert np.argwhere(image[..., 0] > 0).tolist() == [[k, k] for k in range(8)]
    with pytest.raises(ValueError, match="window"):
        RasterPrimitive("polygon", np.zeros((3, 2)), np.ones(3), np.ones((3, 4)), np.ones((3, 4)), np.ones((3, 4)), False)
    with pytest.raises(ValueError, match="depth_func"):
        Framebuffer(4, 4).draw([], True, 0x1234, True)


def test_shared_edge_of_a_smooth_mesh_is_watertight_and_narrow():
    """Two triangles of one quad split along its diagonal through pixel centres (the square
    (0,0)-(4,4), diagonal y = x: centres (0.5, 0.5) .. (3.5, 3.5)).  Red is x/4 at every vertex,
    so on the diagonal either triangle interpolates the same value: pixel (1, 1) at (1.5, 1.5) has
    red 1.5/4 = 0.375 -> 95.625 -> 96 whichever triangle owns it, and never the clear colour."""
    def red(x):
        return (x / 4, 0, 0, 1)
    lower = polygon([(0, 0), (4, 0), (4, 4)], [red(0), red(4), red(4)])
    upper = polygon([(0, 0), (4, 4), (0, 4)], [red(0), red(4), red(0)])
    image, lo, hi, why = render([lower, upper])
    assert image[1, 1].tolist() == [96, 0, 0, 255]
    assert lo[1, 1].tolist() == [96, 0, 0, 255] and hi[1, 1].tolist() == [96, 0, 0, 255]
    assert why[1, 1] == 0


def test_polygon_of_many_vertices_takes_the_convex_combination_bound():
    """A split-free 12-gon (more than MAX_SPLIT_VERTICES): §3.5.1 asks only that each fragment's
    colour be a convex combination of the vertex colours, so an interior pixel's red may be
    anything from the smallest vertex red, 0.2 * 255 = 51, to the largest, 0.6 * 255 = 153."""
    angles = np.arange(12) * (2 * np.pi / 12)
    xy = np.column_stack([4 + 3.5 * np.cos(angles), 4 + 3.5 * np.sin(angles)])
    reds = [0.2, 0.6, 0.4] * 4
    colors = [(r, 0.0, 0.0, 1.0) for r in reds]
    _, lo, hi, why = render([polygon(xy, colors)])
    assert (lo[4, 4, 0], hi[4, 4, 0]) == (51, 153) and why[4, 4] & SPLIT



@pytest.mark.parametrize("bounds", [True, False])
@pytest.mark.parametrize("profile", ["llvmpipe", "softpipe", "swiftshader", "generic"])
def test_the_coverage_kernel_is_the_numpy_coverage(profile: str, bounds: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    """The numba engine of the coverage tests (``coverage_kernel``) gives, bitwise, the cells the
    numpy path gives: llvmpipe's coverage and the band's certain and single edge, over random
    triangles and quads, some with vertices on the 1/256 grid (centres exactly on edges),
    repeated vertices and slivers, under each profile's snapping, with and without bounds."""
    pytest.importorskip("numba")
    rng = np.random.default_rng(7)
    rasterizer = RASTERIZERS[profile]
    for n in (3, 4):
        x, y = rng.uniform(0, 24, (300, n)), rng.uniform(0, 24, (300, n))
        x[:100], y[:100] = np.round(x[:100] * 2) / 2, np.round(y[:100] * 2) / 2        # on the grid
        x[100:150, 1], y[100:150, 1] = x[100:150, 0], y[100:150, 0]                    # a vertex repeated
        x[150:200, 2], y[150:200, 2] = x[150:200, 0] + 1e-3, y[150:200, 0] + 20         # slivers
        if n == 4:        # convex quads: the triangles' hull order would not be convex; take a rectangle's
            x[:, 2], y[:, 2] = x[:, 1], y[:, 0]
        moved = rng.uniform(0, 1e-3, (300, n)) * (rng.random((300, 1)) < 0.3)
        moved[:5] = 2.0                                                                # a reach of 2 px and more
        moved[5], moved[6, 0] = np.inf, np.nan                                          # the whole buffer
        kernel = coverage.polygon_cells(rasterizer, x, y, moved, 20, 22, bounds)        # some cut by the buffer
        monkeypatch.setattr(coverage, "numba_imports", lambda: False)
        with np.errstate(invalid="ignore"):                                            # the NaN and inf errors
            numpy_cells = coverage.polygon_cells(rasterizer, x, y, moved, 20, 22, bounds)
        monkeypatch.undo()
        for numpy_answer, kernel_answer in zip(numpy_cells, kernel):
            assert numpy_answer.dtype == kernel_answer.dtype and np.array_equal(numpy_answer, kernel_answer)
        _, _, _, covered, certain, single = kernel
        assert covered.any() and (covered != certain).any() == bounds and (single >= 0).any() == bounds


@pytest.mark.parametrize("bounds", [True, False])
@pytest.mark.parametrize("profile", ["llvmpipe", "softpipe", "swiftshader", "generic"])
def test_the_interpolation_kernel_is_the_numpy_interpolation(profile: str, bounds: bool,
                                                             monkeypatch: pytest.MonkeyPatch) -> None:
    """The numba engine of interpolation (``interpolation_kernel``) gives, bitwise, every value
    the numpy path gives (colour, bounds, reasons, depths) for random fragments of triangles and
    of split-free quads (every candidate triangle), perspective (w from 0.2 to 5), with
    constant channels, NaN colours, vertex bounds, moved vertices, degenerate triangles and
    centres outside."""
    pytest.importorskip("numba")
    from glfixed_ref.raster import interpolation
    from glfixed_ref.raster.primitives import candidate_triangles
    from glfixed_ref.raster.profiles import Target

    rng = np.random.default_rng(11)
    target = Target(32, 32, RASTERIZERS[profile], bounds)
    count = 400
    for n, split_free in ((3, False), (4, True), (4, False)):
        x, y = rng.uniform(0, 24, (count, n)), rng.uniform(0, 24, (count, n))
        x[:40], y[:40] = np.round(x[:40] * 2) / 2, np.round(y[:40] * 2) / 2          # on the grid
        x[40:60, 1], y[40:60, 1] = x[40:60, 0], y[40:60, 0]                          # degenerate
        z, w = rng.uniform(0, 1, (count, n)), rng.uniform(0.2, 5, (count, n))
        moved = rng.uniform(0, 1e-3, (count, n)) * (rng.random((count, 1)) < 0.3)
        best = rng.uniform(0, 1, (count, n, 4))
        best[:100, :, 3] = 1.0                                                        # a constant channel
        best[100:110, 0, 1] = np.nan                                                  # undefined colours
        spread = rng.uniform(0, 0.05, (count, n, 4)) * (rng.random((count, 1, 1)) < 0.5)
        color = np.stack([best, np.clip(best - spread, 0, 1), np.clip(best + spread, 0, 1)], axis=2)
        cx, cy = np.floor(x.mean(axis=1) + rng.uniform(-3, 3, count)) + 0.5, np.floor(y.mean(axis=1)) + 0.5
        triples, fan = candidate_triangles(n, split_free and bounds)
        of = rng.integers(0, count, 2 * count)                                        # fragments of each polygon
        cx, cy = cx[of] + rng.integers(-1, 2, len(of)), cy[of] + rng.integers(-1, 2, len(of))
        args = (target, interpolation.Corners(x, y, z, w, moved, color), of, triples, fan, cx, cy)
        kernel = interpolation.interpolate(*args)
        monkeypatch.setattr(interpolation, "numba_imports", lambda: False)
        with np.errstate(invalid="ignore"):                                            # the NaN colours
            numpy_answer = interpolation.interpolate(*args)
        monkeypatch.undo()
        for name, value in numpy_answer.items():
            assert value.dtype == kernel[name].dtype and np.array_equal(value, kernel[name]), name
        reasons = numpy_answer["reasons"]
        assert (reasons & VERTEX).any() and (reasons & SPLIT).any() == (n > 3 and bounds)


def test_a_vertex_that_may_move_far_widens_the_centres_tested():
    """A vertex whose transform may move it by 2 px (``position_error``) may put the triangle's
    left edge 2 px further left: the centre (3.5, 6.5), 1.7 px left of the vertices' box, is
    possible (some rasterizer covers it), though the predicted triangle does not cover it; the
    centre (2.5, 6.5), 2.7 px left, is not (no move of 2 px reaches it)."""
    xy = [(5.2, 5.2), (10.0, 5.2), (5.2, 10.0)]
    red = (1.0, 0.0, 0.0, 1.0)
    moved = replace(polygon(xy, [red]), position_error=np.full(3, 2.0))
    image, lo, hi, why = render([moved], size=(16, 16))
    assert tuple(image[6, 3]) == (0, 0, 0, 0) and (lo[6, 3, 0], hi[6, 3, 0]) == (0, 255) and why[6, 3] & EDGE
    assert hi[6, 2, 0] == 0                    # 2.7 px left of the box: beyond any move


@pytest.mark.parametrize("rasterizer, lo, hi", [
    # llvmpipe interpolates over the window coordinates: red = lambda_1 = x / 4.03 at (2.5, 0.5),
    # 255 * 250 / 403 = 158.19 -> 158.
    ("llvmpipe", 158, 158),
    # SwiftShader over its vertices snapped to 1/16 px: 4.03 * 16 = 64.48 -> 64, v1 at (4, 0):
    # red = 2.5 / 4, 159.375 -> 159.
    ("swiftshader", 159, 159),
])
def test_interpolation_follows_the_profile_s_vertex_positions(rasterizer: str, lo: int, hi: int) -> None:
    colors = [(0, 0, 0, 1), (1, 0, 0, 1), (0, 0, 0, 1)]
    image, low, high, why = render([polygon([(0, 0), (4.03, 0), (0, 4)], colors)], rasterizer=rasterizer)
    assert rne255(Fraction(5, 2) / Fraction(403, 100)) == 158 and rne255(Fraction(5, 8)) == 159
    assert image[0, 2, 0] == low[0, 2, 0] == lo and high[0, 2, 0] == hi


def test_generic_interpolation_admits_snapped_and_window_positions() -> None:
    # The same triangle under "generic" (any 4-bit snapping, interpolated over either): both
    # bytes above are inside its bound.
    colors = [(0, 0, 0, 1), (1, 0, 0, 1), (0, 0, 0, 1)]
    image, low, high, why = render([polygon([(0, 0), (4.03, 0), (0, 4)], colors)], rasterizer="generic")
    assert low[0, 2, 0] <= 158 and high[0, 2, 0] >= 159


def test_swiftshader_snaps_a_vertex_on_a_snapping_tie_either_way() -> None:
    # v1 at x = 4 + 1/32, halfway between the 1/16 grid points 4 and 4 + 1/16: red = 2.5 / 4
    # (159.375 -> 159) or 2.5 / (4 + 1/16) (156.92 -> 157), and the bound holds both.
    colors = [(0, 0, 0, 1), (1, 0, 0, 1), (0, 0, 0, 1)]
    image, low, high, why = render([polygon([(0, 0), (4 + 1 / 32, 0), (0, 4)], colors)], rasterizer="swiftshader")
    assert rne255(Fraction(5, 2) / Fraction(65, 16)) == 157
    assert low[0, 2, 0] <= 157 and high[0, 2, 0] >= 159


@pytest.mark.parametrize("depth_func", sorted(DEPTH_FUNCS))
def test_the_resolve_kernel_is_the_numpy_resolve(depth_func: int, monkeypatch: pytest.MonkeyPatch) -> None:
    """The numba engine of the depth test and colour write (``resolve_kernel``) leaves every
    buffer bitwise as the numpy rounds do: random fragments, up to a dozen a pixel, over a
    buffer drawn before, for each depth function, with the depth test and write on and off, keys
    equal to the stored ones (invariance), certain and uncertain coverage, and predicted depths
    that are NaN or beyond int64."""
    pytest.importorskip("numba")
    from glfixed_ref.raster import framebuffer
    from glfixed_ref.raster.fragments import Fragments

    rng = np.random.default_rng(depth_func)
    count, size = 3000, 16 * 16
    depth = rng.uniform(0, 2**24, count)
    depth[:10], depth[10:20] = np.nan, 1e30
    depth_lo = np.floor(np.where(np.arange(count) < 20, 0.0, depth) - rng.uniform(0, 3, count)).astype(np.int64)
    keys = rng.integers(0, 4, count)
    frags = Fragments(
        pixel=rng.integers(0, size, count), order=rng.integers(0, 200, count), covered=rng.random(count) < 0.8,
        certain=rng.random(count) < 0.6, color=rng.integers(0, 256, (count, 4)).astype(np.uint8),
        lo=rng.integers(0, 128, (count, 4)).astype(np.uint8), hi=rng.integers(128, 256, (count, 4)).astype(np.uint8),
        reasons=rng.integers(0, 32, count).astype(np.uint8), depth=depth, depth_lo=depth_lo,
        depth_hi=depth_lo + rng.integers(0, 4, count), depth_key=keys, edge_key=np.zeros(count, np.int64),
        edge_side=np.zeros(count, np.int8))
    first = frags.take(np.arange(size) % count)        # what the buffer held before: every pixel drawn
    for depth_test, depth_write in ((True, True), (True, False), (False, True)):
        buffers = []
        for engine in ("numba", "numpy"):
            if engine == "numpy":
                monkeypatch.setattr(framebuffer, "numba_imports", lambda: False)
            fb = Framebuffer(16, 16)
            with np.errstate(invalid="ignore"):             # the NaN depths' cast
                fb._resolve(replace(first, pixel=np.arange(size)), np.arange(size), True, DEPTH_FUNCS[enums.GL_ALWAYS], True)
                fb._resolve(frags, np.arange(count), depth_test, DEPTH_FUNCS[depth_func], depth_write)
            monkeypatch.undo()
            buffers.append([fb._color, fb._lo, fb._hi, fb._reasons, fb._depth, fb._depth_lo, fb._depth_hi,
                            fb._depth_key])
        for mine, theirs in zip(*buffers):
            assert mine.dtype == theirs.dtype and np.array_equal(mine, theirs)


def test_the_raster_kernels_do_not_depend_on_the_threads(monkeypatch: pytest.MonkeyPatch) -> None:
    """Coverage (its setup and its cells) and interpolation cut into ranges for the threads
    (``parallel.each``) give, bitwise, what one range gives: a draw of 300 triangles cut in 1 and
    in 3, every range as small as one polygon or fragment may be."""
    pytest.importorskip("numba")
    from glfixed_ref import parallel
    from glfixed_ref.raster import coverage_kernel, interpolation_kernel

    rng = np.random.default_rng(3)
    x, y = rng.uniform(0, 24, (300, 3)), rng.uniform(0, 24, (300, 3))
    fb = Framebuffer(24, 24)
    colors = rng.uniform(0.2, 0.8, (300, 3, 4))
    polys = [polygon(np.column_stack([x[k], y[k]]), colors[k], z=rng.uniform(0, 1, 3), lo=colors[k] - 0.1,
                     hi=colors[k] + 0.1) for k in range(300)]
    answers = []
    for cut in (1, 3):
        monkeypatch.setattr(parallel, "threads", lambda cut=cut: cut)
        monkeypatch.setattr(coverage_kernel, "THREAD_MINIMUM", 1)
        monkeypatch.setattr(coverage_kernel, "SETUP_MINIMUM", 1)
        monkeypatch.setattr(interpolation_kernel, "THREAD_MINIMUM", 1)
        fb = Framebuffer(24, 24)
        fb.draw(polys, True, enums.GL_LESS, True)
        answers.append([fb.read(0, 0, 24, 24), *fb.bounds(0, 0, 24, 24), fb.reasons(0, 0, 24, 24)])
        monkeypatch.undo()
    assert all(np.array_equal(one, cut) for one, cut in zip(*answers))
