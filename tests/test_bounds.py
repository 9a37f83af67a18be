"""The lighting bound of ``glfixed_ref.evaluate`` (class ``_Bounds``) proved by property-based tests.

For random lighting states and geometry (hypothesis), every value a conforming implementation may
produce must lie in the model's per-vertex, per-channel [lo, hi] (docs/BOUNDS.md, "Lighting"):

- the model's own float64 and float32 evaluations (``light_vertices(..., dtype=...)``), the
  float32 one on both engines (numba's kernel and numpy's passes order the operations differently);
- a float32 evaluation of inputs each moved by up to 1 float32 ulp (a driver's view of them);
- the exact value of §2.14.1 (``tests/reference.py``, mpmath at 50 digits), with 0^0 read as 1
  and as 0 (GL 1.5 does not settle it).

Near the equation's discontinuities (n.VP = 0 switching the specular term, the spot cone, the
clamp) inputs are built exactly on and 1 ulp either side; the bound must hold both sides there
and say why (REASON_*).  Where no reason is flagged the bound must be narrow: at most
``GENERIC_WIDTH_ULPS`` float32 ulps of the vertex's magnitude (the sum of |term|).
Undefined inputs give REASON_UNDEFINED and finite colours, never an exception.

``pytest -m slow`` runs ``SLOW_EXAMPLES`` random states; the default run ``FAST_EXAMPLES``.
Both are derandomized, so CI is reproducible.  Shrunk counterexamples that once failed are kept
in ``tests/bounds_regressions.py`` and run on every test run.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass, field, replace

import bounds_regressions
import mpmath
import numpy as np
import pytest
import reference
from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

from glfixed_ref import enums
from glfixed_ref.evaluate import (
    REASON_CONDITION,
    REASON_CUTOFF,
    REASON_SPECULAR_SWITCH,
    REASON_UNDEFINED,
    REASON_ZERO_POW,
    Lit,
    MaterialArrays,
    light_vertices,
)
from glfixed_ref.plan import make_plan
from glfixed_ref.state import Light, LightModel, Material

FAST_EXAMPLES = 300
SLOW_EXAMPLES = 10_000
#: Float32 unit roundoff.
U32 = 2.0**-24
#: Where no REASON_* is flagged, hi - lo <= GENERIC_WIDTH_ULPS * U32 * (1 + magnitude).
GENERIC_WIDTH_ULPS = 2048.0
#: ... and hi - lo <= GENERIC_WIDTH (1/32 of an 8-bit step) in absolute colour units.
GENERIC_WIDTH = 2.0**-13


@dataclass
class Scene:
    """A lighting state and N vertices: lights in eye coordinates (all enabled), the light model,
    front and back materials, eye positions (N, 4) and eye normals (N, 3) as GL uses them."""

    lights: list[Light]
    model: LightModel
    front: Material
    back: Material
    vertices: np.ndarray
    normals: np.ndarray
    seed: int = 0

    def faces(self) -> Iterator[tuple[Material, np.ndarray]]:
        """(material, normals) of each face lit: the front, and the back (-n) with two-side."""
        yield self.front, self.normals
        if self.model.two_side:
            yield self.back, -self.normals


def evaluate(scene: Scene, material: Material, normals: np.ndarray, dtype: type,
             vertices: np.ndarray | None = None, lights: list[Light] | None = None,
             engine: str | None = None) -> Lit:
    plan = make_plan(lights if lights is not None else scene.lights,
                     [True] * len(scene.lights), scene.model)
    count = len(scene.vertices)
    arrays = MaterialArrays(*(np.tile(np.asarray(value, np.float64), (count, 1)) for value in
                              (material.ambient, material.diffuse, material.specular, material.emission)),
                            shininess=np.full(count, material.shininess))
    return light_vertices(plan, scene.vertices if vertices is None else vertices, normals, arrays,
                          dtype=dtype, engine=engine)


def colours(lit: Lit) -> np.ndarray:
    """(N, 8) primary and secondary side by side."""
    return np.hstack([lit.primary, lit.secondary])


def bounds(lit: Lit) -> tuple[np.ndarray, np.ndarray]:
    return (np.hstack([lit.primary_lo, lit.secondary_lo]), np.hstack([lit.primary_hi, lit.secondary_hi]))


def exact(scene: Scene, material: Material, normals: np.ndarray, k: int,
          zero_pow_zero: int = 1) -> reference.Reference:
    return reference.light_vertex(scene.lights, scene.model, material, scene.vertices[k], normals[k],
                                  zero_pow_zero)


@dataclass
class Observed:
    """What one test saw on vertices with no REASON: the largest errors against the exact value
    and the widest bound (colour units), each such vertex's widest channel in float32 ulps of
    ``1 + magnitude``, and how many faces (examples) and vertices were checked.  ``report_figures`` hands it
    to conftest.py, which sums the tests' figures (over every xdist worker) and prints them."""

    float64: float = 0.0
    float32: float = 0.0
    width: float = 0.0
    width_ulps: list[float] = field(default_factory=list)
    examples: int = 0
    vertices: int = 0


