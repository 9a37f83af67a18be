"""Matrices and matrix stacks (§2.11.2).  Column-vector convention: v_eye = M @ v_object.

GL passes matrices in column-major order: ``from_gl(m16)`` and ``to_gl(M)`` convert.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from . import enums
from .errors import GLError
from .parallel import each, ranges


def from_gl(values: np.ndarray) -> np.ndarray:
    """16 values in GL's column-major order -> (4, 4) matrix."""
    return np.asarray(values, dtype=np.float64).reshape(4, 4).T.copy()


def to_gl(matrix: np.ndarray) -> np.ndarray:
    """(4, 4) matrix -> 16 values in GL's column-major order."""
    return matrix.T.reshape(16).copy()


#: Rows of each product ``transformed`` takes, a multiple of its kernels' rows a step (64), and
#: with a last block's fewer than 64 rows within OpenBLAS's threshold for threads (65536
#: multiply-adds times 4) for 4 x 4 and 3 x 3 matrices.
PRODUCT_ROWS = 16320


def blocks(count: int, size: int = PRODUCT_ROWS) -> list[tuple[int, int]]:
    """[start, end) of the blocks of ``count`` rows that products take: ``size`` rows each (a
    multiple of 64), the last taking the fewer than 64 rows after it, so that no block is one
    row (numpy multiplies one row as a vector, summed in another order) unless ``count`` is."""
    starts = list(range(0, count - 63, size)) or [0]
    return list(zip(starts, [*starts[1:], count]))


def in_blocks(work: Callable[[int, int], object], count: int, size: int = PRODUCT_ROWS) -> None:
    """``work(start, end)`` of every block of ``count`` rows (``blocks``), the blocks shared
    among the kernels' threads (``parallel.each``), each thread taking its blocks in turn."""
    cut = blocks(count, size)

    def run(first: int, last: int) -> None:
        for start, end in cut[first:last]:
            work(start, end)

    each(run, ranges(len(cut), 1))


