"""numpy's NaN rules for the numba kernels (``compiled.py`` aside, ``bounds_kernel.py`` and
``raster/coverage_kernel.py``, ``raster/interpolation_kernel.py``): scalar forms of
``np.minimum``, ``np.maximum`` and ``np.clip(c, 0, 1)`` that give what numpy's give, NaN included,
so that a kernel is bitwise its numpy engine.  Imported only where numba imports."""

from __future__ import annotations

from typing import Any

import numba


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def minimum(a: Any, b: Any) -> Any:
    """numpy.minimum of two floats of one type: NaN if either is."""
    return a if (a <= b or a != a) else b


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def maximum(a: Any, b: Any) -> Any:
    """numpy.maximum of two floats of one type: NaN if either is."""
    return a if (a >= b or a != a) else b


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def clamp(c: Any) -> Any:
    """numpy.clip(c, 0, 1) of a float64: NaN stays NaN."""
    return minimum(maximum(c, 0.0), 1.0)