OBSERVED = Observed()


@pytest.fixture(autouse=True)
def report_figures(request: pytest.FixtureRequest) -> Iterator[None]:
    """Start each test with an empty OBSERVED; after it, attach it to the test's report."""
    global OBSERVED
    OBSERVED = Observed()
    yield
    if OBSERVED.examples:
        request.node.user_properties.append(("bound-figures", asdict(OBSERVED)))


def check_scene(scene: Scene) -> None:
    """Every claim of the module's docstring, for one scene."""
    for material, normals in scene.faces():
        lit64 = evaluate(scene, material, normals, np.float64)
        lit32 = evaluate(scene, material, normals, np.float32)
        lit32_numpy = evaluate(scene, material, normals, np.float32, engine="numpy")
        lo, hi = bounds(lit64)
        assert np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo <= hi)
        nudged = nudge(scene, np.random.default_rng(scene.seed))
        lit_nudged = evaluate(nudged, material, nudge_array(normals, np.random.default_rng(scene.seed + 1)),
                              np.float32)
        for name, lit in (("float64", lit64), ("float32", lit32), ("float32 on numpy", lit32_numpy),
                          ("float32 of inputs 1 ulp off", lit_nudged)):
            value = colours(lit)
            assert np.all(np.isfinite(value)), name
            outside = (value < lo) | (value > hi)
            assert not outside.any(), _explain(name, value, lo, hi, outside, lit64.reasons)
        OBSERVED.examples += 1
        for k in range(len(scene.vertices)):
            reasons = int(lit64.reasons[k])
            OBSERVED.vertices += 1
            if reasons & REASON_UNDEFINED:
                continue
            for zero_pow_zero in (1, 0):
                ref = exact(scene, material, normals, k, zero_pow_zero)
                want = ref.primary + ref.secondary
                for c, w in enumerate(want):
                    assert mpmath.mpf(lo[k, c]) <= w <= mpmath.mpf(hi[k, c]), (
                        f"exact value {mpmath.nstr(w, 17)} (0^0 = {zero_pow_zero}) outside "
                        f"[{lo[k, c]!r}, {hi[k, c]!r}] at vertex {k} channel {c}, reasons {reasons}")
            if reasons == 0:
                exact_values = np.array([float(w) for w in want])
                magnitude = np.tile([float(m) for m in ref.magnitude], 2)
                width = hi[k] - lo[k]
                allowed = GENERIC_WIDTH_ULPS * U32 * (1 + magnitude)
                assert np.all(width <= allowed) and np.all(width <= GENERIC_WIDTH), (
                    f"generic bound too wide at vertex {k}: {width} > {allowed}")
                OBSERVED.float64 = max(OBSERVED.float64, float(np.abs(colours(lit64)[k] - exact_values).max()))
                OBSERVED.float32 = max(OBSERVED.float32, float(np.abs(colours(lit32)[k] - exact_values).max()))
                OBSERVED.width = max(OBSERVED.width, float(width.max()))
                OBSERVED.width_ulps.append(float((width / (U32 * (1 + magnitude))).max()))


def _explain(name: str, value: np.ndarray, lo: np.ndarray, hi: np.ndarray, outside: np.ndarray,
             reasons: np.ndarray) -> str:
    k, c = np.argwhere(outside)[0]
    return (f"{name} value {value[k, c]!r} outside [{lo[k, c]!r}, {hi[k, c]!r}] at vertex {k} "
            f"channel {c} (reasons {int(reasons[k])})")


