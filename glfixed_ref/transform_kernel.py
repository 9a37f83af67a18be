"""The numba engine of the vertex stage's products (§2.10, §2.11.3; ``Pipeline.transform``): the
eye coordinates M v, the clip coordinates P (M v) and the eye normals' product N n, in one loop
over the vertices, where numpy's BLAS takes three passes and a fixed cost a call (some 20 us a
block of rows: ``matrix.in_blocks``).

Every element is the one numpy's product gives.  The OpenBLAS of numpy's wheels, on an x86-64 with
fused multiply-add (found against exact rational arithmetic on this project's machines), computes
each element of a product as fused multiply-adds, in the order of the terms, into an accumulator
that starts at +0, and adds that to the output it zeroed first (beta = 0):

    c = 0 + fma(a3, b3, fma(a2, b2, fma(a1, b1, fma(a0, b0, 0))))

The kernel computes that with LLVM's ``llvm.fma.f64`` (one rounding each, as the instruction
does), ``fastmath`` off so that nothing is reassociated and ``0 + x`` is kept (it turns -0 into
+0).  Another BLAS may sum in another order, so ``matches_blas`` compares the kernel with numpy's
products on this machine, once per process (random rows over the whole range of exponents,
zeros of both signs, subnormals, infinities and NaN, the row counts ``matrix.blocks`` gives):
where one bit of one element differs, ``Pipeline.transform`` keeps numpy's products.  Only rows
numpy hands to BLAS take the kernel (float64, C-contiguous, two rows or more: numpy multiplies a
broadcast view and a single row in loops of its own, summed without fused multiply-adds).

Imported only where numba imports (``tiers.numba_imports``).  Module-level and cached on disk
(``cache=True``), closing over nothing.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from .matrix import PRODUCT_ROWS
from .parallel import each, ranges

#: Fewest vertices a range of one thread takes (a thread's hand-off costs some 20 us, a vertex
#: some 4 ns).
ROWS_MINIMUM = 8192


@intrinsic
def _fma(typingctx: Any, a: Any, b: Any, c: Any) -> Any:
    """a * b + c rounded once (LLVM's fma), float64."""
    if not (a == types.float64 and b == types.float64 and c == types.float64):
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        double = ir.DoubleType()
        function = cgutils.get_or_insert_function(builder.module, ir.FunctionType(double, [double] * 3), "llvm.fma.f64")
        return builder.call(function, args)
    return types.float64(types.float64, types.float64, types.float64), codegen


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _dot4(a0: float, a1: float, a2: float, a3: float, m: Any, i: int) -> float:
    """Element i of m @ (a0, a1, a2, a3), as OpenBLAS sums it (the module docstring)."""
    total: float = _fma(a0, m[i, 0], 0.0)  # type: ignore[call-arg]  # numba's @intrinsic passes typingctx itself
    total = _fma(a1, m[i, 1], total)
    total = _fma(a2, m[i, 2], total)
    return 0.0 + _fma(a3, m[i, 3], total)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _dot3(a0: float, a1: float, a2: float, m: Any, i: int) -> float:
    """Element i of m @ (a0, a1, a2), as OpenBLAS sums it."""
    total: float = _fma(a0, m[i, 0], 0.0)  # type: ignore[call-arg]
    total = _fma(a1, m[i, 1], total)
    return 0.0 + _fma(a2, m[i, 2], total)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _transform_rows(positions: Any, modelview: Any, projection: Any, normals: Any, inverse_t: Any, eye: Any,
                    clip: Any, eye_normals: Any, with_normals: bool, begin: int, end: int) -> None:
    """The rows [begin, end) of ``transform``: each output element's four (three) fused
    multiply-adds depend on each other, the elements and rows do not, so the core overlaps them."""
    for k in range(begin, end):
        x, y, z, w = positions[k, 0], positions[k, 1], positions[k, 2], positions[k, 3]
        e0, e1 = _dot4(x, y, z, w, modelview, 0), _dot4(x, y, z, w, modelview, 1)
        e2, e3 = _dot4(x, y, z, w, modelview, 2), _dot4(x, y, z, w, modelview, 3)
        eye[k, 0], eye[k, 1], eye[k, 2], eye[k, 3] = e0, e1, e2, e3
        for i in range(4):
            clip[k, i] = _dot4(e0, e1, e2, e3, projection, i)
        if with_normals:
            nx, ny, nz = normals[k, 0], normals[k, 1], normals[k, 2]
            for i in range(3):
                eye_normals[k, i] = _dot3(nx, ny, nz, inverse_t, i)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _products(rows: Any, matrix: Any, out: Any) -> None:
    """out = rows @ matrix.T, rows (N, 4) or (N, 3), by ``_dot4`` or ``_dot3`` (for ``matches_blas``)."""
    for k in range(rows.shape[0]):
        for i in range(matrix.shape[0]):
            if rows.shape[1] == 4:
                out[k, i] = _dot4(rows[k, 0], rows[k, 1], rows[k, 2], rows[k, 3], matrix, i)
            else:
                out[k, i] = _dot3(rows[k, 0], rows[k, 1], rows[k, 2], matrix, i)


def takes(rows: np.ndarray | None) -> bool:
    """Whether the kernel's product of ``rows`` is numpy's: rows numpy hands to BLAS (two float64
    rows or more, C-contiguous), on a machine whose BLAS the kernel matches (``matches_blas``)."""
    return rows is not None and rows.dtype == np.float64 and rows.ndim == 2 and len(rows) >= 2 \
        and rows.flags.c_contiguous and matches_blas()


def transform(positions: np.ndarray, modelview: np.ndarray, projection: np.ndarray, normals: np.ndarray | None,
              inverse_t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Eye (N, 4) = positions (N, 4) @ modelview.T, clip (N, 4) = eye @ projection.T and, where
    ``normals`` (N, 3) are given, their product normals @ inverse_t.T (N, 3), float64: each
    element numpy's (where ``matches_blas``), the rows on every core (``parallel.each``)."""
    count = len(positions)
    eye, clip = np.empty((count, 4)), np.empty((count, 4))
    eye_normals = np.empty((count if normals is not None else 0, 3))
    given = normals if normals is not None else eye_normals

    def rows(begin: int, end: int) -> None:
        _transform_rows(positions, modelview, projection, given, inverse_t, eye, clip, eye_normals,
                        normals is not None, begin, end)

    each(rows, ranges(count, ROWS_MINIMUM))
    return eye, clip, (eye_normals if normals is not None else None)


@lru_cache(maxsize=1)
def matches_blas() -> bool:
    """Whether the kernel's products are, bit for bit, numpy's on this machine: 4 x 4 and 3 x 3
    matrices times rows of the row counts ``matrix.blocks`` makes a block of (2 to PRODUCT_ROWS + 63;
    around BLAS's own blocks of 4 and 8 rows, and the largest), their elements over the whole range of exponents
    and 10% of them zeros of both signs, subnormals, infinities and NaN, and half the rows zeros
    and subnormals alone (products that round to zeros of either sign)."""
    rng = np.random.default_rng(2026)
    special = np.array([0.0, -0.0, 5e-324, -5e-324, 1e-310, -1e-310, np.inf, -np.inf, np.nan, 1e308, -1e308])
    counts = [2, 3, 5, 7, 8, 9, 63, 64, 65, 1000, PRODUCT_ROWS, PRODUCT_ROWS + 63]
    with np.errstate(all="ignore"):
        for k in (4, 3):
            for count in counts:
                rows = rng.normal(size=(count, k)) * 10.0 ** rng.integers(-300, 300, size=(count, k))
                chosen = rng.random((count, k)) < 0.1
                rows[chosen] = rng.choice(special, size=int(chosen.sum()))
                # Rows of zeros and subnormals alone, whose products round to zeros of either sign.
                rows[:count // 2] = rng.choice(special[:6], size=(count // 2, k))
                matrix = rng.normal(size=(k, k)) * 10.0 ** rng.integers(-8, 8, size=(k, k))
                if count == counts[-1]:
                    matrix[0, 0], matrix[1, 2] = np.nan, -np.inf
                ours = np.empty((count, k))
                _products(rows, matrix, ours)
                if not np.array_equal(ours.view(np.uint64), np.matmul(rows, matrix.T).view(np.uint64)):
                    return False
    return True
