"""The numba engine of the float32 and fast tiers: the lighting equation of §2.14.1 as one kernel.

    c = e_cm + a_cm * a_cs + sum_i att_i * spot_i * (a_cm * a_cli + (n . VP_i) d_cm * d_cli
                                                    + f_i * (n . h_i)^s_rm * s_cm * s_cli)

``light`` splits the vertices into one run per CPU (``parallel.each``, a thread pool; the kernel
releases the GIL).  The kernel takes its run in blocks of BLOCK vertices (the fast tier:
FAST_BLOCK); in each block, over the Program's lights, each light's flags (positional, spot,
attenuated, ambient, diffuse, specular) decide at run time which of its factors and terms it
evaluates, as ``evaluate._light`` does, each step one loop over the block that LLVM vectorises
(16 float32 lanes with AVX-512).  Every vertex is computed in those vector loops (a block's tail
lanes compute spare values), so its colour does not depend on how the vertices are split.  While
a block computes, each light prefetches a part of the next block's inputs and outputs into the
caches (``_prefetcher``), so that a block's copies in and out do not wait on memory (at 10^6
vertices on one thread, 10% of the float32 tier's time and 15% of the fast tier's).  The kernel
is compiled per tier and per material layout (one for all vertices, or one per vertex), for
float32 inputs only (``light`` converts others as ``evaluate`` would, INPUT_ROWS at a time), never per Program: one
body (``_light_blocks``) with the tier and the layout as constant arguments, compiled with each
tier's flags (``_jit``), and four module-level kernels that call it, which close over nothing and
so are found in numba's disk cache (``cache=True``) by every later process: a fresh process loads
them in well under a second, where compiling takes tens of seconds (``tests/test_cold_start.py``).

The float32 tier (``kernel(fast=False, ...)``) performs the float32 tier's operations of
``evaluate.py`` in the same order, in IEEE single precision (``fastmath=False``: no
reassociation, no fused multiply-add; +, *, / and sqrt are exactly rounded in every lane), so its
colours are those of the numpy engine but for the last bits of x^y, which it computes as
``power`` below (vectorised, where libm's ``powf`` is one call per vertex) instead of numpy's
``powf``.  The fast tier (``kernel(fast=True, ...)``) is the same code with the fast tier's forms:
its own x^y (``fast_power``), one reciprocal square root for VP and ||VP||, a reciprocal and
three multiplications for a unit vector, the half-vector identities of a unit VP with an infinite
viewer (``evaluate._n_dot_half``), a light's ambient and diffuse terms both computed (the one the
Program skips has a black light colour, so adds 0: ``Tier.select``'s multiplication, no branch in
the vector loop), one product att_i spot_i f_i (n . h_i)^s_rm for the three specular channels, and
LLVM's contraction into fused multiply-adds, reassociation and reciprocal estimates
(``FAST_MATH``; never the no-NaN/no-Inf assumptions, so that undefined inputs are still flagged).

x^y = 2^(y log2 x), as llvmpipe's ``lp_build_pow``, for x >= 0 and y >= 0 (float32):

- log2 x: x = m 2^k with m in [sqrt(1/2), sqrt(2)) read from x's bits (a subnormal x scaled by
  2^24 first), log2 m = s (c0 + c1 z + c2 z^2 + ...) with s = (m - 1)/(m + 1), z = s^2 <= 0.0295,
  the series of 2 atanh(s) / ln 2 (c_j = 2 / ((2j + 1) ln 2), ``LOG2_SERIES``);
- 2^t: t = r + f with r = rint(t), |f| <= 1/2 (exact), 2^f = sum (f ln 2)^j / j!
  (``EXP2_SERIES``), times 2^r built in the exponent bits (in two halves, so that t above 128
  gives inf); t is clamped to [-125, 130] and a result below 2^-125 is 0 (so that no lane
  computes a subnormal, which x86 does in microcode, some 100 times slower; the bounds admit
  such a flush, ``evaluate.FLUSH_TINY``);
- x = 0 gives 0, x = 1 gives 1 exactly, y = 0 gives 1 (0^0 = 1, as numpy and libm), x NaN or
  +inf gives x.

Error of the float32 tier's power (5 log terms, degree 7; u = 2^-24): m - 1 is exact, s has
relative error <= 2u, the sum of the series 2u more and its truncation z^5 / 11 < 2^-29, so
log2 m is within 4.1u relative and log2 x = k + log2 m within 4.1u + u relative (|log2 m| <= 1/2
<= |log2 x| where k != 0); y log2 x adds u, so t is within 6.1u |t|.  2^f's truncation is below
(ln2 / 2)^8 / 8! < 2^-27 and its Horner sum's rounding about 1.7u, and scaling by 2^r is exact:
the relative error of x^y is within about 2u + 4.3u |y log2 x| = 2^-23 + 2^-21.9 |y log2 x|,
inside the 2^-20 + 2^-21 |y log2 x| of a conforming pow that the bounds admit (``evaluate.POW_EPS_*``;
measured: 0.37 of it at most, 2^21 random samples) and, since x^y |y log2 x| <= 1 / (e ln 2) for
x^y <= 1, within 2^-21 absolute: under 2e-4 LSB of RGBA8 for a light and material colour of 1.

The fast tier's x^y (``fast_power``) is the same 2^(y log2 x) with cheaper steps:

- log2 m = d P(d), d = m - 1 (exact), P the quartic ``FAST_LOG2`` (no division; relative error
  below 2^-14.28), x's bits taken as they are (a subnormal x counts as 0);
- 2^f = 1 + f Q(f), Q the cubic ``FAST_EXP2`` (relative error below 2^-18.4, and 2^0 = 1 exactly),
  both polynomials the best of their degree for the relative error;
- 2^r added to the exponent bits of 2^f (t at most 127: a power above 2^127 is an undefined
  result, §2.1.1), and 0 where t < -125;
- x = 0 gives 0, x = 1 gives 1 exactly, y = 0 gives 1; a NaN or infinite x (an undefined input)
  gives a number.

Its error (``tiers.FAST_POWER_ERROR``): log2 m, and so log2 x, within e = 2^-14.28 + 5u relative
(the Horner sum's roundings 4u, k + d P(d) one more), t = y log2 x within (e + u) |t|, which 2^t
turns into a relative error 2^((e + u) |t|) - 1 below 2^-14.75 |t| for |t| <= 127, and 2^f
within 2^-18.4 + 1.3u: |fast_power(x, y) - x^y| <= x^y (a + b |t|), t = y log2 x,
(a, b) = (2^-18.25, 2^-14.6) (10^7 random samples need b = 2^-14.81 with that a).

The fast tier's colour error.  Every other operation of the fast tier is a float32 operation
within the error the model's float32 bound [lo, hi] allows for it (LLVM's reciprocal square root
is an estimate with one Newton step, within 2u; a fused multiply-add rounds once), so only its
x^y can take it outside, by at most that x^y's error.  The two powers are factors: spot_i of
light i's whole contribution X_i = att_i spot_i (|a_cm a_cli| + |(n . VP_i) d_cm d_cli| + |S_i|),
S_i = f_i (n . h_i)^s_rm s_cm s_cli, and (n . h_i)^s_rm of its specular term
Y_i = att_i spot_i |S_i|, so they move the colour by at most
sum_i [(a + b |t_spot,i|) X_i + (a + b |t_spec,i|) Y_i] (clamping, §2.14.6, does not increase
it).  Since x^y |y log2 x| <= 1 / (e ln 2) < 0.531 for x^y <= 1 (|n| <= 1), that is at most

    P = (a + 0.531 b) W,  W = |e_cm| + |a_cm a_cs| + sum_i att_i (|a_cm a_cli| + |(n . VP_i) d_cm d_cli|
                                                                   + 2 |s_cm s_cli|),

per channel: the fast tier's colour lies in [lo - P, hi + P], on either side of a discontinuity
too (W does not depend on the side).  For up to 8 lights with light and material colours in
[0, 1] and att_i <= 1, W <= 34 and P <= 8.4e-4 (0.214 LSB of RGBA8); with the generic width of
[lo, hi] (at most 2^-13, 0.031 LSB, ``tests/test_bounds.py``) the fast tier is within 0.245 LSB of
the exact colour: its stated 0.25 LSB (``tiers.TIERS["fast"]``), half the 0.5 LSB every tier is
held to (``tests/test_tiers.py``; a quintic P, b = 2^-17.25, would state 0.1 LSB for one more
multiply-add a power; a quadratic Q alone would take 0.87 LSB).  It need not lie inside [lo, hi] itself.  ``tests/test_tiers.py``
checks both powers against mpmath, and every colour of each tier against float64 and these bounds.

numba is optional (the extra ``glfixed[fast]``): ``import glfixed_ref`` needs numpy alone: this module is imported on
the first evaluation by this engine (``tiers.engine``), and without numba the tiers run on numpy.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from .evaluate import MaterialArrays, _uniform
from .parallel import each, parts
from .plan import LightProgram, LightUniforms, Plan

# Columns of the kernel's per-light uniforms (float32) and flags (uint8).
_POSITION, _SPOT_DIRECTION, _SPOT_EXPONENT, _COS_CUTOFF, _ATTENUATION = 0, 3, 6, 7, 8
_AMBIENT, _DIFFUSE, _SPECULAR = 11, 14, 17
_UNIFORM_COLUMNS = 20
_FLAG_POSITIONAL, _FLAG_SPOT, _FLAG_ATTENUATED, _FLAG_AMBIENT, _FLAG_DIFFUSE, _FLAG_SPECULAR = range(6)
#: Vertices a thread evaluates together: each of a light's steps is one vectorised loop over
#: them, and the block's scratch rows (21 KiB; 38 KiB with a material per vertex) stay in the
#: L1 or L2 cache.
BLOCK = 256
#: The fast tier's block: its shorter steps gain from half the scratch rows, in the L1 cache.
FAST_BLOCK = 128
#: The fewest vertices worth a thread of their own (fewer run in the calling thread).
THREAD_MINIMUM = 16384
#: Vertices a kernel call takes (a multiple of BLOCK): their float32 eye points and normals
#: (28 bytes a vertex) are made just before, into two arrays each thread keeps for its calls,
#: and are still in the core's L2 cache when the kernel reads them.
INPUT_ROWS = 8192
#: Vertices whose float32 material copies (68 bytes a vertex) are made at a time, where every
#: vertex has its own material, so that memory stays bounded; one material for all is copied once.
MATERIAL_CHUNK = 65536
#: The fast tier's LLVM fast-math flags: contraction to fused multiply-add, reassociation,
#: reciprocals (estimates), signed zeros and approximate functions; not ``nnan``/``ninf``, under
#: which LLVM could drop the NaN checks that flag undefined inputs.
FAST_MATH = {"contract", "reassoc", "arcp", "nsz", "afn"}


def _jit(fast: bool, cache: bool = False) -> Callable[[Callable[..., Any]], Any]:
    """numba.njit with the fast tier's ``FAST_MATH`` flags (``fast``) or the float32 tier's none,
    no GIL and numpy's error model; ``cache``: numba's disk cache, for the module-level functions
    that close over nothing (a closure over a dispatcher, which differs per process, would miss it)."""
    return numba.njit(fastmath=FAST_MATH if fast else False, nogil=True, cache=cache, error_model="numpy")


_F32 = np.float32
#: 2 / ((2j + 1) ln 2): log2 m = s * sum_j c_j s^(2j), s = (m - 1)/(m + 1).
LOG2_SERIES = np.array([2 / ((2 * j + 1) * math.log(2)) for j in range(5)], dtype=np.float32)
#: (ln 2)^j / j!: 2^f = sum_j c_j f^j.
EXP2_SERIES = np.array([math.log(2) ** j / math.factorial(j) for j in range(8)], dtype=np.float32)
#: The fast tier's polynomials (``fast_power``), constant term first, each the best of its degree
#: for the relative error (Lawson's iteration): log2 m = d P(d), d = m - 1 in
#: [sqrt(1/2) - 1, sqrt(2) - 1], within 2^-14.28; 2^f = 1 + f Q(f), f in [-1/2, 1/2], within 2^-18.4.
FAST_LOG2 = np.array([1.4426462650299072, -0.7205549478530884, 0.4853065609931946, -0.39089295268058777,
                      0.25475218892097473], dtype=np.float32)
FAST_EXP2 = np.array([0.6931241750717163, 0.24024099111557007, 0.055906426161527634, 0.009582853876054287],
                     dtype=np.float32)

_I32 = ir.IntType(32)
#: The bits of sqrt(1/2) in float32: x's bits minus these, shifted by 23, is k of x = m 2^k.
_SQRT_HALF_BITS = 0x3F3504F3


@intrinsic
def _exponent(typingctx: Any, x: Any) -> Any:
    """k of x = m 2^k, m in [sqrt(1/2), sqrt(2)), as float32; x a positive normal float32."""
    if x != types.float32:
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.sitofp(_reduce(builder, args[0])[1], ir.FloatType())
    return types.float32(types.float32), codegen


@intrinsic
def _mantissa(typingctx: Any, x: Any) -> Any:
    """m of x = m 2^k, m in [sqrt(1/2), sqrt(2)); x a positive normal float32."""
    if x != types.float32:
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        bits, k = _reduce(builder, args[0])
        return builder.bitcast(builder.sub(bits, builder.shl(k, ir.Constant(_I32, 23))), ir.FloatType())
    return types.float32(types.float32), codegen


def _reduce(builder: Any, x: Any) -> tuple[Any, Any]:
    """LLVM IR: x's bits and k (int32) of x = m 2^k, m in [sqrt(1/2), sqrt(2))."""
    bits = builder.bitcast(x, _I32)
    return bits, builder.ashr(builder.sub(bits, ir.Constant(_I32, _SQRT_HALF_BITS)), ir.Constant(_I32, 23))


