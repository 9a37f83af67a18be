"""The numba engine of the lighting bounds: ``evaluate._bound_chunk`` (``_Bounds``) as one loop
over a chunk's vertices instead of array passes over it.

The arithmetic is ``evaluate.py``'s, operation for operation and in the same order, in IEEE
double precision without contraction or reassociation (``fastmath`` off): a dot product of
3-vectors is summed (x + z) + y, as numpy's einsum sums a contiguous one; ``np.minimum``,
``np.maximum``, ``np.clip`` and ``np.nan_to_num`` keep numpy's NaN rules; ``np.power``,
``np.log2`` and ``np.sqrt`` are the C library's, as numpy's are.  A light's test of a black
specular term that may still be undefined (``evaluate._black_specular_undefined``) is one answer
for the whole chunk, as there.  So every bound and reason is bitwise the numpy path's
(``tests/test_bounds.py`` compares the two).

No array view is made per vertex (a slice, a tuple of arrays iterated, an array passed to a
helper that is not inlined): each takes a reference count, an atomic operation, and they took
two fifths of the kernel's time; the helpers take and return scalars.

Imported only where numba imports (``tiers.numba_imports``).  Module-level and cached on disk
(``cache=True``), closing over nothing.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

from .evaluate import (
    CONDITION_WIDTH,
    FLUSH_TINY,
    OP_EPS,
    POW_EPS_ABS,
    POW_EPS_EXP,
    POW_EPS_LOG,
    REASON_CONDITION,
    REASON_CUTOFF,
    REASON_SPECULAR_SWITCH,
    REASON_UNDEFINED,
    REASON_ZERO_POW,
)
from .kernel_math import clamp, maximum, minimum

#: Columns of a light's flags.
POSITIONAL, SPOT, ATTENUATED, SPECULAR, NO_DIRECTION = range(5)
_LARGEST = np.finfo(np.float64).max


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _finite_or(value: float, nan: float) -> float:
    """np.nan_to_num: NaN as ``nan``, infinities as the largest finite float of their sign."""
    if value != value:
        return nan
    if value == np.inf:
        return _LARGEST
    if value == -np.inf:
        return -_LARGEST
    return value


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _power_interval(lo: float, hi: float, y: float) -> tuple[float, float]:
    """``evaluate.power_interval`` of one value."""
    if y == 0:
        plo, phi = (0.0 if lo <= 0 else 1.0), 1.0
    else:
        plo, phi = np.power(lo, y), np.power(hi, y)
    log_mag = abs(y * np.log2(maximum(hi, 1e-300)))
    rel = POW_EPS_EXP + POW_EPS_LOG * minimum(log_mag, 1e6) + POW_EPS_ABS * abs(y)
    return plo * (1 - rel), phi * (1 + rel)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _power_over(x: float, y: float, limit: float) -> bool:
    """np.power(x, y) > limit for a limit of e^21 or more, without the power where x, y >= 0 and
    y (x - 1) < 20: then x^y = e^(y ln x) <= e^(y (x - 1)) < e^20, far below the limit (libm's
    power, within an ulp or so, too).  NaN, infinite or negative x or y take the power."""
    return not (x >= 0 and y >= 0 and y * (x - 1.0) < 20.0) and np.power(x, y) > limit


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _unit_error(error: float, length: float) -> float:
    """``evaluate.unit_error`` of one value."""
    r = error / length
    return r / np.sqrt(maximum(1 - r * r, 0.0)) if r < 1 else np.inf


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _norm3(x: float, y: float, z: float) -> float:
    return np.sqrt((x * x + z * z) + y * y)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _direction(positional: bool, position: Any, k: int, v3: Any, i: int) -> tuple[float, float, float, float]:
    """VP and the distance of vertex i to light k's ``position`` (L, 3) (``vp_and_distance``)."""
    if not positional:
        return position[k, 0], position[k, 1], position[k, 2], 1.0
    dx, dy, dz = position[k, 0] - v3[i, 0], position[k, 1] - v3[i, 1], position[k, 2] - v3[i, 2]
    distance = _norm3(dx, dy, dz)
    return dx / distance, dy / distance, dz / distance, distance


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _half_vector(vp0: float, vp1: float, vp2: float, v3: Any, i: int, local_viewer: bool) -> tuple[float, float, float]:
    """h = VP + unit(-V) of vertex i with a local viewer, VP + (0, 0, 1) without (``half_vector``)."""
    if local_viewer:
        length = _norm3(-v3[i, 0], -v3[i, 1], -v3[i, 2])
        return vp0 + -v3[i, 0] / length, vp1 + -v3[i, 1] / length, vp2 + -v3[i, 2] / length
    return vp0 + 0.0, vp1 + 0.0, vp2 + 1.0


