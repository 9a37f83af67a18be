"""Measure an ES 1.1 driver's rasterizer against exact values: which vertex positions its colour
interpolation uses, and how it draws points of sizes that are not whole numbers.

    PYTHONPATH=. python tools/measure_es_raster.py [--backend angle-swiftshader] [--triangles 20]

Triangles: random unlit SMOOTH triangles of random float32 colours in a 128 x 128 window, in
four sets (clip w 1 or random in [0.3, 3]; vertices within 0.9 of NDC, or within 1.6 so that the
view volume cuts them).  At every centre well inside (barycentric weights above 0.01) the
perspective-correct colour (§3.5.1 eq. 3.4) is computed in float64 over the window vertices as
they are, snapped to 1/16 px (round to nearest and down) and to 1/256 px, and each is rounded
(§2.14.9); the table counts the channels whose byte differs from the driver's.  Points: single
points of sizes 1.4 ... 5.2 at random positions, compared to the square whose sides, the
position ± size / 2, are snapped to 1/16 px (docs/BOUNDS.md, "Interpolation";
conformance/expectations/angle-swiftshader.json, unrounded-point-size).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

import numpy as np

from conformance.backends.gles1 import ESExecutor, open_angle_executor, open_mesa_executor
from glfixed_ref import enums as E

SIZE = 128
SNAPPINGS: dict[str, Callable[[np.ndarray], np.ndarray] | None] = {
    "window": None,
    "1/16 nearest": lambda v: np.rint(v * 16) / 16,
    "1/16 down": lambda v: np.floor(v * 16) / 16,
    "1/256 nearest": lambda v: np.rint(v * 256) / 256,
}


def _fresh(ex: ESExecutor) -> None:
    ex.reset(SIZE, SIZE)
    ex.call("glDisable", [E.GL_DITHER])
    ex.call("glClearColor", [0, 0, 0, 0])
    ex.call("glClear", [E.GL_COLOR_BUFFER_BIT])


def _triangle(ex: ESExecutor, vertices: np.ndarray, colors: np.ndarray) -> np.ndarray:
    _fresh(ex)
    ex.call("glShadeModel", [E.GL_SMOOTH])
    for array in (E.GL_VERTEX_ARRAY, E.GL_COLOR_ARRAY):
        ex.call("glEnableClientState", [array])
    ex.call("glVertexPointer", [4, E.GL_FLOAT, 0, vertices])
    ex.call("glColorPointer", [4, E.GL_FLOAT, 0, colors])
    ex.call("glDrawArrays", [E.GL_TRIANGLES, 0, 3])
    return ex.read_pixels().astype(np.int64)


def _exact(vertices: np.ndarray, colors: np.ndarray, snap: Callable[[np.ndarray], np.ndarray] | None
           ) -> tuple[np.ndarray, np.ndarray]:
    """(H, W, 4) 255 times the exact colour at each centre, and (H, W) the centres well inside."""
    v = vertices.astype(np.float64)
    x, y = (v[:, 0] / v[:, 3] + 1) * SIZE / 2, (v[:, 1] / v[:, 3] + 1) * SIZE / 2
    if snap is not None:
        x, y = snap(x), snap(y)
    cx, cy = np.meshgrid(np.arange(SIZE) + 0.5, np.arange(SIZE) + 0.5)
    area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
    l1 = ((cx - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (cy - y[0])) / area
    l2 = ((x[1] - x[0]) * (cy - y[0]) - (cx - x[0]) * (y[1] - y[0])) / area
    weights = np.stack([1 - l1 - l2, l1, l2], axis=-1)
    over_w = weights / v[:, 3]
    mu = over_w / over_w.sum(axis=-1, keepdims=True)
    return 255 * (mu @ colors.astype(np.float64)), np.all(weights > 0.01, axis=-1)


def triangles(ex: ESExecutor, count: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    print(f"{'set':<28} {'channels':>9} " + " ".join(f"{name:>14}" for name in SNAPPINGS))
    for perspective in (False, True):
        for reach in (0.9, 1.6):
            channels, differ = 0, dict.fromkeys(SNAPPINGS, 0)
            for _ in range(count):
                w = rng.uniform(0.3, 3, 3) if perspective else np.ones(3)
                xy = rng.uniform(-reach, reach, (3, 2)) * w[:, None]
                vertices = np.float32(np.column_stack([xy, np.zeros(3), w]))
                colors = rng.uniform(0, 1, (3, 4)).astype(np.float32)
                pixels = _triangle(ex, vertices, colors)
                _, inside = _exact(vertices, colors, SNAPPINGS["1/16 nearest"])
                channels += 4 * int(inside.sum())
                for name, snap in SNAPPINGS.items():
                    value, _ = _exact(vertices, colors, snap)
                    differ[name] += int((np.rint(value[inside]) != pixels[inside]).sum())
            label = f"w {'0.3-3' if perspective else '1'}, NDC within {reach}"
            print(f"{label:<28} {channels:>9} " + " ".join(f"{differ[n]:>14}" for n in SNAPPINGS))


def points(ex: ESExecutor, count: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    centres = np.arange(SIZE) + 0.5
    differ = total = 0
    for size in (1.4, 2.3, 2.5, 3.6, 4.5, 5.2):
        for _ in range(count):
            position = np.float32(rng.uniform(10, SIZE - 10, 2))
            _fresh(ex)
            ex.call("glMatrixMode", [E.GL_PROJECTION])
            ex.call("glOrthof", [0, SIZE, 0, SIZE, -1, 1])
            ex.call("glPointSize", [size])
            ex.call("glEnableClientState", [E.GL_VERTEX_ARRAY])
            ex.call("glVertexPointer", [2, E.GL_FLOAT, 0, [position]])
            ex.call("glDrawArrays", [E.GL_POINTS, 0, 1])
            drawn = ex.read_pixels()[..., 3] > 0
            half = np.float32(size) / 2
            ok = True
            for axis, p in ((0, position[0]), (1, position[1])):
                low, high = np.rint((p - half) * 16) / 16, np.rint((p + half) * 16) / 16
                inside, edge = (centres > low) & (centres < high), (centres == low) | (centres == high)
                ok &= bool(np.all((drawn.any(axis=axis) == inside) | edge))
            total += 1
            differ += not ok
    print(f"points: {total - differ} of {total} cover the centres of the square of side size, its sides snapped to 1/16 px")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--backend", choices=("angle-swiftshader", "egl-llvmpipe-gles1"), default="angle-swiftshader")
    parser.add_argument("--triangles", type=int, default=20, help="triangles per set")
    parser.add_argument("--points", type=int, default=40, help="points per size")
    parser.add_argument("--seed", type=int, default=3)
    args = parser.parse_args()
    ex = open_angle_executor() if args.backend == "angle-swiftshader" else open_mesa_executor()
    triangles(ex, args.triangles, args.seed)
    points(ex, args.points, args.seed)


if __name__ == "__main__":
    main()