def _prefetcher(write: int) -> Any:
    """An intrinsic prefetch(array, index): LLVM's prefetch of array[index] (a 1-d array) into
    all cache levels, for reading (``write`` 0) or writing (1); it never faults."""
    @intrinsic
    def prefetch(typingctx: Any, array: Any, index: Any) -> Any:
        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            data = context.make_array(signature.args[0])(context, builder, args[0]).data
            address = builder.bitcast(builder.gep(data, [args[1]]), ir.IntType(8).as_pointer())
            function = cgutils.get_or_insert_function(
                builder.module, ir.FunctionType(ir.VoidType(), [address.type, _I32, _I32, _I32]), "llvm.prefetch.p0")
            builder.call(function, [address, ir.Constant(_I32, write), ir.Constant(_I32, 3), ir.Constant(_I32, 1)])
            return context.get_dummy_value()
        return types.void(array, index), codegen
    return prefetch


_prefetch_read, _prefetch_write = _prefetcher(0), _prefetcher(1)


@intrinsic
def _times_exp2(typingctx: Any, p: Any, r: Any) -> Any:
    """p 2^r by adding r to p's exponent bits: a normal float32 p, an integer-valued float32 r,
    and p 2^r a normal number."""
    if p != types.float32 or r != types.float32:
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        shifted = builder.shl(builder.fptosi(args[1], _I32), ir.Constant(_I32, 23))
        return builder.bitcast(builder.add(builder.bitcast(args[0], _I32), shifted), ir.FloatType())
    return types.float32(types.float32, types.float32), codegen