def nudge_array(values: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Each element as float32, moved by -1, 0 or +1 float32 ulp at random; zeros stay zero (a
    w of 0 is exact: a directional light or a vertex at infinity stays one)."""
    v = np.asarray(values, dtype=np.float32)
    step = np.where(v == 0, 0, rng.integers(-1, 2, size=v.shape))
    moved = np.where(step > 0, np.nextafter(v, np.float32(np.inf)),
                     np.where(step < 0, np.nextafter(v, np.float32(-np.inf)), v))
    return moved.astype(np.float64)


def nudge(scene: Scene, rng: np.random.Generator) -> Scene:
    """The scene as a float32 driver may see it: every input that GL transforms (eye positions
    of vertices and lights, spot directions; normals are nudged by the caller) 1 ulp off.  Colours,
    attenuation, cutoffs, exponents and shininess are stored as passed, so stay exact."""
    lights = [replace(light, **{name: nudge_array(getattr(light, name), rng) for name in
                                ("position", "spot_direction")}) for light in scene.lights]
    return replace(scene, lights=lights, vertices=nudge_array(scene.vertices, rng))


# --- strategies ---------------------------------------------------------------------------------

def f32(lo: float, hi: float) -> st.SearchStrategy[float]:
    """GLfloat values: what an application passes."""
    return st.floats(lo, hi, width=32, allow_nan=False, allow_infinity=False)


colour_channel = st.one_of(st.sampled_from([0.0, 1.0, 0.5]), f32(-0.5, 2.0))
colour = st.tuples(colour_channel, colour_channel, colour_channel, f32(0.0, 1.0)).map(np.array)
unit_vector = st.tuples(f32(-1, 1), f32(-1, 1), f32(-1, 1)).filter(
    lambda v: 0.05 < math.sqrt(sum(x * x for x in v))).map(lambda v: np.array(v) / np.linalg.norm(v))


@st.composite
def lights(draw: st.DrawFn) -> Light:
    positional = draw(st.booleans())
    scale = draw(st.sampled_from([1.0, 10.0, 1e4]))
    xyz = [draw(f32(-1, 1)) * scale for _ in range(3)]
    if not positional and not any(xyz):
        xyz[2] = 1.0
    w = draw(st.sampled_from([1.0, 2.0, 0.5])) if positional else 0.0
    cutoff = draw(st.one_of(st.just(180.0), st.sampled_from([0.0, 90.0, 45.0]), f32(0.0, 90.0)))
    exponent = draw(st.one_of(st.sampled_from([0.0, 128.0, 1.0]), f32(0.0, 128.0)))
    attenuation = np.array(draw(st.one_of(st.just((1.0, 0.0, 0.0)),
                                          st.tuples(f32(0, 2), f32(0, 1), f32(0, 1)))))
    return Light(ambient=draw(colour), diffuse=draw(colour), specular=draw(colour),
                 position=np.array([*xyz, w]) * (w if positional else 1.0),
                 spot_direction=draw(unit_vector) * draw(st.sampled_from([1.0, 3.0])),
                 spot_exponent=exponent, spot_cutoff=cutoff, attenuation=attenuation)


@st.composite
def materials(draw: st.DrawFn) -> Material:
    shininess = draw(st.one_of(st.sampled_from([0.0, 128.0, 1.0]), f32(0.0, 128.0)))
    return Material(ambient=draw(colour), diffuse=draw(colour), specular=draw(colour),
                    emission=draw(colour), shininess=shininess)


def _light_point(light: Light) -> np.ndarray | None:
    return light.position[:3] / light.position[3] if light.position[3] != 0 else None


def _direction_to_light(light: Light, v: np.ndarray) -> np.ndarray:
    point = _light_point(light)
    d = light.position[:3] if point is None else point - v
    return d / np.linalg.norm(d)


def _perpendicular(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to unit a, in the plane of a and b where it can."""
    p = b - np.dot(a, b) * a
    if np.linalg.norm(p) < 1e-6:
        p = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    return p / np.linalg.norm(p)


TINY = st.sampled_from([0.0, 1e-12, -1e-12, 6e-8, -6e-8, 1e-6, -1e-6, 1e-4, -1e-4])


@st.composite
def vertex(draw: st.DrawFn, scene_lights: list[Light]) -> tuple[np.ndarray, np.ndarray]:
    """One eye vertex (4,) and normal (3,): generic, or built against one light to be hard."""
    kind = draw(st.sampled_from(["generic", "grazing", "cone", "near-light", "far"]))
    light = scene_lights[draw(st.integers(0, len(scene_lights) - 1))]
    v = np.array([draw(f32(-10, 10)) for _ in range(3)])
    normal = draw(unit_vector) * draw(st.sampled_from([1.0, 1.0, 0.5, 2.0]))
    point = _light_point(light)
    if kind == "near-light" and point is not None:
        v = point + draw(unit_vector) * draw(st.sampled_from([1e-6, 1e-3, 0.1, 1.0]))
    elif kind == "far":
        v = draw(unit_vector) * draw(st.sampled_from([1e3, 1e5, 1e6]))
    elif kind == "cone" and point is not None and light.spot_cutoff != 180.0:
        axis = light.spot_direction / np.linalg.norm(light.spot_direction)
        side = _perpendicular(axis, draw(unit_vector))
        angle = math.radians(light.spot_cutoff) + draw(TINY)
        v = point + draw(st.sampled_from([0.5, 3.0])) * (math.cos(angle) * axis + math.sin(angle) * side)
    if kind == "grazing":
        vp = _direction_to_light(light, v)
        normal = (_perpendicular(vp, normal) + draw(TINY) * vp) * np.linalg.norm(normal)
    w = draw(st.sampled_from([1.0, 1.0, 2.0]))
    return np.array([*(v * w), w]), normal


@st.composite
def scenes(draw: st.DrawFn) -> Scene:
    scene_lights = draw(st.lists(lights(), min_size=1, max_size=8))
    model = LightModel(ambient=draw(colour), local_viewer=draw(st.booleans()), two_side=draw(st.booleans()),
                       color_control=draw(st.sampled_from([enums.GL_SINGLE_COLOR,
                                                           enums.GL_SEPARATE_SPECULAR_COLOR])))
    geometry = draw(st.lists(vertex(scene_lights), min_size=1, max_size=4))
    return Scene(scene_lights, model, draw(materials()), draw(materials()),
                 np.array([g[0] for g in geometry]), np.array([g[1] for g in geometry]),
                 draw(st.integers(0, 2**32 - 1)))


FAST = settings(max_examples=FAST_EXAMPLES, derandomize=True, deadline=None, database=None,
                # report_figures is function-scoped on purpose: it collects over all of a test's examples.
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                       HealthCheck.function_scoped_fixture])
#: The slow run in SLOW_SHARDS tests of fixed seeds, so ``pytest -m slow -n 2`` uses both cores.
SLOW_SHARDS = 4
SLOW = settings(FAST, max_examples=SLOW_EXAMPLES // SLOW_SHARDS, derandomize=False)


@FAST
@given(scenes())
def test_random_states_stay_in_bounds(scene: Scene) -> None:
    check_scene(scene)


def _slow_shard(shard: int) -> Callable[..., None]:
    @pytest.mark.slow
    @pytest.mark.skipif("'slow' not in config.getoption('markexpr')", reason="only under pytest -m slow")
    @SLOW
    @seed(shard)
    @given(scenes())
    def test(scene: Scene) -> None:
        check_scene(scene)
    return test


test_random_states_stay_in_bounds_slow_0 = _slow_shard(0)
test_random_states_stay_in_bounds_slow_1 = _slow_shard(1)
test_random_states_stay_in_bounds_slow_2 = _slow_shard(2)
test_random_states_stay_in_bounds_slow_3 = _slow_shard(3)


# --- explicit cases at the discontinuities ------------------------------------------------------

def ulps(x: float) -> list[float]:
    """x, and x moved 1 float32 ulp down and up."""
    x32 = np.float32(x)
    return [float(np.nextafter(x32, np.float32(-np.inf))), float(x32),
            float(np.nextafter(x32, np.float32(np.inf)))]


def one_light(light: Light, vertices: list[list[float]], normals: list[list[float]],
              shininess: float = 0.0, **model: object) -> Scene:
    """A white light and a white material, no ambient, one vertex per row."""
    material = Material(ambient=np.zeros(4), diffuse=np.array([0.5, 0.5, 0.5, 1.0]),
                        specular=np.ones(4), emission=np.zeros(4), shininess=shininess)
    return Scene([light], LightModel(ambient=np.zeros(4), **model), material, material,
                 np.array(vertices, dtype=np.float64), np.array(normals, dtype=np.float64))


def assert_covers_every_side(scene: Scene, reason: int) -> None:
    """Each vertex is flagged ``reason``, and its bound holds the exact value of *every* vertex of
    the scene (they straddle the discontinuity within 1 ulp, so any may be what a driver sees)."""
    check_scene(scene)
    lit = evaluate(scene, scene.front, scene.normals, np.float64)
    lo, hi = bounds(lit)
    assert np.all(lit.reasons & reason), lit.reasons
    for k in range(len(scene.vertices)):
        for zero_pow_zero in (1, 0):
            ref = exact(scene, scene.front, scene.normals, k, zero_pow_zero)
            value = np.array([float(c) for c in ref.primary + ref.secondary])
            assert np.all((lo <= value) & (value <= hi)), (k, value, lo, hi)


@pytest.mark.parametrize("shininess", [0.0, 1.0, 128.0])
@pytest.mark.parametrize("local_viewer", [False, True])
def test_specular_switch_covers_both_sides(shininess: float, local_viewer: bool) -> None:
    """n.VP = 0 exactly, and 1 ulp either side: L = (1, 0, 0), n = (t, 0, 1), so n.ĥ ~ 0.7 and
    the specular term jumps from 0 to 0.7^s (to 1 at s = 0) where n.VP crosses 0."""
    light = Light(specular=np.ones(4), diffuse=np.ones(4), position=np.array([1.0, 0.0, 0.0, 0.0]))
    scene = one_light(light, [[0.0, 0.0, -1.0, 1.0]] * 3, [[t, 0.0, 1.0] for t in ulps(0.0)],
                      shininess, local_viewer=local_viewer)
    assert_covers_every_side(scene, REASON_SPECULAR_SWITCH)


@pytest.mark.parametrize("cutoff, exponent", [(45.0, 0.0), (45.0, 128.0), (90.0, 1.0), (0.0, 2.0),
                                              (30.0, 5.0)])
def test_spot_cutoff_covers_both_sides(cutoff: float, exponent: float) -> None:
    """A spot at the origin pointing down -z; vertices on the cone (x = tan(cutoff), z = -1, exact
    for 0 and 45, rounded otherwise) and 1 ulp either side in x."""
    light = Light(ambient=np.ones(4), diffuse=np.ones(4), position=np.array([0.0, 0.0, 0.0, 1.0]),
                  spot_direction=np.array([0.0, 0.0, -1.0]), spot_cutoff=cutoff, spot_exponent=exponent)
    if cutoff == 90.0:
        vertices = [[1.0, 0.0, z, 1.0] for z in ulps(0.0)]
    else:
        vertices = [[x, 0.0, -1.0, 1.0] for x in ulps(math.tan(math.radians(cutoff)))]
    scene = one_light(light, vertices, [[0.0, 0.0, 1.0]] * 3)
    assert_covers_every_side(scene, REASON_CUTOFF)


def test_cutoff_90_exponent_0_behind_the_spot_is_zero_pow_zero() -> None:
    """Cutoff 90: behind the spot, (P V ⊙ s) clamps to 0 >= cos(90°) = 0, so the vertex is inside
    and spot = 0^0: 1 or 0 (the spec does not settle it).  The bound admits both."""
    light = Light(ambient=np.ones(4), position=np.array([0.0, 0.0, 0.0, 1.0]),
                  spot_direction=np.array([0.0, 0.0, -1.0]), spot_cutoff=90.0, spot_exponent=0.0)
    scene = one_light(light, [[0.0, 0.0, 1.0, 1.0]], [[0.0, 0.0, 1.0]])
    scene.front.ambient = np.array([0.5, 0.5, 0.5, 1.0])
    assert_covers_every_side(scene, REASON_ZERO_POW)
    lo, hi = bounds(evaluate(scene, scene.front, scene.normals, np.float64))
    assert lo[0, 0] <= 0.0 and hi[0, 0] >= 0.5


def test_a_black_specular_light_still_overflows_a_long_normal() -> None:
    """Light 7's defaults (directional along z, black colours) over a normal 1000 long (no
    GL_NORMALIZE) at shininess 128: the equation's specular term is 0 * (n.ĥ)^128, but float32
    makes (n.ĥ)^128 = 1000^128 inf, and inf * 0 is NaN (llvmpipe draws such a vertex white: random
    scene 25521).  Past §2.1.1's 2^32 the result is unspecified, so the vertex is UNDEFINED; with a
    unit normal, or the term out of reach (n.VP < 0, f = 0), it is not, and has no other reason."""
    scene = one_light(Light.default(7), [[0.0, 0.0, 0.0, 1.0]] * 3,
                      [[0.0, 600.0, 800.0], [0.0, 0.6, 0.8], [0.0, 600.0, -800.0]], shininess=128.0)
    scene.front.emission = np.array([0.25, 0.25, 0.25, 1.0])
    lit = evaluate(scene, scene.front, scene.normals, np.float64)
    assert lit.reasons.tolist() == [REASON_UNDEFINED, 0, 0]
    assert lit.primary_lo[0, :3].tolist() == [0.0] * 3 and lit.primary_hi[0, :3].tolist() == [1.0] * 3
    assert lit.primary[1:, :3].tolist() == [[0.25] * 3] * 2     # e_cm only: the light is black
    check_scene(scene)


@pytest.mark.parametrize("target", [0.0, 1.0])
def test_clamping_edges(target: float) -> None:
    """The sum exactly at a clamping edge (0 or 1), and 1 ulp either side of it: emission
    target - 0.5 plus a diffuse term of 0.5 (n = VP)."""
    light = Light(diffuse=np.ones(4), position=np.array([0.0, 0.0, 1.0, 0.0]))
    scene = one_light(light, [[0.0, 0.0, 0.0, 1.0]], [[0.0, 0.0, 1.0]])
    for emission in ulps(target - 0.5):
        scene.front = replace(scene.front, emission=np.array([emission] * 3 + [0.0]))
        scene.back = scene.front
        check_scene(scene)
        lit = evaluate(scene, scene.front, scene.normals, np.float64)
        assert lit.primary_lo[0, 0] <= target <= lit.primary_hi[0, 0]
        assert lit.reasons[0] == 0


# --- undefined inputs ---------------------------------------------------------------------------

def _white_spot() -> Light:
    return Light(ambient=np.ones(4), diffuse=np.ones(4), specular=np.ones(4),
                 position=np.array([0.0, 0.0, 1.0, 1.0]), spot_direction=np.array([0.0, 0.0, -1.0]),
                 spot_cutoff=60.0, spot_exponent=2.0, attenuation=np.array([1.0, 0.5, 0.25]))


UNDEFINED = {
    # GL_NORMALIZE of a zero normal divides by zero (§2.11.3): matrix.normal_rows gives NaN.
    "zero normal under GL_NORMALIZE": lambda s: replace(s, normals=np.full((1, 3), np.nan)),
    "light at the vertex": lambda s: replace(s, vertices=np.array([[0.0, 0.0, 1.0, 1.0]])),
    "all attenuation zero": lambda s: replace(s, lights=[replace(s.lights[0], attenuation=np.zeros(3))]),
    "NaN vertex": lambda s: replace(s, vertices=np.array([[np.nan, 0.0, 0.0, 1.0]])),
    "Inf vertex": lambda s: replace(s, vertices=np.array([[np.inf, 0.0, 0.0, 1.0]])),
    "Inf normal": lambda s: replace(s, normals=np.array([[0.0, np.inf, 1.0]])),
    "NaN light position": lambda s: replace(s, lights=[replace(s.lights[0], position=np.array([np.nan, 0, 1, 1]))]),
    "Inf light colour": lambda s: replace(s, lights=[replace(s.lights[0], diffuse=np.array([np.inf, 1, 1, 1]))]),
    "NaN material": lambda s: replace(s, front=replace(s.front, emission=np.array([np.nan, 0, 0, 1]))),
    "NaN spot direction": lambda s: replace(s, lights=[replace(s.lights[0], spot_direction=np.array([np.nan, 0, -1]))]),
    "vertex at the eye, local viewer": lambda s: replace(s, vertices=np.array([[0.0, 0.0, 0.0, 1.0]]),
                                                         model=replace(s.model, local_viewer=True)),
}


@pytest.mark.parametrize("name", sorted(UNDEFINED))
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_undefined_inputs_are_flagged_and_finite(name: str, dtype: type) -> None:
    base = one_light(_white_spot(), [[0.0, 0.0, -1.0, 1.0]], [[0.0, 0.0, 1.0]], shininess=8.0)
    scene = UNDEFINED[name](base)
    assert check_defined(base) == 0
    lit = evaluate(scene, scene.front, scene.normals, dtype)
    assert lit.reasons[0] & REASON_UNDEFINED
    for values in (lit.primary, lit.secondary, *bounds(lit)):
        assert np.all(np.isfinite(values))
    assert np.all(lit.primary_lo[0, :3] == 0.0) and np.all(lit.primary_hi[0, :3] == 1.0)


def check_defined(scene: Scene) -> int:
    """The base scene of the undefined cases is itself defined and within bounds (its reasons)."""
    check_scene(scene)
    return int(evaluate(scene, scene.front, scene.normals, np.float64).reasons[0])


# --- regressions --------------------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(bounds_regressions.CASES))
def test_regression(name: str) -> None:
    lights, model, material, vertices, normals = bounds_regressions.CASES[name]()
    check_scene(Scene(lights, model, material, material, vertices, normals))


def test_light_near_a_far_vertex_is_ill_conditioned() -> None:
    lights, model, material, vertices, normals = bounds_regressions.light_near_a_far_vertex()
    scene = Scene(lights, model, material, material, vertices, normals)
    assert evaluate(scene, material, normals, np.float64).reasons[0] == REASON_CONDITION


def _power_reducing_to_one_two(x: np.float32, y: float) -> mpmath.mpf:
    """x^y as an implementation whose log2 reduces x = m 2^k with m in [1, 2) computes it: log2 m
    correctly rounded to float32, k + log2 m and y log2 x each rounded to float32, then 2^t exact."""
    m, k = np.frexp(np.float64(x))                 # x = m 2^k, m in [1/2, 1): as [1, 2) it is 2m, k - 1
    log2_m = np.float32(mpmath.log(mpmath.mpf(float(2 * m)), 2))
    log2_x = np.float32(np.float32(k - 1) + log2_m)
    return mpmath.power(2, mpmath.mpf(float(np.float32(np.float32(y) * log2_x))))


def test_power_bound_holds_a_log2_that_reduces_to_one_two() -> None:
    """Just below 1 (n . h near a highlight), k + log2 m cancels: such a log2 is accurate to a few
    ulps of 1, not of log2 x, and at shininess 128 its power errs past the relative part of the
    bound (2^-20 + 2^-21 |y log2 x|); the absolute part (2^-22 |y|) holds it (50-digit exact x^y)."""
    from glfixed_ref.evaluate import POW_EPS_EXP, POW_EPS_LOG, power_interval

    mpmath.mp.dps = 50
    beyond_relative = 0
    for steps in (1, 2, 3, 5, 7, 11, 100, 1000, 12345):
        x = np.float32(1.0 - steps * 2.0**-24)
        for y in (1.0, 20.0, 64.0, 128.0):
            exact = mpmath.power(mpmath.mpf(float(x)), y)
            got = _power_reducing_to_one_two(x, y)
            lo, hi = power_interval(np.array([float(x)]), np.array([float(x)]), y)
            assert lo[0] <= got <= hi[0], (steps, y)
            relative = abs(got / exact - 1)
            beyond_relative += relative > POW_EPS_EXP + POW_EPS_LOG * abs(y * math.log2(float(x)))
    assert beyond_relative > 0      # the case the absolute part is there for


def test_unit_error_bounds_the_turn_of_a_moved_vector() -> None:
    """|unit(v + d) - unit(v)| <= unit_error(|d|, |v|): worked by hand for |v| = 1, |d| = 0.6
    (r / sqrt(1 - r²) = 0.6 / 0.8 = 0.75; the worst move, across v at the tangent, turns it by
    2 sin(asin(0.6) / 2) = 0.632), and for 20,000 random moves up to the bound, a few near r = 1."""
    from glfixed_ref.evaluate import unit_error

    assert unit_error(np.array(0.6), np.array(1.0)) == pytest.approx(0.75, rel=1e-15)
    assert unit_error(np.array(1.0), np.array(1.0)) == np.inf
    rng = np.random.default_rng(9)
    v = rng.normal(size=(20_000, 3)) * rng.choice([1e-3, 1.0, 2.0, 1e4], size=(20_000, 1))
    length = np.linalg.norm(v, axis=1)
    r = rng.choice([1e-7, 1e-3, 0.3, 0.9, 0.999], size=20_000)
    d = rng.normal(size=(20_000, 3))
    d *= (r * length * rng.uniform(0, 1, size=20_000) ** 0.1 / np.linalg.norm(d, axis=1))[:, None]
    moved = v + d
    turn = np.linalg.norm(moved / np.linalg.norm(moved, axis=1)[:, None] - v / length[:, None], axis=1)
    assert np.all(turn <= unit_error(np.linalg.norm(d, axis=1), length) + 1e-15)   # float64 rounding of turn
    tangent = 2 * np.sin(np.arcsin(0.6) / 2)
    assert tangent == pytest.approx(0.632455532, rel=1e-9) and tangent < 0.75


def _both_engines_of_the_bounds(scene: Scene) -> None:
    """The lighting bounds and reasons of ``scene`` by numba's engine (``bounds_kernel``) and by
    numpy's (``_Bounds``), each face: bitwise the same."""
    pytest.importorskip("numba")
    from glfixed_ref import evaluate as evaluate_module

    for material, normals in scene.faces():
        with_kernel = evaluate(scene, material, normals, np.float64)
        original = evaluate_module.numba_imports
        evaluate_module.numba_imports = lambda: False      # type: ignore[assignment]
        try:
            with_numpy = evaluate(scene, material, normals, np.float64)
        finally:
            evaluate_module.numba_imports = original        # type: ignore[assignment]
        for name in ("primary_lo", "primary_hi", "secondary_lo", "secondary_hi", "reasons"):
            a, b = getattr(with_numpy, name), getattr(with_kernel, name)
            assert a.dtype == b.dtype and np.array_equal(a.view(np.uint8), b.view(np.uint8)), name


@FAST
@given(scenes())
def test_the_bounds_kernel_is_the_numpy_bounds(scene: Scene) -> None:
    _both_engines_of_the_bounds(scene)


@pytest.mark.parametrize("name", sorted(bounds_regressions.CASES))
def test_the_bounds_kernel_is_the_numpy_bounds_on_the_regressions(name: str) -> None:
    lights, model, material, vertices, normals = bounds_regressions.CASES[name]()
    _both_engines_of_the_bounds(Scene(lights, model, material, material, vertices, normals))


def test_the_bounds_kernels_power_test_is_the_powers() -> None:
    """``bounds_kernel._power_over`` (x^y > 2^32 without the power where it cannot be) answers as
    np.power(x, y) > 2^32 does: lengths of normals near 1 and far from it, exponents from 0 to
    128 and beyond, zeros, NaN, infinities and negative values."""
    pytest.importorskip("numba")
    from glfixed_ref import bounds_kernel

    rng = np.random.default_rng(5)
    special = [0.0, -0.0, 1.0, 1.0 + 2.0**-10, 1.19, 1.2, 2.0, 1e3, -2.0, -1e3, np.inf, -np.inf, np.nan, 1e-300]
    xs = np.concatenate([special, rng.uniform(0, 3, 3000), 10.0 ** rng.uniform(-5, 5, 3000)])
    ys = np.concatenate([[0.0, 1.0, 4.0, 30.0, 128.0, 1e4, -1.0, -30.0, np.inf, np.nan], rng.uniform(0, 128, 40)])
    with np.errstate(all="ignore"):
        for y in ys:
            expected = np.power(xs, y) > 2.0**32
            got = np.array([bounds_kernel._power_over(x, y, 2.0**32) for x in xs])
            assert np.array_equal(got, expected), y
