"""The lighting equation of §2.14.1, evaluated for many vertices at once, with error bounds.

    c = e_cm + a_cm * a_cs + sum_i att_i * spot_i * (a_cm * a_cli + (n . VP_i) d_cm * d_cli
                                                    + f_i * (n . h_i)^s_rm * s_cm * s_cli)

Every function takes arrays over N vertices.  The best value is computed in the chosen dtype
(float64, the reference, or float32).  The bound [lo, hi] is computed in float64 by interval
arithmetic: each factor (a dot product, the attenuation, the spot factor, a power) gets an
interval that holds every value an implementation computing with relative error ``OP_EPS`` per
operation could produce, and where the spec itself allows several results (0^0, a vertex on the
spot cone, n . VP = 0 switching the specular term) the interval admits all of them.  The
derivation is in docs/BOUNDS.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np

from .parallel import interleaved, threads
from .plan import LightProgram, LightUniforms, Plan
from .tiers import Tier, numba_imports, tier_of
from .tiers import engine as engine_of

#: Relative error of one basic floating-point operation of a conforming implementation: two
#: float32 ulps.  (§2.1.1 asks only for "about 1 part in 10^5"; a bound that wide would make
#: most pixels ambiguous, so the model states float32 arithmetic and says so in its reasons.)
OP_EPS = 2.0**-22
#: Relative error of pow(x, y) = exp2(y * log2(x)) as llvmpipe's polynomials evaluate it: an
#: error of about 2^-21 in log2 scaled by |y|, plus 2^-20 from exp2.
POW_EPS_EXP = 2.0**-20
POW_EPS_LOG = 2.0**-21
#: And an absolute error of log2 x, times |y|: an implementation that reduces x = m 2^k with m in
#: [1, 2), not centred on 1, computes log2 x = k + log2 m with a cancellation for x just below 1
#: (n . h near a highlight), accurate to a few float32 ulps of 1 there, not relative to log2 x.
POW_EPS_ABS = 2.0**-22

# Reasons a vertex's bound is wide (bit flags).
REASON_SPECULAR_SWITCH = 1   # n . VP within error of 0: f_i may be 0 or 1
REASON_CUTOFF = 2            # the vertex is within error of the spot cone
REASON_ZERO_POW = 4          # 0^0 in the specular or spot power: the spec leaves it open
REASON_UNDEFINED = 8         # the spec defines no result (NaN/Inf, zero normal, light at vertex, ...)
REASON_CONDITION = 16        # ill-conditioned: the bound is over CONDITION_WIDTH wide
REASON_NAMES = {REASON_SPECULAR_SWITCH: "n.VP within rounding of 0 (specular on or off)",
                REASON_CUTOFF: "vertex within rounding of the spot cutoff cone",
                REASON_ZERO_POW: "0^0 in a power (the spec does not settle it)",
                REASON_UNDEFINED: "the spec defines no result",
                REASON_CONDITION: "ill-conditioned input: rounding amplified (cancellation in VP, "
                                  "a high power, a light near the vertex)"}
#: Absolute error of a sum whose terms float32 may flush to zero or underflow (below 2^-126),
#: for at most 64 such terms.
FLUSH_TINY = 2.0**-120
#: A vertex whose clamped bound is wider than this in some RGB channel (1/32 of an 8-bit step,
#: 2048 float32 ulps of 1.0) is REASON_CONDITION: its inputs amplify rounding (cancellation in VP,
#: a high power, huge terms that cancel) beyond what float32 arithmetic decides to the byte.
CONDITION_WIDTH = 2.0**-13


@dataclass
class MaterialArrays:
    """One face's material for each vertex: ambient, diffuse, specular, emission (N, 4);
    shininess (N,).  Per vertex because glMaterial and colour material may change it between
    vertices of one primitive."""

    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    emission: np.ndarray
    shininess: np.ndarray

    def take(self, rows: np.ndarray | slice) -> MaterialArrays:
        """The material of the vertices ``rows`` (a slice or an index array); a field one
        material broadcasts (``numpy.broadcast_to``) stays a broadcast view."""
        def rows_of(a: np.ndarray) -> np.ndarray:
            if isinstance(rows, slice) or not (a.ndim and len(a) and a.strides[0] == 0):
                return a[rows]
            count = int(np.count_nonzero(rows)) if rows.dtype == bool else len(rows)
            return np.broadcast_to(a[0], (count,) + a.shape[1:])
        return MaterialArrays(rows_of(self.ambient), rows_of(self.diffuse), rows_of(self.specular),
                              rows_of(self.emission), rows_of(self.shininess))


@dataclass
class LightTerms:
    """The pieces of one light's contribution, per vertex (the report's breakdown).

    attenuation, spot: (N,) att_i and spot_i.  ambient, diffuse, specular: (N, 4) the terms
    before att_i * spot_i: a_cm a_cli, (n.VP) d_cm d_cli, f (n.h)^s s_cm s_cli.
    """

    index: int
    attenuation: np.ndarray
    spot: np.ndarray
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray


@dataclass
class Lit:
    """Lit colours of N vertices for one face.

    primary, secondary: (N, 4) clamped to [0, 1] (secondary is zero with GL_SINGLE_COLOR, and its
    alpha is 0).  primary_lo/hi, secondary_lo/hi: (N, 4) bounds, also clamped.
    reasons: (N,) uint8 REASON_* flags.  terms: per-light breakdown when asked for.
    """

    primary: np.ndarray
    secondary: np.ndarray
    primary_lo: np.ndarray
    primary_hi: np.ndarray
    secondary_lo: np.ndarray
    secondary_hi: np.ndarray
    reasons: np.ndarray
    emission: np.ndarray | None = None
    scene_ambient: np.ndarray | None = None
    terms: list[LightTerms] = field(default_factory=list)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def _norm(v: np.ndarray) -> np.ndarray:
    return np.sqrt(_dot(v, v))


def _unit(v: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / _norm(v)[..., None]


def power_interval(lo: np.ndarray, hi: np.ndarray, y: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """[lo^y, hi^y] widened by pow's own error; 0^0 admits both 0 and 1 (REASON_ZERO_POW)."""
    y = np.asarray(y, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        plo = np.where(y == 0, np.where(lo <= 0, 0.0, 1.0), np.power(lo, y))
        phi = np.where(y == 0, 1.0, np.power(hi, y))
        log_mag = np.abs(y * np.log2(np.maximum(hi, 1e-300)))
    rel = POW_EPS_EXP + POW_EPS_LOG * np.minimum(log_mag, 1e6) + POW_EPS_ABS * np.abs(y)
    return plo * (1 - rel), phi * (1 + rel)


def unit_error(error: np.ndarray, length: np.ndarray) -> np.ndarray:
    """How far (a length) unit(v) may move when v of ``length`` moves by at most ``error``.

    Only the part of the move across v turns it: the angle θ has sin θ <= r = error / length
    and θ < 90° while r < 1, so |Δ unit(v)| = 2 sin(θ/2) <= tan θ <= r / sqrt(1 - r²)
    (docs/BOUNDS.md, "The interval").  Infinite where r >= 1 (the direction is lost).
    error, length: broadcastable arrays.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        r = error / length
        return np.where(r < 1, r / np.sqrt(np.maximum(1 - r * r, 0.0)), np.inf)


def _black_specular_undefined(h_len: np.ndarray, dir_err: np.ndarray, n_len: np.ndarray,
                              shininess: np.ndarray) -> bool:
    """Whether a black specular term may still be undefined at some vertex (all (N,)): |h|
    within rounding of 0, or (n.ĥ)^s possibly past 2^32 (|n| (1 + 2^-10) bounds n.ĥ)."""
    with np.errstate(over="ignore"):
        return bool(np.any(~(h_len > dir_err + 8 * OP_EPS)
                           | (np.power(n_len * (1 + 2.0**-10), shininess) > 2.0**32)))


#: Vertices that ``light_vertices`` evaluates at a time: its few dozen temporaries of this length
#: stay small (some hundreds of KiB), so memory beyond the inputs and outputs stays bounded and
#: they stay in a core's cache: the bounds of 10^5 vertices take a third less time than at 65536.
CHUNK = 8192

#: A 3-vector as its x, y and z components: three (C,) arrays, or three scalars for a vector
#: that is the same at every vertex (a directional light's VP).
Components = tuple[Any, Any, Any]


@np.errstate(all="ignore")   # NaN, Inf and overflow are undefined inputs, flagged, not errors
def light_vertices(plan: Plan, eye: np.ndarray, normal: np.ndarray, material: MaterialArrays,
                   dtype: type = np.float64, bounds: bool = True, terms: bool = False, *,
                   tier: Tier | str | None = None, chunk: int = CHUNK, engine: str | None = None) -> Lit:
    """Light N vertices with one face's material (§2.14.1).

    eye: (N, 4) eye-coordinate positions V (homogeneous).  normal: (N, 3) eye-coordinate normals,
    already transformed, rescaled or normalised as §2.11.3 says (not necessarily unit: GL uses n
    as it is).  material: (N, 4) colours and (N,) shininess; read-only broadcast views
    (``numpy.broadcast_to``) of one material cost no memory.  For the back face pass the back
    material and -n.
    tier: the precision tier, "float64", "float32" or "fast" (``tiers.py``); without it, the
        exact tier of ``dtype``.  engine: "numba" or "numpy" (``tiers.engine``; by default numba
        for the float32 and fast tiers without terms, where it imports).
    bounds: compute the bounds and the REASON_* flags; False skips both (lo = hi = the value,
        reasons 0), for speed.
    terms: keep each light's terms in ``Lit.terms``.
    chunk: how many vertices are evaluated at a time; the results do not depend on it.
    Returns primary and secondary colours, clamped (§2.14.6), and their bounds.
    """
    if chunk < 1:
        raise ValueError(f"light_vertices(chunk={chunk}): expected a positive number of vertices")
    precision = tier_of(dtype if tier is None else tier)
    count = eye.shape[0]
    lit = _allocate(count, precision.dtype, bounds)
    # The chunks run on every core (``parallel.interleaved``), each writing rows of its own (the
    # numba kernels and most of numpy's loops release the GIL); as many chunks as threads where
    # there are few vertices, so that each thread has a share.
    size = min(chunk, max(1, -(-count // threads())))
    chunks = [slice(start, start + size) for start in range(0, max(count, 1), size)]
    if engine_of(precision, terms, engine) == "numba":
        from . import compiled

        nonfinite = compiled.light(plan, eye, normal, material, lit.primary, lit.secondary, not precision.exact)
        if bounds:
            def bound(rows: slice) -> None:
                eye64 = np.asarray(eye[rows], dtype=np.float64)
                _bound_chunk(plan, eye64, np.asarray(normal[rows], dtype=np.float64), _points(eye64),
                             material.take(rows), nonfinite[rows], lit, rows)
            interleaved(bound, chunks)
        return lit

    def chunk_of(rows: slice) -> _ChunkTerms | None:
        with np.errstate(all="ignore"):         # numpy's error state is each thread's own
            return _light_chunk(plan, eye[rows], normal[rows], material.take(rows), precision, bounds, terms, lit,
                                rows)
    chunk_terms = interleaved(chunk_of, chunks)
    if terms:
        _join_terms(lit, [t for t in chunk_terms if t is not None])
    return lit


def _points(eye64: np.ndarray) -> np.ndarray:
    """(C, 3) the points (x, y, z)/w of (C, 4) homogeneous eye coordinates, float64."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return eye64[:, :3] / eye64[:, 3:4]


def _allocate(count: int, dtype: type, bounds: bool) -> Lit:
    """The Lit of N vertices that the chunks fill in; without bounds, lo and hi are the colours."""
    primary: np.ndarray = np.empty((count, 4), dtype=dtype)
    secondary: np.ndarray = np.empty((count, 4), dtype=dtype)
    lit = Lit(primary, secondary, primary, primary, secondary, secondary, np.zeros(count, dtype=np.uint8))
    if bounds:
        lit.primary_lo, lit.primary_hi, lit.secondary_lo, lit.secondary_hi = (
            np.empty((count, 4)) for _ in range(4))
    return lit


@dataclass
class _ChunkTerms:
    """What ``terms=True`` keeps of one chunk: (C, 4) emission and scene ambient, and each
    light's terms."""

    emission: np.ndarray
    scene_ambient: np.ndarray
    lights: list[LightTerms]


def _join_terms(lit: Lit, chunks: list[_ChunkTerms]) -> None:
    """Set ``lit``'s terms from its chunks' terms, in order."""
    lit.emission = np.concatenate([c.emission for c in chunks])
    lit.scene_ambient = np.concatenate([c.scene_ambient for c in chunks])
    for k, first in enumerate(chunks[0].lights):
        lit.terms.append(LightTerms(first.index, *(
            np.concatenate([getattr(c.lights[k], name) for c in chunks])
            for name in ("attenuation", "spot", "ambient", "diffuse", "specular"))))


@dataclass
class _Columns:
    """One face's material as the evaluation reads it, in the tier's dtype: each colour (k, 1)
    when every vertex has the same, else (k, C), k the channels evaluated (RGB, or RGBA when the
    terms are kept); shininess a scalar or (C,); alpha (C,) the diffuse alpha."""

    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    emission: np.ndarray
    shininess: Any
    alpha: np.ndarray


def _columns(material: MaterialArrays, dtype: type, channels: int) -> _Columns:
    colours = [_channels(np.asarray(a), dtype, channels)
               for a in (material.ambient, material.diffuse, material.specular, material.emission)]
    shininess = np.asarray(material.shininess)
    alpha: np.ndarray = np.asarray(material.diffuse)[:, 3].astype(dtype)
    ambient, diffuse, specular, emission = colours
    return _Columns(ambient, diffuse, specular, emission, shininess=dtype(shininess[0]) if _uniform(shininess)
                    else shininess.astype(dtype), alpha=alpha)


def _uniform(a: np.ndarray) -> bool:
    """Whether every row of ``a`` (C, ...) is the same (a broadcast view is, without looking)."""
    return a.shape[0] > 0 and (a.strides[0] == 0 or bool(np.all(a == a[:1])))


def _channels(colour: np.ndarray, dtype: type, channels: int) -> np.ndarray:
    """(C, 4) colours -> (channels, 1) when every row is the same, else (channels, C)."""
    colour = colour[:, :channels]
    return np.asarray((colour[:1] if _uniform(colour) else colour).T, dtype=dtype, order="C")


def _components(a: np.ndarray, dtype: type) -> Components:
    """(C, 3) rows -> their x, y, z components, each (C,) contiguous in ``dtype``."""
    columns: np.ndarray = np.ascontiguousarray(a.T, dtype=dtype)
    return columns[0], columns[1], columns[2]


def _light_chunk(plan: Plan, eye: np.ndarray, normal: np.ndarray, material: MaterialArrays,
                 tier: Tier, bounds: bool, terms: bool, out: Lit, rows: slice) -> _ChunkTerms | None:
    """``light_vertices`` for C vertices at once (all of its arrays are (C, ...)): fills the
    ``rows`` of ``out``; returns the chunk's terms when ``terms``."""
    dtype = tier.dtype
    count = eye.shape[0]
    program = plan.program
    eye64 = np.asarray(eye, dtype=np.float64)
    normal64 = np.asarray(normal, dtype=np.float64)
    needs_v = program.local_viewer or any(prog.positional for prog in program.lights)
    v3 = _points(eye64) if needs_v or bounds else None
    v = _components(v3, dtype) if needs_v and v3 is not None else None
    n = _components(normal64, dtype)
    channels = 4 if terms else 3
    mat = _columns(material, dtype, channels)
    scene_ambient = mat.ambient * np.asarray(plan.scene_ambient[:channels, None], dtype=dtype)
    primary = np.broadcast_to(mat.emission + scene_ambient, (channels, count)).copy()
    secondary = np.zeros((channels, count), dtype=dtype)
    light_terms = []

    for prog, uni in zip(program.lights, plan.lights):
        contrib = _light(prog, uni, program.local_viewer, tier, v, n, mat)
        light_factor = _product(contrib.attenuation, contrib.spot)
        for total, target in ((_sum(contrib.ambient, contrib.diffuse), primary),
                              (contrib.specular, secondary if program.separate_specular else primary)):
            if total is not None:
                target += total if light_factor is None else light_factor * total
        if terms:
            light_terms.append(contrib.record(prog.index, count, dtype))

    # Alpha is the material's diffuse alpha (§2.14.1); the secondary colour's alpha is 0.
    primary_rgba = _rows(out.primary[rows], primary, mat.alpha)
    secondary_rgba = _rows(out.secondary[rows], secondary, 0)
    if bounds:
        assert v3 is not None
        nonfinite = ~np.all(np.isfinite(primary_rgba), axis=1) | ~np.all(np.isfinite(secondary_rgba), axis=1)
        _bound_chunk(plan, eye64, normal64, v3, material, nonfinite, out, rows)
    for rgba in (primary_rgba, secondary_rgba):
        np.clip(np.nan_to_num(rgba, copy=False, nan=0.0), 0.0, 1.0, out=rgba)
    if not terms:
        return None
    return _ChunkTerms(np.broadcast_to(mat.emission.T, (count, 4)).copy(),
                       np.broadcast_to(scene_ambient.T, (count, 4)).copy(), light_terms)


def _bound_chunk(plan: Plan, eye64: np.ndarray, normal64: np.ndarray, v3: np.ndarray,
                 material: MaterialArrays, nonfinite: np.ndarray, out: Lit, rows: slice) -> None:
    """Fill the ``rows`` of ``out``'s bounds and reasons for C vertices: eye64 (C, 4), normal64
    (C, 3) and their points v3 (C, 3), float64; nonfinite (C,): where the
    tier's unclamped colour was NaN or infinite (undefined, as non-finite inputs are).  By
    ``_Bounds``, or where numba imports by its engine ``bounds_kernel``, bitwise the same."""
    program = plan.program
    reasons = out.reasons[rows]
    if numba_imports():
        from . import bounds_kernel

        bounds_kernel.run(plan, eye64, normal64, v3, material, nonfinite, reasons,
                          (out.primary_lo[rows], out.primary_hi[rows], out.secondary_lo[rows], out.secondary_hi[rows]))
        return
    acc = _Bounds(eye64.shape[0], *_bounds_base(plan, material), True)
    undefined = nonfinite | ~np.all(np.isfinite(eye64), axis=1) | ~np.all(np.isfinite(normal64), axis=1)
    for prog, uni in zip(program.lights, plan.lights):
        undefined |= acc.add_light(prog, uni, program.local_viewer, v3, eye64, normal64, material,
                                   program.separate_specular, reasons)
    reasons[undefined] |= REASON_UNDEFINED
    (out.primary_lo[rows], out.primary_hi[rows]), (out.secondary_lo[rows], out.secondary_hi[rows]) = (
        acc.result(material, undefined, reasons))


def _bounds_base(plan: Plan, material: MaterialArrays) -> tuple[np.ndarray, np.ndarray]:
    """(C, 4) e_cm + a_cm * a_cs in float64, where the bounds start, and (C, 4) |e_cm| + |a_cm a_cs|:
    an implementation rounds the product and the sum, each by up to OP_EPS of its magnitude
    (the two may nearly cancel, so the sum's own magnitude is not enough)."""
    emission = np.asarray(material.emission, dtype=np.float64)
    ambient = np.asarray(material.ambient, dtype=np.float64) * plan.scene_ambient
    return emission + ambient, np.abs(emission) + np.abs(ambient)


def _rows(rows: np.ndarray, columns: np.ndarray, alpha: np.ndarray | float) -> np.ndarray:
    """Write (k, C) colour channels and (C,) alpha into ``rows`` (C, 4) (alpha replaces a
    fourth channel); return ``rows``."""
    rows[:, :3] = columns[:3].T
    rows[:, 3] = alpha
    return rows


def _sum(a: np.ndarray | None, b: np.ndarray | None) -> np.ndarray | None:
    """a + b where a term may be absent (None, a zero the program skips)."""
    return b if a is None else (a if b is None else a + b)


def _product(a: np.ndarray | None, b: np.ndarray | None) -> np.ndarray | None:
    """a * b where a factor may be absent (None, a one the program skips)."""
    return b if a is None else (a if b is None else a * b)


def _clamp(c: np.ndarray) -> np.ndarray:
    """Colour clamping to [0, 1] per vertex (§2.14.6)."""
    return np.clip(c, 0.0, 1.0)


@dataclass
class _Contribution:
    """One light's factors and terms in the evaluation's layout; None for what the program skips
    (a factor of 1, a term of 0).  attenuation, spot: scalars or (C,); ambient, diffuse,
    specular: (k, 1) or (k, C), before att_i * spot_i."""

    attenuation: Any
    spot: Any
    ambient: np.ndarray | None
    diffuse: np.ndarray | None
    specular: np.ndarray | None

    def record(self, index: int, count: int, dtype: type) -> LightTerms:
        """The report's LightTerms: (C,) factors and (C, 4) terms, ones and zeros filled in."""
        def factor(f: Any) -> np.ndarray:
            return np.broadcast_to(np.asarray(1 if f is None else f, dtype=dtype), (count,)).copy()

        def term(t: np.ndarray | None) -> np.ndarray:
            return np.zeros((count, 4), dtype) if t is None else np.broadcast_to(t.T, (count, 4)).copy()

        return LightTerms(index, factor(self.attenuation), factor(self.spot), term(self.ambient),
                          term(self.diffuse), term(self.specular))


def _light(prog: LightProgram, uni: LightUniforms, local_viewer: bool, tier: Tier,
           v: Components | None, n: Components, mat: _Columns) -> _Contribution:
    """One light's factors and terms, evaluating only what ``prog`` says can be non-zero."""
    dtype = tier.dtype
    channels = mat.ambient.shape[0]
    vp, distance = _to_light(uni, v, tier)
    attenuation = attenuation_factor(uni, distance) if prog.attenuated else None
    spot = _spot(uni, vp, tier) if prog.spot else None
    ambient = mat.ambient * _column(uni.ambient, channels, dtype) if prog.ambient else None
    n_dot_vp = _dot3(n, vp)
    diffuse = (np.maximum(n_dot_vp, 0) * (mat.diffuse * _column(uni.diffuse, channels, dtype))
               if prog.diffuse else None)
    specular = None
    if prog.specular:
        # f_i = 0 where n . VP <= 0: the term vanishes whatever h is (h = 0 when VP = -(0, 0, 1)).
        lit_side = n_dot_vp > 0
        n_dot_h = _n_dot_half(n, vp, v, n_dot_vp, local_viewer, tier)
        factor = tier.select(lit_side, tier.power(tier.select(lit_side, n_dot_h), mat.shininess))
        specular = factor * (mat.specular * _column(uni.specular, channels, dtype))
    return _Contribution(attenuation, spot, ambient, diffuse, specular)


def _column(colour: np.ndarray, channels: int, dtype: type) -> np.ndarray:
    """A light's (4,) colour as (channels, 1) in ``dtype``."""
    return np.asarray(colour[:channels, None], dtype=dtype)


def _dot3(a: Components, b: Components) -> Any:
    """a . b, summed in the order numpy's einsum sums a C-contiguous float64 3-vector, (x + z) + y,
    so that the float64 tier's values are those of the bounds' ``_dot`` bit for bit."""
    return (a[0] * b[0] + a[2] * b[2]) + a[1] * b[1]


def _to_light(uni: LightUniforms, v: Components | None, tier: Tier) -> tuple[Components, Any]:
    """VP_i, the unit vector from the vertex to the light, and the distance ||VP_i|| (§2.14.1).

    A directional light (w = 0) gives its unit direction as scalars and no distance (it is never
    attenuated).  v: the vertices' (x, y, z)/w components, needed for a positional light.
    """
    dtype = tier.dtype
    position = cast(Components, tuple(dtype(c) for c in uni.position))
    if uni.w == 0.0:
        return position, None
    assert v is not None
    d = (position[0] - v[0], position[1] - v[1], position[2] - v[2])
    distance = np.sqrt(_dot3(d, d))
    return tier.unit(d, distance), distance


def _spot(uni: LightUniforms, vp: Components, tier: Tier) -> Any:
    """spot_i = (P_pli V . s_dli)^s_rli inside the cone, 0 outside (§2.14.1).

    P_pli V = -VP_i; inside means the dot product >= cos(c_rli) (the boundary is inside).
    """
    dtype = tier.dtype
    x = -_dot3(vp, cast(Components, tuple(dtype(c) for c in uni.spot_direction)))
    inside = x >= dtype(uni.cos_cutoff)
    return tier.select(inside, tier.power(np.maximum(x, 0), dtype(uni.spot_exponent)))


def _n_dot_half(n: Components, vp: Components, v: Components | None, n_dot_vp: Any,
                local_viewer: bool, tier: Tier) -> Any:
    """max(n . unit(h_i), 0), h_i = VP_i + (0, 0, 1) with an infinite viewer, VP_i + unit(-V)
    with a local one (§2.14.1).

    With an infinite viewer and a unit VP, n . h = n . VP + n_z and |h|^2 = 2 + 2 VP_z: the fast
    tier uses these identities where VP varies per vertex.
    """
    if local_viewer:
        assert v is not None
        minus_v = (-v[0], -v[1], -v[2])
        eye_dir = tier.unit(minus_v, np.sqrt(_dot3(minus_v, minus_v)))
        h = (vp[0] + eye_dir[0], vp[1] + eye_dir[1], vp[2] + eye_dir[2])
    elif not tier.exact and not np.isscalar(vp[2]):
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.maximum((n_dot_vp + n[2]) / np.sqrt(2 + 2 * vp[2]), 0)
    else:
        h = (vp[0], vp[1], vp[2] + 1)
    return np.maximum(_dot3(n, tier.unit(h, np.sqrt(_dot3(h, h)))), 0)


def vp_and_distance(uni: LightUniforms, v3: np.ndarray, dtype: type) -> tuple[np.ndarray, np.ndarray]:
    """VP_i, the unit vector from the vertex to the light, and the distance ||VP_i|| (§2.14.1).

    A directional light (w = 0) gives its unit direction and distance 1 (unused).  v3: (N, 3).
    """
    if uni.w == 0.0:
        vp: np.ndarray = np.broadcast_to(uni.position.astype(dtype), v3.shape)
        return vp, np.ones(v3.shape[0], dtype=dtype)
    d = uni.position.astype(dtype) - v3
    distance = _norm(d)
    with np.errstate(invalid="ignore", divide="ignore"):
        return d / distance[:, None], distance


def attenuation_factor(uni: LightUniforms, distance: np.ndarray) -> np.ndarray:
    """att_i = 1 / (k0 + k1 d + k2 d^2) for a positional light (§2.14.1)."""
    k0, k1, k2 = (distance.dtype.type(k) for k in uni.attenuation)
    with np.errstate(divide="ignore", invalid="ignore"):
        return 1 / (k0 + k1 * distance + k2 * distance * distance)


def half_vector(vp: np.ndarray, v3: np.ndarray, local_viewer: bool) -> np.ndarray:
    """h_i = VP_i + (0, 0, 1) with an infinite viewer, VP_i + unit(-V) with a local one (§2.14.1)."""
    if local_viewer:
        return vp + _unit(-v3)
    return vp + np.array([0, 0, 1], dtype=vp.dtype)


class _Bounds:
    """Accumulates [lo, hi] of the primary and secondary sums in float64 (docs/BOUNDS.md)."""

    def __init__(self, count: int, base: np.ndarray, magnitude: np.ndarray, enabled: bool) -> None:
        self.enabled = enabled
        if not enabled:
            return
        self.plo = base.copy()
        self.phi = base.copy()
        self.slo = np.zeros_like(base)
        self.shi = np.zeros_like(base)
        # Sum of magnitudes of everything added, for the rounding error of the additions.
        self.magnitude = magnitude * 2

    def add_light(self, prog: LightProgram, uni: LightUniforms, local_viewer: bool, v3: np.ndarray,
                  eye: np.ndarray, normal: np.ndarray, material: MaterialArrays, separate: bool,
                  reasons: np.ndarray) -> np.ndarray:
        """Add one light's interval; return the vertices whose result the spec leaves undefined."""
        count = v3.shape[0]
        mat = material
        n_len = _norm(normal)
        vp, distance = vp_and_distance(uni, v3, np.float64)
        undefined = np.zeros(count, dtype=bool)
        # Error of a unit direction computed from two points: their rounding over their distance.
        if prog.positional:
            cond = (np.linalg.norm(uni.position) + _norm(v3)) / distance
            # A light within rounding of the vertex, or so close that float32 underflows d^2
            # (d < 2^-63): normalising VP may divide by zero (§2.1.1: unspecified).
            undefined |= ~(distance > np.maximum(4 * OP_EPS * (np.linalg.norm(uni.position) + _norm(v3)),
                                                 2.0**-60))
        else:
            cond = np.zeros(count)
        dir_err = OP_EPS * (4 + cond)
        dot_err = n_len * dir_err + 4 * OP_EPS * n_len

        if prog.attenuated:
            att = attenuation_factor(uni, distance)
            k0, k1, k2 = uni.attenuation
            denom = k0 + k1 * distance + k2 * distance**2
            undefined |= ~(denom > 0)
            sens = (k1 * distance + 2 * k2 * distance**2) / np.where(denom > 0, denom, 1)
            rel = 4 * OP_EPS + sens * OP_EPS * (2 + cond)
            att_lo, att_hi = att * (1 - rel), att * (1 + rel)
            # §2.1.1 asks implementations to represent magnitudes up to 2^32 only: beyond, float32
            # may overflow to inf, and inf * 0 poisons every channel.
            undefined |= ~(att_hi <= 2.0**32)
        else:
            att_lo = att_hi = np.ones(count)

        # A zero or non-finite direction (plan.py stores such a vector as 0) has no unit vector.
        if not prog.positional and not np.linalg.norm(uni.position) > 0:
            undefined[:] = True
        if prog.spot and not np.linalg.norm(uni.spot_direction) > 0:
            undefined[:] = True
        if prog.spot:
            # The spec tests the clamped P_pli V ⊙ s_dli: behind a 90° spot that is 0 >= cos 90° = 0,
            # inside, and spot = 0^exponent (0^0 when the exponent is 0).
            x = np.maximum(-_dot(vp, uni.spot_direction), 0.0)
            x_err = dir_err + 4 * OP_EPS
            cos_err = 2 * OP_EPS
            inside_sure = x - x_err > uni.cos_cutoff + cos_err
            outside_sure = x + x_err < uni.cos_cutoff - cos_err
            boundary = ~inside_sure & ~outside_sure
            reasons[boundary] |= REASON_CUTOFF
            # Not clipped at 1: a float32 dot of unit vectors may exceed 1, and x^128 amplifies it.
            p_lo, p_hi = power_interval(np.maximum(x - x_err, 0), x + x_err,
                                        uni.spot_exponent)
            reasons[boundary & (uni.spot_exponent == 0) & (x - x_err <= 0)] |= REASON_ZERO_POW
            spot_lo = np.where(inside_sure, p_lo, 0.0)
            spot_hi = np.where(outside_sure, 0.0, p_hi)
        else:
            spot_lo = spot_hi = np.ones(count)

        ndv = _dot(normal, vp)
        diff_lo = np.maximum(ndv - dot_err, 0)
        diff_hi = np.maximum(ndv + dot_err, 0)
        factor_lo, factor_hi = att_lo * spot_lo, att_hi * spot_hi

        pieces = [(factor_lo, factor_hi, mat.ambient * uni.ambient, False),
                  (factor_lo * diff_lo, factor_hi * diff_hi, mat.diffuse * uni.diffuse, False)]
        h = half_vector(vp, v3, local_viewer)
        h_len = _norm(h)
        # A black s_cli leaves the specular term 0 (the plan drops it), but an implementation that
        # computes it anyway divides by |h| = 0 or overflows (n.ĥ)^s past 2^32 (a long normal, no
        # GL_NORMALIZE) and multiplies the inf or NaN by 0: the spec does not define that result
        # either (§2.1.1), so such vertices are tested below as if the term were kept, black.
        if prog.specular or _black_specular_undefined(h_len, dir_err, n_len, mat.shininess):
            ndh = _dot(normal, _unit(h))
            # h is off by VP_i's dir_err, unit(-V)'s 4 OP_EPS (a local viewer) and the sum's
            # OP_EPS |h|; normalising it adds 4 OP_EPS, the dot with n 4 OP_EPS |n|.
            h_err = n_len * (unit_error(dir_err + 4 * OP_EPS + OP_EPS * h_len, h_len) + 8 * OP_EPS)
            s_lo, s_hi = power_interval(np.maximum(ndh - h_err, 0), np.maximum(ndh + h_err, 0),
                                        mat.shininess)
            if prog.specular:   # (a black term is 0 either side of a switch or a 0^0)
                zero_pow = (mat.shininess == 0) & (ndh - h_err <= 0) & (ndv + dot_err > 0)
                reasons[zero_pow] |= REASON_ZERO_POW
                reasons[np.abs(ndv) <= dot_err] |= REASON_SPECULAR_SWITCH
            f_lo = np.where(ndv - dot_err > 0, 1.0, 0.0)
            f_hi = np.where(ndv + dot_err > 0, 1.0, 0.0)
            # |h| within rounding of 0 (VP opposite the eye direction): an implementation may
            # divide by zero normalising h, and §2.1.1 leaves that result unspecified.
            # A vertex at the eye with a local viewer has no unit(-V): h is NaN, undefined too.
            undefined |= ~(h_len > dir_err + 8 * OP_EPS) & (f_hi > 0)
            if local_viewer:   # so near the eye that float32 underflows |V|^2 (|V| < 2^-63)
                undefined |= ~(_norm(v3) > 2.0**-60) & (f_hi > 0)
            # A non-unit normal makes n.h > 1 and (n.h)^128 may overflow float32 (2^128): beyond
            # §2.1.1's 2^32 the result is unspecified, as for the attenuation.
            undefined |= ~(s_hi <= 2.0**32) & (f_hi > 0)
            s_lo = np.where(f_hi > 0, np.nan_to_num(s_lo), 0.0)
            s_hi = np.where(f_hi > 0, np.nan_to_num(s_hi, nan=1.0), 0.0)
            if prog.specular:
                pieces.append((factor_lo * f_lo * s_lo, factor_hi * f_hi * s_hi,
                               mat.specular * uni.specular, separate))
        for lo, hi, color, to_secondary in pieces:
            a = lo[:, None] * color
            b = hi[:, None] * color
            if to_secondary:
                self.slo += np.minimum(a, b)
                self.shi += np.maximum(a, b)
            else:
                self.plo += np.minimum(a, b)
                self.phi += np.maximum(a, b)
            self.magnitude += 2 * np.maximum(np.abs(a), np.abs(b))
        return undefined | ~np.isfinite(ndv)

    def result(self, material: MaterialArrays, undefined: np.ndarray, reasons: np.ndarray
               ) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
        """The clamped (primary, secondary) bounds, each ((N, 4) lo, (N, 4) hi); flags
        REASON_CONDITION in ``reasons`` (N,) where a clamped bound is over CONDITION_WIDTH wide."""
        # Plus an absolute FLUSH_TINY: float32 flushes or underflows values below 2^-126 to 0.
        err = OP_EPS * self.magnitude + FLUSH_TINY
        plo, phi = self.plo - err, self.phi + err
        slo, shi = self.slo - err, self.shi + err
        with np.errstate(invalid="ignore"):
            wide = ((_clamp(phi) - _clamp(plo))[:, :3] > CONDITION_WIDTH).any(axis=1) | (
                (_clamp(shi) - _clamp(slo))[:, :3] > CONDITION_WIDTH).any(axis=1)
        reasons[wide & ~undefined] |= REASON_CONDITION
        alpha = np.asarray(material.diffuse, dtype=np.float64)[:, 3]
        plo[:, 3] = alpha
        phi[:, 3] = alpha
        slo[:, 3] = shi[:, 3] = 0.0
        out = []
        for lo, hi in ((plo, phi), (slo, shi)):
            lo, hi = _clamp(lo), _clamp(hi)
            bad = undefined | ~np.all(np.isfinite(lo) & np.isfinite(hi), axis=1)
            lo[bad] = 0.0
            hi[bad] = 1.0
            out.append((lo, hi))
        return out[0], out[1]