@intrinsic
def _exp2_integer(typingctx: Any, r: Any) -> Any:
    """2^r for an integer-valued float32 r in [-126, 127], from its exponent bits."""
    if r != types.float32:
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        biased = builder.add(builder.fptosi(args[0], _I32), ir.Constant(_I32, 127))
        return builder.bitcast(builder.shl(biased, ir.Constant(_I32, 23)), ir.FloatType())
    return types.float32(types.float32), codegen


@numba.njit(inline="always", error_model="numpy")
def _series(coefficients: Any, terms: int, x: Any) -> Any:
    """sum_j coefficients[j] x^j over the first ``terms`` coefficients (Horner)."""
    total = coefficients[terms - 1]
    for j in range(terms - 2, -1, -1):
        total = total * x + coefficients[j]
    return total


_SMALLEST_NORMAL, _SUBNORMAL_SCALE = _F32(2.0**-126), _F32(2.0**24)
#: t = y log2 x is clamped to [_T_MIN, _T_MAX] (the fast tier: _T_FAST_MAX) so that 2^t is a
#: normal number or inf, and a result below 2^_T_MIN (near the bottom of the normal range) is
#: flushed to 0: no lane computes a subnormal, which x86 does in microcode, some 100 times slower.
_T_MIN, _T_MAX, _T_FAST_MAX = _F32(-125.0), _F32(130.0), _F32(127.0)
_INFINITY = _F32(np.inf)
#: The largest finite float32: |x| <= it is False for NaN and infinities.
_LARGEST = _F32(np.finfo(np.float32).max)