def transformed(rows: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """(N, k) rows, each a column vector v -> (N, k) the rows of M v (``rows @ matrix.T``), float64,
    a block of rows at a time (``in_blocks``).  numpy's BLAS would split a larger product over
    every core itself, its threads waiting on each other spinning, so that on a machine where
    another process held a core each product waited for the thread descheduled there (the
    feedback of 10^5 points: a median 107 ms, the fastest 13 ms).  A block runs on the thread
    that asks, and gives each row bit for bit what the whole product gives (the same kernel sums
    each row's products, in the same order; ``blocks`` never makes a block of one row)."""
    out = np.empty((len(rows), matrix.shape[0]), dtype=np.result_type(rows, matrix))
    in_blocks(lambda start, end: np.matmul(rows[start:end], matrix.T, out=out[start:end]), len(rows))
    return out


def translate(x: float, y: float, z: float) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def scale(x: float, y: float, z: float) -> np.ndarray:
    return np.diag([x, y, z, 1.0])


def rotate(angle_degrees: float, x: float, y: float, z: float) -> np.ndarray:
    """Rotation by ``angle`` degrees about (x, y, z), normalised (§2.11.2 glRotate).

    A zero axis gives the identity (the spec does not define it; Mesa does this).
    """
    length = math.sqrt(x * x + y * y + z * z)
    if length == 0.0:
        return np.eye(4)
    x, y, z = x / length, y / length, z / length
    c, s = math.cos(math.radians(angle_degrees)), math.sin(math.radians(angle_degrees))
    r = np.array([[x * x * (1 - c) + c, x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
                  [y * x * (1 - c) + z * s, y * y * (1 - c) + c, y * z * (1 - c) - x * s],
                  [x * z * (1 - c) - y * s, y * z * (1 - c) + x * s, z * z * (1 - c) + c]])
    m = np.eye(4)
    m[:3, :3] = r
    return m


def ortho(left: float, right: float, bottom: float, top: float, near: float, far: float) -> np.ndarray:
    """glOrtho's matrix (§2.11.2); the caller checks l != r, b != t, n != f."""
    m = np.eye(4)
    m[0, 0] = 2 / (right - left)
    m[1, 1] = 2 / (top - bottom)
    m[2, 2] = -2 / (far - near)
    m[:3, 3] = (-(right + left) / (right - left), -(top + bottom) / (top - bottom),
                -(far + near) / (far - near))
    return m


def frustum(left: float, right: float, bottom: float, top: float, near: float, far: float) -> np.ndarray:
    """glFrustum's matrix (§2.11.2); the caller checks n, f > 0, l != r, b != t, n != f."""
    m = np.zeros((4, 4))
    m[0, 0] = 2 * near / (right - left)
    m[1, 1] = 2 * near / (top - bottom)
    m[0, 2] = (right + left) / (right - left)
    m[1, 2] = (top + bottom) / (top - bottom)
    m[2, 2] = -(far + near) / (far - near)
    m[2, 3] = -2 * far * near / (far - near)
    m[3, 2] = -1.0
    return m


class MatrixStack:
    """One matrix stack with its implementation-dependent maximum depth (§2.11.2)."""

    def __init__(self, max_depth: int) -> None:
        self.max_depth = max_depth
        self.stack = [np.eye(4)]

    @property
    def top(self) -> np.ndarray:
        return self.stack[-1]

    @top.setter
    def top(self, matrix: np.ndarray) -> None:
        self.stack[-1] = np.asarray(matrix, dtype=np.float64)

    @property
    def depth(self) -> int:
        return len(self.stack)

    def push(self, function: str) -> None:
        if len(self.stack) >= self.max_depth:
            raise GLError(enums.GL_STACK_OVERFLOW, f"{function}: matrix stack is full ({self.max_depth})")
        self.stack.append(self.top.copy())

    def pop(self, function: str) -> None:
        if len(self.stack) <= 1:
            raise GLError(enums.GL_STACK_UNDERFLOW, f"{function}: matrix stack holds one matrix")
        self.stack.pop()


def normal_matrix(modelview: np.ndarray) -> np.ndarray:
    """The (3, 3) matrix that maps object normals to eye normals: n_eye = N @ n (§2.11.3).

    The spec transforms a row vector by the inverse of the upper-left 3x3 of M; as a column
    vector that is the inverse transpose.  A singular modelview gives NaNs (undefined).
    """
    upper = modelview[:3, :3]
    with np.errstate(all="ignore"):
        try:
            return np.linalg.inv(upper).T
        except np.linalg.LinAlgError:
            return np.full((3, 3), np.nan)


def normal_rows(normals: np.ndarray, inverse_t: np.ndarray, normalize: bool, rescale: bool, out: np.ndarray) -> None:
    """Object normals (n, 3) -> their eye normals (§2.11.3) into out (n, 3): the product
    n' = N @ n (inverse_t: the modelview's ``normal_matrix``; a block of ``blocks``, never one row
    of more), then ``normal_scaling``."""
    with np.errstate(all="ignore"):      # NaN and Inf are undefined, not errors (on any thread)
        np.matmul(normals, inverse_t.T, out=out)
    normal_scaling(out, inverse_t, normalize, rescale)


def normal_scaling(out: np.ndarray, inverse_t: np.ndarray, normalize: bool, rescale: bool) -> None:
    """The eye normals' scaling (§2.11.3), in place on their product n' = N @ n, out (n, 3): with
    GL_RESCALE_NORMAL, n' *= f with f = 1 / sqrt(m31^2 + m32^2 + m33^2), the m3j being the third
    row of the inverse of the upper-left 3x3 (that is, the length of the transformed (0, 0, 1));
    with GL_NORMALIZE, n' /= |n'|.  A zero normal under GL_NORMALIZE gives NaN: the spec leaves it
    undefined.  Each row on its own, so a block's rows are the whole's."""
    with np.errstate(all="ignore"):
        if rescale and not normalize:
            third_row = inverse_t[:, 2]          # the third row of the inverse, i.e. N's third column
            out /= np.sqrt(np.dot(third_row, third_row))
        if normalize:
            out /= np.linalg.norm(out, axis=1, keepdims=True)