@numba.njit(cache=True, nogil=True, error_model="numpy")
def bound_chunk(v3: Any, normal: Any, eye: Any, nonfinite: Any, ambient: Any, diffuse: Any, specular: Any,
                emission: Any, shininess: Any, scene_ambient: Any, flags: Any, position: Any, position_norm: Any,
                spot_direction: Any, spot_exponent: Any, cos_cutoff: Any, attenuation: Any, light_ambient: Any,
                light_diffuse: Any, light_specular: Any, local_viewer: bool, separate: bool, reasons: Any,
                primary_lo: Any, primary_hi: Any, secondary_lo: Any, secondary_hi: Any) -> None:
    """``evaluate._bound_chunk`` of C vertices: v3, normal (C, 3), eye (C, 4), nonfinite (C,)
    float64/bool; the material ambient ... emission (C, 4), shininess (C,); scene_ambient (4,);
    L lights: flags (L, 5) bool (POSITIONAL ... NO_DIRECTION), position (L, 3), position_norm
    (L,) its np.linalg.norm, spot_direction (L, 3), spot_exponent, cos_cutoff (L,),
    attenuation (L, 3), light_ambient, light_diffuse, light_specular (L, 4).  Adds to reasons
    (C,) uint8 and fills the four clamped bounds (C, 4)."""
    count, lights = v3.shape[0], flags.shape[0]
    black = np.zeros(lights, np.bool_)        # per chunk, as _black_specular_undefined answers
    for k in range(lights):
        if flags[k, SPECULAR]:
            continue
        for i in range(count):
            n_len = _norm3(normal[i, 0], normal[i, 1], normal[i, 2])
            vp0, vp1, vp2, distance = _direction(flags[k, POSITIONAL], position, k, v3, i)
            cond = (position_norm[k] + _norm3(v3[i, 0], v3[i, 1], v3[i, 2])) / distance if flags[k, POSITIONAL] else 0.0
            dir_err = OP_EPS * (4 + cond)
            hx, hy, hz = _half_vector(vp0, vp1, vp2, v3, i, local_viewer)
            h_len = _norm3(hx, hy, hz)
            if not (h_len > dir_err + 8 * OP_EPS) or _power_over(n_len * (1 + 2.0**-10), shininess[i], 2.0**32):
                black[k] = True
                break
    plo, phi, slo, shi, magnitude = np.empty(4), np.empty(4), np.empty(4), np.empty(4), np.empty(4)
    piece_lo, piece_hi = np.empty(3), np.empty(3)
    for i in range(count):
        for c in range(4):
            slo[c] = shi[c] = 0.0
            scene = ambient[i, c] * scene_ambient[c]
            plo[c] = phi[c] = emission[i, c] + scene
            magnitude[c] = (abs(emission[i, c]) + abs(scene)) * 2
        undefined = nonfinite[i]
        for c in range(4):
            undefined |= not np.isfinite(eye[i, c])
        for c in range(3):
            undefined |= not np.isfinite(normal[i, c])
        n_len = _norm3(normal[i, 0], normal[i, 1], normal[i, 2])
        v_len = _norm3(v3[i, 0], v3[i, 1], v3[i, 2])
        for k in range(lights):
            positional = flags[k, POSITIONAL]
            vp0, vp1, vp2, distance = _direction(positional, position, k, v3, i)
            light_undefined = False
            if positional:
                cond = (position_norm[k] + v_len) / distance
                light_undefined |= not distance > maximum(4 * OP_EPS * (position_norm[k] + v_len), 2.0**-60)
            else:
                cond = 0.0
            dir_err = OP_EPS * (4 + cond)
            dot_err = n_len * dir_err + 4 * OP_EPS * n_len
            if flags[k, ATTENUATED]:
                k0, k1, k2 = attenuation[k, 0], attenuation[k, 1], attenuation[k, 2]
                att = 1 / (k0 + k1 * distance + k2 * distance * distance)
                denom = k0 + k1 * distance + k2 * (distance * distance)
                light_undefined |= not denom > 0
                sens = (k1 * distance + 2 * k2 * (distance * distance)) / (denom if denom > 0 else 1.0)
                rel = 4 * OP_EPS + sens * OP_EPS * (2 + cond)
                att_lo, att_hi = att * (1 - rel), att * (1 + rel)
                light_undefined |= not att_hi <= 2.0**32
            else:
                att_lo = att_hi = 1.0
            if flags[k, NO_DIRECTION]:
                light_undefined = True
            if flags[k, SPOT]:
                x = maximum(-((vp0 * spot_direction[k, 0] + vp2 * spot_direction[k, 2]) + vp1 * spot_direction[k, 1]),
                            0.0)
                x_err = dir_err + 4 * OP_EPS
                cos_err = 2 * OP_EPS
                inside_sure = x - x_err > cos_cutoff[k] + cos_err
                outside_sure = x + x_err < cos_cutoff[k] - cos_err
                boundary = not inside_sure and not outside_sure
                if boundary:
                    reasons[i] |= REASON_CUTOFF
                if boundary and spot_exponent[k] == 0 and x - x_err <= 0:
                    reasons[i] |= REASON_ZERO_POW
                spot_lo = spot_hi = 0.0
                if not outside_sure:        # outside for sure, the power is not used
                    p_lo, p_hi = _power_interval(maximum(x - x_err, 0.0), x + x_err, spot_exponent[k])
                    spot_lo, spot_hi = (p_lo if inside_sure else 0.0), p_hi
            else:
                spot_lo = spot_hi = 1.0
            ndv = (normal[i, 0] * vp0 + normal[i, 2] * vp2) + normal[i, 1] * vp1
            diff_lo, diff_hi = maximum(ndv - dot_err, 0.0), maximum(ndv + dot_err, 0.0)
            factor_lo, factor_hi = att_lo * spot_lo, att_hi * spot_hi
            # the pieces: (lo, hi, colour, to the secondary sum)
            piece_lo[0], piece_lo[1] = factor_lo, factor_lo * diff_lo
            piece_hi[0], piece_hi[1] = factor_hi, factor_hi * diff_hi
            pieces = 2
            hx, hy, hz = _half_vector(vp0, vp1, vp2, v3, i, local_viewer)
            h_len = _norm3(hx, hy, hz)
            if flags[k, SPECULAR] or black[k]:
                ndh = (normal[i, 0] * (hx / h_len) + normal[i, 2] * (hz / h_len)) + normal[i, 1] * (hy / h_len)
                h_err = n_len * (_unit_error(dir_err + 4 * OP_EPS + OP_EPS * h_len, h_len) + 8 * OP_EPS)
                if flags[k, SPECULAR]:
                    if shininess[i] == 0 and ndh - h_err <= 0 and ndv + dot_err > 0:
                        reasons[i] |= REASON_ZERO_POW
                    if abs(ndv) <= dot_err:
                        reasons[i] |= REASON_SPECULAR_SWITCH
                f_lo = 1.0 if ndv - dot_err > 0 else 0.0
                f_hi = 1.0 if ndv + dot_err > 0 else 0.0
                s_lo = s_hi = 0.0
                if f_hi > 0:                # switched off for sure (f_i = 0), the power is not used
                    light_undefined |= not h_len > dir_err + 8 * OP_EPS
                    if local_viewer:
                        light_undefined |= not v_len > 2.0**-60
                    s_lo, s_hi = _power_interval(maximum(ndh - h_err, 0.0), maximum(ndh + h_err, 0.0), shininess[i])
                    light_undefined |= not s_hi <= 2.0**32
                    s_lo, s_hi = _finite_or(s_lo, 0.0), _finite_or(s_hi, 1.0)
                if flags[k, SPECULAR]:
                    piece_lo[2], piece_hi[2] = factor_lo * f_lo * s_lo, factor_hi * f_hi * s_hi
                    pieces = 3
            for j in range(pieces):
                for c in range(4):
                    if j == 0:
                        color = ambient[i, c] * light_ambient[k, c]
                    elif j == 1:
                        color = diffuse[i, c] * light_diffuse[k, c]
                    else:
                        color = specular[i, c] * light_specular[k, c]
                    a, b = piece_lo[j] * color, piece_hi[j] * color
                    if j == 2 and separate:
                        slo[c] += minimum(a, b)
                        shi[c] += maximum(a, b)
                    else:
                        plo[c] += minimum(a, b)
                        phi[c] += maximum(a, b)
                    magnitude[c] += 2 * maximum(abs(a), abs(b))
            undefined |= light_undefined or not np.isfinite(ndv)
        if undefined:
            reasons[i] |= REASON_UNDEFINED
        wide = False
        for c in range(4):
            err = OP_EPS * magnitude[c] + FLUSH_TINY
            plo[c], phi[c], slo[c], shi[c] = plo[c] - err, phi[c] + err, slo[c] - err, shi[c] + err
            if c < 3:
                wide |= clamp(phi[c]) - clamp(plo[c]) > CONDITION_WIDTH
                wide |= clamp(shi[c]) - clamp(slo[c]) > CONDITION_WIDTH
        if wide and not undefined:
            reasons[i] |= REASON_CONDITION
        plo[3] = phi[3] = diffuse[i, 3]
        slo[3] = shi[3] = 0.0
        _clamped(plo, phi, primary_lo, primary_hi, i, undefined)
        _clamped(slo, shi, secondary_lo, secondary_hi, i, undefined)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _clamped(lo: Any, hi: Any, out_lo: Any, out_hi: Any, i: int, undefined: bool) -> None:
    """Row i of out_lo, out_hi (C, 4): the bounds lo, hi (4,) clamped, or [0, 1] where
    ``undefined`` or either is not finite."""
    bad = undefined
    for c in range(4):
        lo[c], hi[c] = clamp(lo[c]), clamp(hi[c])
        bad |= not (np.isfinite(lo[c]) and np.isfinite(hi[c]))
    for c in range(4):
        out_lo[i, c], out_hi[i, c] = (0.0, 1.0) if bad else (lo[c], hi[c])