@numba.njit(inline="always", error_model="numpy")
def power(x: Any, y: Any) -> Any:
    """The float32 tier's x^y = 2^(y log2 x) in float32 with LOG2_SERIES and EXP2_SERIES (the
    module docstring gives the method and its error).  x >= 0 or NaN, y >= 0."""
    zero, one, half = _F32(0.0), _F32(1.0), _F32(0.5)
    subnormal = x < _SMALLEST_NORMAL
    scaled = x * _SUBNORMAL_SCALE if subnormal else x
    m = _mantissa(scaled)  # type: ignore[call-arg,var-annotated]  # numba's @intrinsic passes typingctx itself
    k = _exponent(scaled) - (_F32(24.0) if subnormal else zero)
    s = (m - one) / (m + one)
    log2_x = k + s * _series(LOG2_SERIES, len(LOG2_SERIES), s * s)
    t = y * log2_x
    below_normal = t < _T_MIN
    t = _T_MIN if t < _T_MIN else (_T_MAX if t > _T_MAX else t)
    r = np.rint(t)
    r_half = np.floor(r * half)
    result = _series(EXP2_SERIES, len(EXP2_SERIES), t - r) * _exp2_integer(r_half) * _exp2_integer(r - r_half)
    if y == zero:
        return one
    if below_normal or x == zero:
        return zero
    if not x < _INFINITY:
        return x    # NaN or +inf
    return result


@numba.njit(inline="always", error_model="numpy")
def fast_power(x: Any, y: Any) -> Any:
    """The fast tier's x^y = 2^(y log2 x) in float32 with FAST_LOG2 and FAST_EXP2 (the module
    docstring gives the method and its error).  x >= 0, y >= 0: a subnormal x counts as 0, a
    power above 2^127 is 2^127, a NaN or infinite x gives a number."""
    zero, one = _F32(0.0), _F32(1.0)
    d = _mantissa(x) - one  # type: ignore[call-arg]  # numba's @intrinsic passes typingctx itself
    # log2 x from x's bits is finite for every x, so y = 0 gives t = 0 and 2^0 = 1 exactly: no
    # branch on y (a subnormal x counts as 0 only where y > 0).
    t = y * (_exponent(x) + d * _series(FAST_LOG2, len(FAST_LOG2), d))
    tiny = (t < _T_MIN) | ((x < _SMALLEST_NORMAL) & (y > zero))
    t = _T_FAST_MAX if t > _T_FAST_MAX else t
    r = np.rint(t)
    f = t - r
    result = _times_exp2(one + f * _series(FAST_EXP2, len(FAST_EXP2), f), r)
    return zero if tiny else result


@numba.njit(inline="always", error_model="numpy")
def _tier_power(fast: bool, x: Any, y: Any) -> Any:
    """x^y as the fast tier (``fast_power``, ``fast`` True) or the float32 tier (``power``)
    computes it; ``fast`` is a constant where this is inlined, and LLVM drops the other."""
    return fast_power(x, y) if fast else power(x, y)


@numba.njit(inline="always", error_model="numpy")
def _elementwise_powers(fast: bool, x: Any, y: Any) -> Any:
    """(N,) _tier_power(fast, x[j], y[j]) for x, y (N,) float32."""
    out = np.empty_like(x)
    for j in range(x.shape[0]):
        out[j] = _tier_power(fast, x[j], y[j])
    return out


@_jit(fast=False, cache=True)
def _float32_powers(x: Any, y: Any) -> Any:
    return _elementwise_powers(False, x, y)


@_jit(fast=True, cache=True)
def _fast_powers(x: Any, y: Any) -> Any:
    return _elementwise_powers(True, x, y)


def powers(fast: bool) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """x^y elementwise as the kernel of the float32 tier (``fast`` False) or of the fast tier
    computes it (``power`` or ``fast_power``, with the kernel's fast-math flags):
    powers(fast)(x, y) -> (N,) for x, y (N,) float32 (for the tests)."""
    return _fast_powers if fast else _float32_powers


def light(plan: Plan, eye: np.ndarray, normal: np.ndarray, material: MaterialArrays,
          primary: np.ndarray, secondary: np.ndarray, fast: bool) -> np.ndarray:
    """Light N vertices with one face's material (§2.14.1) in float32, as the float32 tier
    (``fast`` False) or the fast tier does, on ``parallel.threads()`` threads.

    eye: (N, 4) eye-coordinate positions (homogeneous); normal: (N, 3) eye-coordinate normals;
    material: (N, 4) colours and (N,) shininess (broadcast views of one material cost nothing).
    primary, secondary: (N, 4) float32, filled with the clamped colours (§2.14.6); the secondary
    alpha is 0.  Returns (N,) bool: where a colour was NaN or infinite before clamping.
    """
    count = eye.shape[0]
    nonfinite = np.zeros(count, dtype=np.bool_)
    program = plan.program
    uniform = _uniform_material(material)
    step = max(count, 1) if uniform else MATERIAL_CHUNK
    arguments = (np.asarray(plan.scene_ambient[:3], dtype=np.float32), _flags(program.lights),
                 _uniforms(plan.lights), program.local_viewer, program.separate_specular,
                 program.local_viewer or any(prog.positional for prog in program.lights))
    run = kernel(fast, not uniform)
    for start in range(0, count, step):
        rows = slice(start, start + step)
        colours, shininess = _material(material, rows, uniform)
        each(functools.partial(_light_range, run, eye[rows], normal[rows], colours, shininess, arguments,
                               primary[rows], secondary[rows], nonfinite[rows]),
             _ranges(len(nonfinite[rows])))
    return nonfinite


