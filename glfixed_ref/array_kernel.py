"""The numba engine of a draw's reading of its float client arrays (§2.8, ``Context._array_vertices``):
each element's coordinates (x, y, z, w with the defaults 0, 0, 1 that GL fills in) and its normal,
as float64, in one loop over the elements on every core, where numpy converted a column at a
time.  Each value is a GLfloat or GLdouble converted to float64 exactly, as numpy converts it, so
both are bitwise the same (``tests/test_model_pipeline.py``).

Imported only where numba imports (``tiers.numba_imports``).  Module-level and cached on disk
(``cache=True``), closing over nothing.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

from .parallel import each, ranges

#: Fewest elements a range of one thread takes.
ROWS_MINIMUM = 16384


def read(coordinates: np.ndarray, normals: np.ndarray | None) -> tuple[np.ndarray, np.ndarray | None]:
    """(M, 4) float64 positions of coordinates (M, size), size 2 to 4 (z = 0 and w = 1 where the
    array gives none), and (M, 3) float64 normals of ``normals`` (M, 3) where given; both float32
    or float64 views of the client arrays, of any strides."""
    count = len(coordinates)
    positions = np.empty((count, 4))
    out = np.empty((count if normals is not None else 0, 3))
    given = normals if normals is not None else out

    def rows(begin: int, end: int) -> None:
        _read_rows(coordinates, given, positions, out, normals is not None, begin, end)

    each(rows, ranges(count, ROWS_MINIMUM))
    return positions, (out if normals is not None else None)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _read_rows(coordinates: Any, normals: Any, positions: Any, out: Any, with_normals: bool, begin: int,
               end: int) -> None:
    """The rows [begin, end) of ``read``."""
    size = coordinates.shape[1]
    for k in range(begin, end):
        positions[k, 0], positions[k, 1] = coordinates[k, 0], coordinates[k, 1]
        positions[k, 2] = coordinates[k, 2] if size > 2 else 0.0
        positions[k, 3] = coordinates[k, 3] if size > 3 else 1.0
        if with_normals:
            out[k, 0], out[k, 1], out[k, 2] = normals[k, 0], normals[k, 1], normals[k, 2]