def run(plan: Any, eye64: np.ndarray, normal64: np.ndarray, v3: np.ndarray, material: Any, nonfinite: np.ndarray,
        reasons: np.ndarray, out: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]) -> None:
    """``bound_chunk`` of a chunk as ``evaluate._bound_chunk`` takes it (plan: the Plan;
    material: its MaterialArrays, a broadcast view read as it is); adds to reasons (C,) uint8 and
    fills out, the clamped (primary_lo, primary_hi, secondary_lo, secondary_hi), each (C, 4)
    float64 and C-contiguous."""
    program, lights = plan.program, plan.lights
    flags = np.array([[prog.positional, prog.spot, prog.attenuated, prog.specular,
                       (not prog.positional and not np.linalg.norm(uni.position) > 0)
                       or (prog.spot and not np.linalg.norm(uni.spot_direction) > 0)]
                      for prog, uni in zip(program.lights, lights)], np.bool_).reshape(-1, 5)

    def column(name: str, width: int) -> np.ndarray:
        return np.array([np.asarray(getattr(uni, name), np.float64) for uni in lights], np.float64).reshape(-1, width)

    count = len(v3)
    v3, normal64, eye64 = (np.ascontiguousarray(a, np.float64) for a in (v3, normal64, eye64))
    ambient, diffuse, specular, emission = (np.asarray(np.broadcast_to(getattr(material, name), (count, 4)), np.float64)
                                            for name in ("ambient", "diffuse", "specular", "emission"))
    bound_chunk(v3, normal64, eye64, np.ascontiguousarray(nonfinite, np.bool_), ambient, diffuse, specular, emission,
                np.asarray(np.broadcast_to(material.shininess, (count,)), np.float64),
                np.asarray(plan.scene_ambient, np.float64), flags, column("position", 3),
                np.array([np.linalg.norm(uni.position) for uni in lights], np.float64), column("spot_direction", 3),
                column("spot_exponent", 1).reshape(-1), column("cos_cutoff", 1).reshape(-1), column("attenuation", 3),
                column("ambient", 4), column("diffuse", 4), column("specular", 4), program.local_viewer,
                program.separate_specular, reasons, *out)