def _light_range(run: Callable[..., None], eye: np.ndarray, normal: np.ndarray, colours: np.ndarray,
                 shininess: np.ndarray, arguments: tuple[Any, ...], primary: np.ndarray, secondary: np.ndarray,
                 nonfinite: np.ndarray, begin: int, end: int) -> None:
    """``light``'s vertices [begin, end) of one material chunk (colours (M, 4, 4), shininess
    (M,): M = 1 for one material for all), INPUT_ROWS at a time: their float32 inputs into two
    small arrays (in the caches when the kernel reads them, the same memory for every call),
    then the kernel ``run`` on them, into the rows of primary, secondary and nonfinite."""
    points, normals = np.empty((INPUT_ROWS, 4), np.float32), np.empty((INPUT_ROWS, 3), np.float32)
    for first in range(begin, end, INPUT_ROWS):
        part = slice(first, min(end, first + INPUT_ROWS))
        size = part.stop - first
        material = (colours, shininess) if len(shininess) == 1 else (colours[part], shininess[part])
        run(_flat(_eye32(eye[part], points[:size])), _flat(_normals32(normal[part], normals[:size])),
            _flat(material[0]), material[1], *arguments, _flat(primary[part]), _flat(secondary[part]),
            nonfinite[part], 0, size)


def _eye32(eye: np.ndarray, into: np.ndarray | None = None) -> np.ndarray:
    """(C, 4) float32 eye coordinates whose (x, y, z)/w in float32 is the float32 tier's V
    (``evaluate._points`` in float64, rounded): float32 ``eye`` as it is (its float32 quotient
    is the rounded float64 one), other types divided here in float64, with w = 1 (``_eye_points``),
    into ``into`` (C, 4) float32 where given."""
    if eye.dtype == np.float32:
        return np.ascontiguousarray(eye)
    points = np.empty((len(eye), 4), np.float32) if into is None else into
    _eye_points(np.asarray(eye, dtype=np.float64), points)
    return points


def _normals32(normal: np.ndarray, into: np.ndarray) -> np.ndarray:
    """(C, 3) float32 normals, each rounded once: float32 ``normal`` as it is, others into
    ``into`` (C, 3) float32."""
    if normal.dtype == np.float32:
        return np.ascontiguousarray(normal)
    into[...] = normal
    return into


@_jit(fast=False, cache=True)
def _eye_points(eye: Any, points: Any) -> None:
    """``_eye32`` of float64 eye (C, 4) into points (C, 4) float32: each of x, y, z divided by w
    in float64, rounded once, and w = 1."""
    for k in range(eye.shape[0]):
        w = eye[k, 3]
        points[k, 0], points[k, 1], points[k, 2], points[k, 3] = eye[k, 0] / w, eye[k, 1] / w, eye[k, 2] / w, 1


def _ranges(count: int) -> list[tuple[int, int]]:
    """[begin, end) of each thread's vertices: whole blocks, THREAD_MINIMUM vertices or more
    each (one range for few vertices; ``parallel.parts``)."""
    cut = parts(count, THREAD_MINIMUM)
    blocks = -(-count // BLOCK)
    cuts = [min(count, blocks * part // cut * BLOCK) for part in range(cut + 1)]
    return [(cuts[part], cuts[part + 1]) for part in range(cut)]


def _flat(a: np.ndarray) -> np.ndarray:
    """A C-contiguous array as a flat view (the kernel writes into it)."""
    if not a.flags.c_contiguous:
        raise ValueError("compiled._flat: expected a C-contiguous array (numpy.ascontiguousarray)")
    return a.reshape(-1)


def _uniform_material(material: MaterialArrays) -> bool:
    """Whether every vertex has the same material."""
    return all(_uniform(np.asarray(a)) for a in (material.ambient, material.diffuse, material.specular,
                                                 material.emission, material.shininess))


def _material(material: MaterialArrays, rows: slice, uniform: bool) -> tuple[np.ndarray, np.ndarray]:
    """(M, 4, 4) float32 ambient, diffuse, specular, emission and (M,) float32 shininess of the
    vertices ``rows``: M = 1 when the material is ``uniform``."""
    rows = slice(0, 1) if uniform else rows
    fields = (material.ambient, material.diffuse, material.specular, material.emission)
    colours = np.stack([np.asarray(a)[rows] for a in fields], axis=1).astype(np.float32)
    return colours, np.ascontiguousarray(np.asarray(material.shininess)[rows], dtype=np.float32)


def _flags(lights: tuple[LightProgram, ...]) -> np.ndarray:
    """(L, 6) uint8: each light's Program flags, in the _FLAG_* columns."""
    return np.array([[p.positional, p.spot, p.attenuated, p.ambient, p.diffuse, p.specular]
                     for p in lights], dtype=np.uint8).reshape(len(lights), 6)


def _uniforms(lights: tuple[LightUniforms, ...]) -> np.ndarray:
    """(L, 20) float32: each light's numbers, in the columns _POSITION ... _SPECULAR (RGB)."""
    return np.array([[*u.position, *u.spot_direction, u.spot_exponent, u.cos_cutoff,
                      *u.attenuation, *u.ambient[:3], *u.diffuse[:3], *u.specular[:3]]
                     for u in lights], dtype=np.float32).reshape(len(lights), _UNIFORM_COLUMNS)


def kernel(fast: bool, per_vertex: bool) -> Callable[..., None]:
    """The numba kernel of the float32 tier (``fast`` False) or of the fast tier, for a material
    per vertex or one for all (compiled on its first call, then cached on disk; it releases the
    GIL): the vertices [begin, end) in blocks of BLOCK (FAST_BLOCK), in each a loop over the lights.

    kernel(eye (4N,), normal (3N,), colours (16M,), shininess (M,), scene_ambient (3,), flags
    (L, 6), uniforms (L, 20), local_viewer, separate_specular, needs_v, primary (4N,), secondary
    (4N,), nonfinite (N,), begin, end) fills the rows [begin, end) of primary, secondary and
    nonfinite; M = N with ``per_vertex``, else 1.  Every array is float32 (nonfinite bool, flags
    uint8); the (N, k) ones come flat (C order), so that every access has a constant stride that
    LLVM can vectorise.
    """
    return _KERNELS[fast, per_vertex]


def _light_blocks(fast: bool, per_vertex: bool, arguments: Any) -> None:
    """The kernel of ``kernel(fast, per_vertex)``, its arguments as one tuple; compiled as
    _FLOAT32_BLOCKS and _FAST_BLOCKS, with each tier's flags, and called by the kernels with
    constant ``fast`` and ``per_vertex``, which numba types as literals: each is a constant in
    that compilation, and LLVM keeps only its branches."""
    (eye, normal, colours, shininess, scene_ambient, flags, uniforms, local_viewer, separate, needs_v,
     primary, secondary, nonfinite, begin, end) = arguments
    block = FAST_BLOCK if fast else BLOCK
    zero, one, two = _F32(0.0), _F32(1.0), _F32(2.0)

    def dot3(a0: Any, a1: Any, a2: Any, b0: Any, b1: Any, b2: Any) -> Any:
        # The order of evaluate._dot3: (x + z) + y.
        return (a0 * b0 + a2 * b2) + a1 * b1

    def positive(x: Any) -> Any:
        # numpy.maximum(x, 0): NaN stays NaN.
        return zero if x < zero else x

    def clamp(c: Any) -> Any:
        # §2.14.6, after NaN -> 0 (numpy.nan_to_num, numpy.clip).
        return zero if not c > zero else (one if c > one else c)

    def finite(c: Any) -> Any:
        return abs(c) <= _LARGEST

    def spot(vp0: Any, vp1: Any, vp2: Any, s0: Any, s1: Any, s2: Any, exponent: Any, cos_cutoff: Any) -> Any:
        # spot_i (evaluate._spot): (P_pli V . s_dli)^s_rli inside the cone, 0 outside.
        x = -dot3(vp0, vp1, vp2, s0, s1, s2)
        return _tier_power(fast, positive(x), exponent) if x >= cos_cutoff else zero

    def unit(d: Any, length: Any) -> Any:
        # Tier.unit: d / length, or d * (1 / length) in the fast tier.
        return d * (one / length) if fast else d / length

    # The material: field (ambient, diffuse, specular, emission), channel, vertex of the block.
    mat = np.zeros((4, 4, block if per_vertex else 1), dtype=np.float32)
    shine = np.zeros(block if per_vertex else 1, dtype=np.float32)
    if not per_vertex:
        for f in range(4):
            for c in range(4):
                mat[f, c, 0] = colours[4 * f + c]
        shine[0] = shininess[0]
    # One material for all: its numbers, read once.
    ambient0, ambient1, ambient2 = mat[0, 0, 0], mat[0, 1, 0], mat[0, 2, 0]
    diffuse0, diffuse1, diffuse2, alpha0 = mat[1, 0, 0], mat[1, 1, 0], mat[1, 2, 0], mat[1, 3, 0]
    specular0, specular1, specular2 = mat[2, 0, 0], mat[2, 1, 0], mat[2, 2, 0]
    emission0, emission1, emission2 = mat[3, 0, 0], mat[3, 1, 0], mat[3, 2, 0]
    shine0 = shine[0]

    def ambient(c: int, j: int) -> Any:
        return mat[0, c, j] if per_vertex else (ambient0, ambient1, ambient2)[c]

    def diffuse(c: int, j: int) -> Any:
        return mat[1, c, j] if per_vertex else (diffuse0, diffuse1, diffuse2, alpha0)[c]

    def specular(c: int, j: int) -> Any:
        return mat[2, c, j] if per_vertex else (specular0, specular1, specular2)[c]

    def emission(c: int, j: int) -> Any:
        return mat[3, c, j] if per_vertex else (emission0, emission1, emission2)[c]

    def shininess_of(j: int) -> Any:
        return shine[j] if per_vertex else shine0

    # The block's rows: n, v, unit(-v), VP, att * spot, n . VP, the primary and
    # secondary sums.
    n = np.zeros((3, block), dtype=np.float32)
    v = np.zeros((3, block), dtype=np.float32)
    eye_dir = np.zeros((3, block), dtype=np.float32)
    vp = np.zeros((3, block), dtype=np.float32)
    factor = np.zeros(block, dtype=np.float32)
    n_dot_vp = np.zeros(block, dtype=np.float32)
    prim = np.zeros((3, block), dtype=np.float32)
    sec = np.zeros((3, block), dtype=np.float32)
    target = sec if separate else prim

    def add_specular(j: int, n_dot_h: Any, l0: Any, l1: Any, l2: Any) -> None:
        # att_i spot_i f_i (n . unit(h_i))^s_rm s_cm * s_cli, f_i = 0 where n . VP <= 0 (§2.14.1).
        value = _tier_power(fast, positive(n_dot_h), shininess_of(j))
        f, lit = factor[j], (value if n_dot_vp[j] > zero else zero)
        if fast:
            f, lit = f * lit, one    # one product for the three channels
        target[0, j] += f * (lit * (specular(0, j) * l0))
        target[1, j] += f * (lit * (specular(1, j) * l1))
        target[2, j] += f * (lit * (specular(2, j) * l2))

    for start in range(begin, end, block):
        size = min(block, end - start)
        # The block's slices, indexed from 0 (so that LLVM sees every index >= 0 and
        # vectorises).  Copies run over the block's vertices, arithmetic over all block lanes
        # (past the last vertex, those of a previous block, or zeros): every vertex is computed
        # in the vector loop, so that its colour does not depend on where the block ends.
        normal_in, eye_in = normal[3 * start:3 * (start + size)], eye[4 * start:4 * (start + size)]
        primary_out, secondary_out = primary[4 * start:4 * (start + size)], secondary[4 * start:4 * (start + size)]
        nonfinite_out = nonfinite[start:start + size]
        for j in range(size):
            n[0, j], n[1, j], n[2, j] = normal_in[3 * j], normal_in[3 * j + 1], normal_in[3 * j + 2]
        if needs_v:
            # (x, y, z) / w in float32: the float64 quotient rounded, as evaluate._points (the
            # fast tier: times 1 / w), read and divided in one pass.
            for j in range(size):
                w_j = eye_in[4 * j + 3]
                v[0, j], v[1, j], v[2, j] = unit(eye_in[4 * j], w_j), unit(eye_in[4 * j + 1], w_j), unit(eye_in[4 * j + 2], w_j)
        if local_viewer:
            for j in range(block):
                e_length = np.sqrt(dot3(-v[0, j], -v[1, j], -v[2, j], -v[0, j], -v[1, j], -v[2, j]))
                eye_dir[0, j], eye_dir[1, j], eye_dir[2, j] = unit(-v[0, j], e_length), unit(-v[1, j], e_length), unit(-v[2, j], e_length)
        if per_vertex:
            colours_in, shininess_in = colours[16 * start:16 * (start + size)], shininess[start:start + size]
            for j in range(size):
                for f in range(4):
                    for c in range(4):
                        mat[f, c, j] = colours_in[16 * j + 4 * f + c]
                shine[j] = shininess_in[j]
        # The sums, in float32, in the order of evaluate._light_chunk.
        a0, a1, a2 = scene_ambient[0], scene_ambient[1], scene_ambient[2]
        for j in range(block):
            prim[0, j] = emission(0, j) + ambient(0, j) * a0
            prim[1, j] = emission(1, j) + ambient(1, j) * a1
            prim[2, j] = emission(2, j) + ambient(2, j) * a2
            sec[0, j], sec[1, j], sec[2, j] = zero, zero, zero
        ahead = max(0, min(block, end - start - block))    # the next block's vertices
        for k in range(flags.shape[0]):
            # The k-th of L parts of the next block's rows, fetched into the caches while
            # this block computes (its memory would otherwise wait on each block's copies).
            first = start + block + ahead * k // flags.shape[0]
            last = start + block + ahead * (k + 1) // flags.shape[0]
            for i in range(4 * first, 4 * last, 16):
                _prefetch_read(eye, i)
                _prefetch_write(primary, i)
                _prefetch_write(secondary, i)
            for i in range(3 * first, 3 * last, 16):
                _prefetch_read(normal, i)
            for i in range(16 * first if per_vertex else 0, 16 * last if per_vertex else 0, 16):
                _prefetch_read(colours, i)
            positional, spot_on, attenuated = flags[k, _FLAG_POSITIONAL], flags[k, _FLAG_SPOT], flags[k, _FLAG_ATTENUATED]
            ambient_on, diffuse_on, specular_on = flags[k, _FLAG_AMBIENT], flags[k, _FLAG_DIFFUSE], flags[k, _FLAG_SPECULAR]
            p0, p1, p2 = uniforms[k, _POSITION], uniforms[k, _POSITION + 1], uniforms[k, _POSITION + 2]
            # VP_i, ||VP_i||, att_i * spot_i (evaluate._to_light, evaluate.attenuation_factor,
            # evaluate._spot) and n . VP_i; a directional light's VP is its direction, and its
            # spot factor one number.
            k0, k1, k2 = uniforms[k, _ATTENUATION], uniforms[k, _ATTENUATION + 1], uniforms[k, _ATTENUATION + 2]
            s0, s1, s2 = uniforms[k, _SPOT_DIRECTION], uniforms[k, _SPOT_DIRECTION + 1], uniforms[k, _SPOT_DIRECTION + 2]
            exponent, cos_cutoff = uniforms[k, _SPOT_EXPONENT], uniforms[k, _COS_CUTOFF]
            if positional:
                for j in range(block):
                    d0, d1, d2 = p0 - v[0, j], p1 - v[1, j], p2 - v[2, j]
                    squared = dot3(d0, d1, d2, d0, d1, d2)
                    if fast:
                        # One reciprocal square root for VP and ||VP||.
                        inverse = one / np.sqrt(squared)
                        distance = squared * inverse
                        u0, u1, u2 = d0 * inverse, d1 * inverse, d2 * inverse
                    else:
                        distance = np.sqrt(squared)
                        u0, u1, u2 = d0 / distance, d1 / distance, d2 / distance
                    vp[0, j], vp[1, j], vp[2, j] = u0, u1, u2
                    # The fast tier's ||VP||^2 is the squared length it already has.
                    quadratic = k2 * squared if fast else k2 * distance * distance
                    factor[j] = one / (k0 + k1 * distance + quadratic) if attenuated else one
                    n_dot_vp[j] = dot3(n[0, j], n[1, j], n[2, j], u0, u1, u2)
                if spot_on:
                    for j in range(block):
                        factor[j] = factor[j] * spot(vp[0, j], vp[1, j], vp[2, j], s0, s1, s2, exponent, cos_cutoff)
            else:
                constant = spot(p0, p1, p2, s0, s1, s2, exponent, cos_cutoff) if spot_on else one
                for j in range(block):
                    vp[0, j], vp[1, j], vp[2, j] = p0, p1, p2
                    factor[j] = constant
                    n_dot_vp[j] = dot3(n[0, j], n[1, j], n[2, j], p0, p1, p2)
            if ambient_on or diffuse_on:
                # att_i spot_i (a_cm * a_cli + max(n . VP, 0) d_cm * d_cli), less what the Program skips.
                la0, la1, la2 = uniforms[k, _AMBIENT], uniforms[k, _AMBIENT + 1], uniforms[k, _AMBIENT + 2]
                ld0, ld1, ld2 = uniforms[k, _DIFFUSE], uniforms[k, _DIFFUSE + 1], uniforms[k, _DIFFUSE + 2]
                for j in range(block):
                    f, lit = factor[j], positive(n_dot_vp[j])
                    if fast:    # both terms: the one the Program skips has a black light colour
                        t0 = ambient(0, j) * la0 + lit * (diffuse(0, j) * ld0)
                        t1 = ambient(1, j) * la1 + lit * (diffuse(1, j) * ld1)
                        t2 = ambient(2, j) * la2 + lit * (diffuse(2, j) * ld2)
                    elif not diffuse_on:
                        t0, t1, t2 = ambient(0, j) * la0, ambient(1, j) * la1, ambient(2, j) * la2
                    elif not ambient_on:
                        t0, t1, t2 = lit * (diffuse(0, j) * ld0), lit * (diffuse(1, j) * ld1), lit * (diffuse(2, j) * ld2)
                    else:
                        t0 = ambient(0, j) * la0 + lit * (diffuse(0, j) * ld0)
                        t1 = ambient(1, j) * la1 + lit * (diffuse(1, j) * ld1)
                        t2 = ambient(2, j) * la2 + lit * (diffuse(2, j) * ld2)
                    prim[0, j] += f * t0
                    prim[1, j] += f * t1
                    prim[2, j] += f * t2
            if specular_on:
                # max(n . unit(h_i), 0) as evaluate._n_dot_half, h_i = VP_i + unit(-V) (local
                # viewer) or VP_i + (0, 0, 1); the fast tier's identities for a unit VP.
                l0, l1, l2 = uniforms[k, _SPECULAR], uniforms[k, _SPECULAR + 1], uniforms[k, _SPECULAR + 2]
                if local_viewer:
                    for j in range(block):
                        h0, h1, h2 = vp[0, j] + eye_dir[0, j], vp[1, j] + eye_dir[1, j], vp[2, j] + eye_dir[2, j]
                        h_length = np.sqrt(dot3(h0, h1, h2, h0, h1, h2))
                        add_specular(j, dot3(n[0, j], n[1, j], n[2, j], unit(h0, h_length), unit(h1, h_length),
                                             unit(h2, h_length)), l0, l1, l2)
                elif positional and fast:
                    for j in range(block):
                        add_specular(j, (n_dot_vp[j] + n[2, j]) / np.sqrt(two + two * vp[2, j]), l0, l1, l2)
                elif positional:
                    for j in range(block):
                        h0, h1, h2 = vp[0, j], vp[1, j], vp[2, j] + one
                        h_length = np.sqrt(dot3(h0, h1, h2, h0, h1, h2))
                        add_specular(j, dot3(n[0, j], n[1, j], n[2, j], unit(h0, h_length), unit(h1, h_length),
                                             unit(h2, h_length)), l0, l1, l2)
                else:
                    # A directional light's unit(h) is one vector for every vertex.
                    h0, h1, h2 = p0, p1, p2 + one
                    h_length = np.sqrt(dot3(h0, h1, h2, h0, h1, h2))
                    hx, hy, hz = unit(h0, h_length), unit(h1, h_length), unit(h2, h_length)
                    for j in range(block):
                        add_specular(j, dot3(n[0, j], n[1, j], n[2, j], hx, hy, hz), l0, l1, l2)
        for j in range(size):
            alpha = diffuse(3, j)
            nonfinite_out[j] = not (finite(alpha) & finite(prim[0, j]) & finite(prim[1, j]) & finite(prim[2, j])
                                        & finite(sec[0, j]) & finite(sec[1, j]) & finite(sec[2, j]))
            primary_out[4 * j], primary_out[4 * j + 1] = clamp(prim[0, j]), clamp(prim[1, j])
            primary_out[4 * j + 2], primary_out[4 * j + 3] = clamp(prim[2, j]), clamp(alpha)
            secondary_out[4 * j], secondary_out[4 * j + 1] = clamp(sec[0, j]), clamp(sec[1, j])
            secondary_out[4 * j + 2], secondary_out[4 * j + 3] = clamp(sec[2, j]), zero




_FLOAT32_BLOCKS, _FAST_BLOCKS = _jit(fast=False)(_light_blocks), _jit(fast=True)(_light_blocks)


@_jit(fast=False, cache=True)
def _float32_one_material(*arguments: Any) -> None:
    _FLOAT32_BLOCKS(False, False, arguments)


@_jit(fast=False, cache=True)
def _float32_per_vertex(*arguments: Any) -> None:
    _FLOAT32_BLOCKS(False, True, arguments)


@_jit(fast=True, cache=True)
def _fast_one_material(*arguments: Any) -> None:
    _FAST_BLOCKS(True, False, arguments)


@_jit(fast=True, cache=True)
def _fast_per_vertex(*arguments: Any) -> None:
    _FAST_BLOCKS(True, True, arguments)


#: kernel(fast, per_vertex).
_KERNELS = {(False, False): _float32_one_material, (False, True): _float32_per_vertex,
            (True, False): _fast_one_material, (True, True): _fast_per_vertex}
