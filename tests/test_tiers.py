"""Precision tiers (``glfixed_ref/tiers.py``) on both engines (numpy, and numba's kernel in
``glfixed_ref/compiled.py``), the plan's specialization and cache (``glfixed_ref/plan.py``) and
chunked evaluation (``evaluate.light_vertices``).

Each tier's stated error bound is checked against the float64 reference on seeded random states
and on hard ones (exponents up to 128, vertices at a spot cone's edge): the float32 tier inside
the model's float32 bound, the fast tier inside that bound widened by its x^y's error
(``compiled.py``'s docstring); speed is the benchmark's business (``conformance bench``), never
asserted here.
"""

from __future__ import annotations

import math
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from glfixed_ref import Context, enums
from glfixed_ref.evaluate import REASON_CUTOFF, REASON_UNDEFINED, Lit, MaterialArrays, light_vertices
from glfixed_ref.plan import make_plan
from glfixed_ref.state import Light, LightModel
from glfixed_ref.tiers import ENGINES, FAST_POWER_ERROR, TIERS, engine, numba_imports, tier_of

STATES = 40
VERTICES = 400


def random_state(seed: int) -> tuple[list[Light], list[bool], LightModel, np.ndarray, np.ndarray, MaterialArrays]:
    """8 lights (about 5 enabled) of every kind, a light model, and VERTICES vertices in front of
    the viewer with unit normals and per-vertex materials, all from ``seed``."""
    rng = np.random.default_rng(seed)
    lights, enabled = [], []
    for index in range(8):
        light = Light.default(index)
        light.ambient = np.append(rng.uniform(0, 0.3, 3), 1.0)
        light.diffuse = np.append(rng.uniform(0, 1, 3) * (rng.random() < 0.9), 1.0)
        light.specular = np.append(rng.uniform(0, 1, 3) * (rng.random() < 0.8), 1.0)
        kind = rng.integers(3)
        if kind == 0:
            light.position = np.append(rng.standard_normal(3), 0.0)
        else:
            light.position = np.array([*rng.uniform(-1, 1, 2), rng.uniform(0.5, 2.5), 1.0])
            if rng.random() < 0.7:
                light.attenuation = np.array([rng.uniform(0.5, 1.5), rng.uniform(0, 0.5), rng.uniform(0, 0.3)])
        if kind == 2:
            light.spot_direction = np.array([*rng.uniform(-0.3, 0.3, 2), -1.0])
            light.spot_cutoff = float(rng.uniform(20, 90))
            light.spot_exponent = float(rng.choice([0.0, rng.uniform(0, 64)]))
        lights.append(light)
        enabled.append(bool(rng.random() < 0.65))
    model = LightModel()
    model.local_viewer = bool(rng.random() < 0.4)
    model.color_control = (enums.GL_SEPARATE_SPECULAR_COLOR if rng.random() < 0.3 else enums.GL_SINGLE_COLOR)
    eye = np.hstack([rng.uniform(-1, 1, (VERTICES, 2)), rng.uniform(-4, -1, (VERTICES, 1)),
                     np.ones((VERTICES, 1))])
    normal = rng.standard_normal((VERTICES, 3))
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    colours = [_f32(rng.uniform(0, 1, (VERTICES, 4)) * scale) for scale in (0.3, 0.8, 0.8, 0.1)]
    material = MaterialArrays(*colours, shininess=rng.choice([0.0, 1.0, 10.0, 50.0, 128.0], VERTICES))
    for light in lights:      # GL stores what glLight and glMaterial take as float32
        for name in ("ambient", "diffuse", "specular", "position", "spot_direction", "attenuation"):
            setattr(light, name, _f32(getattr(light, name)))
        light.spot_exponent, light.spot_cutoff = (float(_f32(light.spot_exponent)), float(_f32(light.spot_cutoff)))
    return lights, enabled, model, _f32(eye), _f32(normal), material


def hard_state(seed: int) -> tuple[list[Light], list[bool], LightModel, np.ndarray, np.ndarray, MaterialArrays]:
    """8 spot lights with exponents from 32 to 128 and cutoffs from 5 to 90 degrees, shininess
    from 64 to 128, and VERTICES vertices each 10^-6 to 10^-2 radians inside or outside one
    light's cone, with a normal near that light's half vector (bright, steep highlights)."""
    rng = np.random.default_rng(1000 + seed)
    lights = []
    for index in range(8):
        light = Light.default(index)
        light.ambient = np.append(rng.uniform(0, 0.2, 3), 1.0)
        light.diffuse = np.append(rng.uniform(0, 1, 3), 1.0)
        light.specular = np.append(rng.uniform(0, 1, 3), 1.0)
        light.position = np.array([*rng.uniform(-1, 1, 2), rng.uniform(0.5, 2.5), 1.0])
        axis = np.array([*rng.uniform(-0.3, 0.3, 2), -1.0])
        light.spot_direction = axis / np.linalg.norm(axis)
        light.spot_cutoff = float(rng.uniform(5, 90))
        light.spot_exponent = float(rng.choice([128.0, 100.0, rng.uniform(32, 128)]))
        if rng.random() < 0.7:
            light.attenuation = np.array([rng.uniform(0.5, 1.5), rng.uniform(0, 0.5), rng.uniform(0, 0.3)])
        lights.append(light)
    model = LightModel()
    model.local_viewer = bool(rng.random() < 0.4)
    model.color_control = (enums.GL_SEPARATE_SPECULAR_COLOR if rng.random() < 0.3 else enums.GL_SINGLE_COLOR)
    eye, normal = np.ones((VERTICES, 4)), np.zeros((VERTICES, 3))
    for k in range(VERTICES):
        light = lights[rng.integers(8)]
        side = np.cross(light.spot_direction, rng.standard_normal(3))
        side /= np.linalg.norm(side)
        angle = math.radians(light.spot_cutoff) + rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-6, -2)
        eye[k, :3] = light.position[:3] + rng.uniform(0.5, 3) * (math.cos(angle) * light.spot_direction
                                                                 + math.sin(angle) * side)
        vp = (light.position[:3] - eye[k, :3]) / np.linalg.norm(light.position[:3] - eye[k, :3])
        viewer = -eye[k, :3] / np.linalg.norm(eye[k, :3]) if model.local_viewer else np.array([0.0, 0.0, 1.0])
        h = (vp + viewer) / np.linalg.norm(vp + viewer) + rng.normal(0, 0.05, 3)
        normal[k] = h / np.linalg.norm(h)
    colours = [_f32(rng.uniform(0, 1, (VERTICES, 4)) * scale) for scale in (0.3, 0.8, 0.8, 0.1)]
    material = MaterialArrays(*colours, shininess=_f32(rng.choice([64.0, 100.0, 127.5, 128.0], VERTICES)))
    for light in lights:
        for name in ("ambient", "diffuse", "specular", "position", "spot_direction", "attenuation"):
            setattr(light, name, _f32(getattr(light, name)))
        light.spot_exponent, light.spot_cutoff = (float(_f32(light.spot_exponent)), float(_f32(light.spot_cutoff)))
    return lights, [True] * 8, model, _f32(eye), _f32(normal), material


def _f32(a: np.ndarray | float) -> np.ndarray:
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def lit_state(seed: int, tier: str, **options: object) -> Lit:
    lights, enabled, model, eye, normal, material = random_state(seed)
    return light_vertices(make_plan(lights, enabled, model), eye, normal, material, tier=tier, **options)


def needs(engine_name: str) -> str:
    """``engine_name``, skipping the test where it is numba and numba is missing."""
    if engine_name == "numba":
        pytest.importorskip("numba")
    return engine_name


def colours(lit: Lit) -> np.ndarray:
    return np.hstack([lit.primary, lit.secondary])


#: A state: lights, enabled, light model, eye (N, 4), normals (N, 3), material.
State = tuple[list[Light], list[bool], LightModel, np.ndarray, np.ndarray, MaterialArrays]


def fast_widening(ref: Lit, lights: list[Light], material: MaterialArrays) -> np.ndarray:
    """(N, 8) P of compiled.py's docstring for each channel of primary and secondary: how far the
    fast tier's x^y may take a colour outside the float32 bound, (a + b / (e ln 2)) W with
    W = |e_cm| + |a_cm a_cs| + sum_i att_i (|a_cm a_cli| + |(n.VP_i) d_cm d_cli| + 2 |s_cm s_cli|),
    from float64's terms (``ref``, lit with terms=True); 0 for alpha, which has no power."""
    a, b = FAST_POWER_ERROR
    w = np.abs(ref.emission) + np.abs(ref.scene_ambient)
    for term in ref.terms:
        specular = np.abs(np.asarray(material.specular) * lights[term.index].specular)
        w = w + term.attenuation[:, None] * (np.abs(term.ambient) + np.abs(term.diffuse) + 2 * specular)
    w[:, 3] = 0
    widening = (a + b / (math.e * math.log(2))) * w
    return np.hstack([widening, widening])


def evaluated(tier: str, state: State, **options: object) -> tuple[Lit, Lit, np.ndarray]:
    """(float64 with bounds and terms, ``tier`` without bounds, how far ``tier`` may go outside
    the bounds: 0 for float32, ``fast_widening`` for fast) for one state."""
    lights, enabled, model, eye, normal, material = state
    plan = make_plan(lights, enabled, model)
    ref = light_vertices(plan, eye, normal, material, terms=True)
    lit = light_vertices(plan, eye, normal, material, tier=tier, bounds=False, **options)
    widening = np.zeros((len(eye), 8)) if TIERS[tier].exact else fast_widening(ref, lights, material)
    return ref, lit, widening


def assert_within_stated_error(tier: str, checks: list[tuple[Lit, Lit, np.ndarray]]) -> None:
    """Each (float64, tier, widening) of ``evaluated``: every colour of the tier inside the
    float64 bound widened by ``widening``, and within the tier's stated error of the float64
    colours where no REASON_* flag is set."""
    worst = 0.0
    for seed, (ref, lit, widening) in enumerate(checks):
        got = colours(lit)
        lo = np.hstack([ref.primary_lo, ref.secondary_lo]) - widening
        hi = np.hstack([ref.primary_hi, ref.secondary_hi]) + widening
        outside = (got < lo) | (got > hi)
        assert not outside.any(), (f"{tier}, state {seed}: a colour outside its bound at (vertex, channel) "
                                   f"{tuple(np.argwhere(outside)[0])}")
        generic = ref.reasons == 0
        err = np.abs(got - colours(ref))[generic] * 255
        worst = max(worst, float(err.max(initial=0.0)))
    assert worst <= TIERS[tier].max_error_lsb, f"{tier}: {worst:.4f} LSB over its stated {TIERS[tier].max_error_lsb}"


@pytest.mark.parametrize("engine_name", ENGINES)
@pytest.mark.parametrize("tier", ["float32", "fast"])
def test_tier_within_its_stated_error_and_the_bounds(tier: str, engine_name: str) -> None:
    needs(engine_name)
    assert_within_stated_error(tier, [evaluated(tier, random_state(seed), engine=engine_name)
                                      for seed in range(STATES)])


@pytest.mark.parametrize("engine_name", ENGINES)
@pytest.mark.parametrize("tier", ["float32", "fast"])
def test_tier_within_its_stated_error_on_hard_states(tier: str, engine_name: str) -> None:
    """Spot exponents and shininess up to 128 and vertices at a cone's edge (``hard_state``)."""
    needs(engine_name)
    assert_within_stated_error(tier, [evaluated(tier, hard_state(seed), engine=engine_name)
                                      for seed in range(STATES // 4)])


def test_hard_states_are_hard() -> None:
    """The hard states put vertices on both sides of a cone, some flagged REASON_CUTOFF, and lit
    by a steep highlight."""
    flagged = inside = 0
    brightest = 0.0
    for seed in range(STATES // 4):
        ref = evaluated("float32", hard_state(seed))[0]
        flagged += int(np.count_nonzero(ref.reasons & REASON_CUTOFF))
        inside += sum(int(np.count_nonzero(term.spot > 0)) for term in ref.terms)
        brightest = max(brightest, max(float(term.specular.max()) for term in ref.terms))
    assert flagged > 0 and inside > 0 and brightest > 0.5


def test_random_states_cover_every_program_shape() -> None:
    """The states above hold every factor and term the numba kernel branches on."""
    shapes: set[str] = set()
    for seed in range(STATES):
        lights, enabled, model, *_ = random_state(seed)
        program = make_plan(lights, enabled, model).program
        shapes |= {name for light in program.lights for name in
                   ("positional", "spot", "attenuated", "ambient", "diffuse", "specular")
                   if getattr(light, name)}
        shapes |= {"directional" for light in program.lights if not light.positional}
        shapes |= {"no diffuse" for light in program.lights if not light.diffuse}
        shapes |= {"no specular" for light in program.lights if not light.specular}
        shapes |= {"positional, not attenuated" for light in program.lights
                   if light.positional and not light.attenuated}
        shapes |= {name for name, on in (("local viewer", program.local_viewer),
                                          ("infinite viewer", not program.local_viewer),
                                          ("separate specular", program.separate_specular),
                                          ("single colour", not program.separate_specular)) if on}
    assert shapes == {"positional", "spot", "attenuated", "ambient", "diffuse", "specular", "directional",
                      "no diffuse", "no specular", "positional, not attenuated", "local viewer",
                      "infinite viewer", "separate specular", "single colour"}


@pytest.mark.parametrize("tier", ["float32", "fast"])
def test_numba_engine_with_one_material_and_with_no_light(tier: str) -> None:
    """The kernel's other inputs: one material for every vertex (broadcast views, as the bench and
    glMaterial outside glBegin give), float32 vertices (as the bench gives), and a Program with no
    light (emission and ambient only)."""
    needs("numba")
    states = []
    for seed in range(STATES // 4):
        lights, enabled, model, eye, normal, material = random_state(seed)
        one = MaterialArrays(*(np.broadcast_to(a[:1], a.shape) for a in
                               (material.ambient, material.diffuse, material.specular, material.emission,
                                material.shininess)))
        for on in (enabled, [False] * 8):
            for points, normals in ((eye, normal), (eye.astype(np.float32), normal.astype(np.float32))):
                states.append(evaluated(tier, (lights, on, model, points, normals, one), engine="numba"))
    assert_within_stated_error(tier, states)


@pytest.mark.parametrize("tier", ["float32", "fast"])
def test_numba_engine_bounds_and_reasons_are_the_numpy_engines(tier: str) -> None:
    """With bounds, the numba engine's [lo, hi] and REASON_* flags are those of the numpy engine
    (the bounds are the tier's float32 bounds, computed in float64), chunked or not, a vertex with
    a NaN normal included."""
    needs("numba")
    for seed in range(4):
        lights, enabled, model, eye, normal, material = random_state(seed)
        normal = normal.copy()
        normal[5] = np.nan
        plan = make_plan(lights, enabled, model)
        numpy_lit = light_vertices(plan, eye, normal, material, tier=tier, engine="numpy")
        for chunk in (37, 1 << 16):
            got = light_vertices(plan, eye, normal, material, tier=tier, chunk=chunk, engine="numba")
            for name in ("primary_lo", "primary_hi", "secondary_lo", "secondary_hi", "reasons"):
                assert np.array_equal(getattr(got, name), getattr(numpy_lit, name)), (seed, chunk, name)
            assert got.reasons[5] & REASON_UNDEFINED
            assert np.all(np.isfinite(colours(got))) and np.all((colours(got) >= 0) & (colours(got) <= 1))


@pytest.mark.parametrize("tier", ["float32", "fast"])
def test_numba_engine_does_not_depend_on_the_split(tier: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """The kernel's colours are the same however the vertices are split: over threads, and into
    kernel calls (material chunks, the float32 inputs' parts); each vertex is lit on its own."""
    needs("numba")
    from glfixed_ref import compiled

    lights, enabled, model, eye, normal, material = random_state(3)
    plan = make_plan(lights, enabled, model)
    whole = light_vertices(plan, eye, normal, material, tier=tier, bounds=False, engine="numba")
    monkeypatch.setattr(compiled, "THREAD_MINIMUM", 1)
    monkeypatch.setattr(compiled, "MATERIAL_CHUNK", 37)
    split = light_vertices(plan, eye, normal, material, tier=tier, bounds=False, engine="numba")
    assert np.array_equal(colours(whole), colours(split))
    one_material = material.take(np.zeros(len(eye), np.int64))      # the first vertex's, for all
    whole_one = light_vertices(plan, eye, normal, one_material, tier=tier, bounds=False, engine="numba")
    monkeypatch.setattr(compiled, "INPUT_ROWS", 5)      # kernel calls of 5 vertices, in each material chunk
    split = light_vertices(plan, eye, normal, material, tier=tier, bounds=False, engine="numba")
    assert np.array_equal(colours(whole), colours(split))
    split = light_vertices(plan, eye, normal, one_material, tier=tier, bounds=False, engine="numba")
    assert np.array_equal(colours(whole_one), colours(split))


def test_the_kernels_eye_points_are_the_float64_points_rounded() -> None:
    """The float32 eye points the kernel takes (``compiled._eye32``, one numba pass) are the
    float64 points (x, y, z)/w of ``evaluate._points`` rounded once, w 1, bitwise: w of 0, -0 and
    NaN, infinite and huge coordinates, and integer eye coordinates (taken as float64)."""
    needs("numba")
    from glfixed_ref import compiled
    from glfixed_ref.evaluate import _points

    rng = np.random.default_rng(7)
    eye = np.vstack([rng.normal(scale=3, size=(300, 4)), [[1, 2, 3, 0], [1, -2, 0, -0.0], [np.nan, 1, 1, 1],
                                                          [1, 1, 1, np.nan], [np.inf, 1, 1, 2], [1e300, 1e-300, 3, 1e-20]]])
    for given in (eye, np.rint(eye[:300] * 100).astype(np.int64)):
        with np.errstate(over="ignore"):
            expected = np.hstack([_points(np.asarray(given, np.float64)), np.ones((len(given), 1))]).astype(np.float32)
        assert np.array_equal(compiled._eye32(given).view(np.uint32), expected.view(np.uint32))


def test_terms_run_on_numpy() -> None:
    """The kernel keeps no per-light terms: asked for them, a tier runs on the numpy engine (by
    default, and engine="numba" says so), whose terms sum to its colours."""
    assert engine(TIERS["float32"], terms=True) == "numpy"
    for seed in range(2):
        default, f32 = lit_state(seed, "float32", terms=True), lit_state(seed, "float32", terms=True, engine="numpy")
        assert np.array_equal(colours(default), colours(f32))
        for a, b in zip(default.terms, f32.terms):
            assert np.array_equal(a.diffuse, b.diffuse) and np.array_equal(a.spot, b.spot)
    with pytest.raises(ValueError, match="engine='numpy'"):
        lit_state(0, "float32", terms=True, engine="numba")
    with pytest.raises(ValueError, match="engine='numpy'"):
        lit_state(0, "float64", engine="numba")
    with pytest.raises(ValueError, match="numba, numpy"):
        lit_state(0, "float32", engine="cuda")


def test_the_model_imports_without_numba() -> None:
    """numba is optional (the extra glfixed[fast]): the model runs without it, every tier on the numpy
    engine (tests/test_without_numba.py goes further)."""
    script = ("import sys; sys.modules['numba'] = None; import numpy as np; import glfixed_ref; "
              "from glfixed_ref.tiers import TIERS, engine; from glfixed_ref.evaluate import MaterialArrays, "
              "light_vertices; from glfixed_ref.plan import make_plan; from glfixed_ref.state import Light, "
              "LightModel; plan = make_plan([Light.default(0)], [True], LightModel()); "
              "m = MaterialArrays(*[np.full((1, 4), 0.5)] * 4, shininess=np.full(1, 10.0)); "
              "lit = light_vertices(plan, np.array([[0.0, 0, -1, 1]]), np.array([[0.0, 0, 1]]), m, tier='fast'); "
              "print(engine(TIERS['float32']), engine(TIERS['fast']), lit.primary.dtype)")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=False,
                          cwd=Path(__file__).resolve().parent.parent)
    assert done.returncode == 0 and done.stdout.split() == ["numpy", "numpy", "float32"], done.stderr


def test_numba_engine_without_numba_names_the_install(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fault injection: numba made unimportable (``sys.modules["numba"] = None``, the engine's
    module unloaded): the default engine falls back to numpy, and asking for numba names the
    install."""
    import glfixed_ref

    numba_imports.cache_clear()
    monkeypatch.setitem(sys.modules, "numba", None)
    monkeypatch.delitem(sys.modules, "glfixed_ref.compiled", raising=False)
    if "compiled" in vars(glfixed_ref):    # hasattr would import it (the package's lazy __getattr__)
        monkeypatch.delattr(glfixed_ref, "compiled")
    try:
        assert engine(TIERS["float32"]) == "numpy"
        with pytest.raises(ImportError, match=r"pip install 'glfixed\[fast\]'"):
            lit_state(0, "float32", bounds=False, engine="numba")
    finally:
        numba_imports.cache_clear()


def test_fast_tier_states_under_half_an_lsb() -> None:
    assert TIERS["fast"].max_error_lsb < 0.5
    assert TIERS["float32"].max_error_lsb <= 0.05


def test_fast_tier_statement_follows_from_its_power_error() -> None:
    """compiled.py's arithmetic: for up to 8 lights with colours in [0, 1] and att <= 1, W <= 34,
    and P = (a + b / (e ln 2)) W plus the generic width 2^-13 of the float32 bound is within the
    fast tier's stated error."""
    a, b = FAST_POWER_ERROR
    widening = (a + b / (math.e * math.log(2))) * (1 + 1 + 8 * (1 + 1 + 2))
    assert (widening + 2.0**-13) * 255 <= TIERS["fast"].max_error_lsb


def test_float64_tier_is_the_dtype_default() -> None:
    for seed in range(3):
        a, b = lit_state(seed, "float64"), lit_state(seed, np.float64)   # type: ignore[arg-type]
        assert np.array_equal(colours(a), colours(b))


@pytest.mark.parametrize("tier", ["float64", "float32", "fast"])
def test_chunked_evaluation_is_identical(tier: str) -> None:
    for seed in range(4):
        whole = lit_state(seed, tier, terms=True)
        chunked = lit_state(seed, tier, terms=True, chunk=37)
        for name in ("primary", "secondary", "primary_lo", "primary_hi", "secondary_lo", "secondary_hi",
                     "reasons", "emission", "scene_ambient"):
            assert np.array_equal(getattr(whole, name), getattr(chunked, name)), name
        for a, b in zip(whole.terms, chunked.terms):
            for name in ("attenuation", "spot", "ambient", "diffuse", "specular"):
                assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_chunk_must_be_positive() -> None:
    with pytest.raises(ValueError, match="chunk"):
        lit_state(0, "float64", chunk=0)


def _eight_lights() -> list[Light]:
    lights = [Light.default(i) for i in range(8)]
    for light in lights:
        light.diffuse = np.array([0.5, 0.4, 0.3, 1.0])
        light.specular = np.array([0.2, 0.2, 0.2, 1.0])
        light.position = np.array([0.5, 0.5, 1.0, 1.0])
        light.attenuation = np.array([1.0, 0.1, 0.0])
        light.spot_cutoff = 60.0
    return lights


def test_changing_a_colour_keeps_the_program() -> None:
    lights, model = _eight_lights(), LightModel()
    enabled = [True, True] + [False] * 6
    first = make_plan(lights, enabled, model)
    lights[1].diffuse = np.array([0.9, 0.1, 0.1, 1.0])
    second = make_plan(lights, enabled, model)
    assert second.program is first.program
    assert np.array_equal(second.lights[1].diffuse, [0.9, 0.1, 0.1, 1.0])


def test_enabling_a_light_or_a_zero_colour_changes_the_program() -> None:
    lights, model = _eight_lights(), LightModel()
    one = make_plan(lights, [True] + [False] * 7, model).program
    two = make_plan(lights, [True, True] + [False] * 6, model).program
    assert two is not one and len(two.lights) == 2
    lights[0].ambient = np.array([0.1, 0.0, 0.0, 1.0])        # was black: a new term
    assert make_plan(lights, [True] + [False] * 7, model).program is not one


def test_specialization_evaluates_fewer_terms() -> None:
    lights, model = _eight_lights(), LightModel()
    enabled = [True] + [False] * 7
    special = make_plan(lights, enabled, model)
    full = make_plan(lights, enabled, model, specialize=False)
    assert len(special.program.lights) == 1 and len(full.program.lights) == 8
    # light 0: positional spot with attenuation, no ambient (black): 1 + 5 factors and terms.
    assert special.program.terms == 6
    assert full.program.terms == 8 * 7
    # What costs nothing: a directional light (no distance, no attenuation), cutoff 180, attenuation (1, 0, 0).
    lights[0].position = np.array([0.0, 0.0, 1.0, 0.0])
    lights[0].spot_cutoff = 180.0
    light = make_plan(lights, enabled, model).program.lights[0]
    assert (light.positional, light.spot, light.attenuated, light.ambient) == (False, False, False, False)
    assert make_plan(lights, enabled, model).program.terms == 3


def test_specialized_and_full_programs_light_alike() -> None:
    lights, _, model, eye, normal, material = random_state(7)
    enabled = [True, False, True, False, False, False, False, False]
    for tier in ("float64", "float32"):
        special = light_vertices(make_plan(lights, enabled, model), eye, normal, material, tier=tier)
        full = light_vertices(make_plan(lights, enabled, model, specialize=False), eye, normal, material, tier=tier)
        assert np.array_equal(colours(special), colours(full))


def test_context_accepts_the_tiers() -> None:
    for name in ("float64", "float32", "fast"):
        assert Context(4, 4, precision=name).precision == name
    with pytest.raises(ValueError, match=r"Context\(precision='float16'\): .*expected one of float64, float32, fast"):
        Context(4, 4, precision="float16")


def test_tier_of_names_what_it_accepts() -> None:
    assert tier_of("fast") is TIERS["fast"] and tier_of(np.float32) is TIERS["float32"]
    with pytest.raises(ValueError, match="float64, float32, fast"):
        tier_of("half")
    with pytest.raises(ValueError, match="numpy.float64 or numpy.float32"):
        tier_of(np.float16)


def _kernel_power(fast: bool) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    needs("numba")
    from glfixed_ref import compiled

    return compiled.powers(fast)


#: Each pow and the relative error it states against the exact x^y, as (a, b) of a + b |y log2 x|:
#: the bounds' conforming pow (evaluate.POW_EPS_*) for the float32 tier's kernel and the numpy fast
#: pow, the fast tier's own (tiers.FAST_POWER_ERROR, compiled.py's docstring) for its kernel.
POWERS = {"numpy fast": (lambda: TIERS["fast"].power, (2.0**-20, 2.0**-21)),
          "numba float32": (lambda: _kernel_power(False), (2.0**-20, 2.0**-21)),
          "numba fast": (lambda: _kernel_power(True), FAST_POWER_ERROR)}


@pytest.mark.parametrize("name", POWERS)
def test_power_matches_mpmath(name: str) -> None:
    """Each pow against an independent 50-digit computation, for the bases of a specular or spot
    power (0 to 1, just above 1 for a normal a little long) and exponents up to shininess 128."""
    import mpmath

    mpmath.mp.dps = 50
    make, (a, b) = POWERS[name]
    power = make()
    x = np.float32([1.0 - 2.0**-24, 0.999, 0.9, 0.7071, 0.7072, 0.5, 0.1, 1e-3, 1e-20, 1.0 + 2.0**-23, 1.5])
    for y in (0.5, 1.0, 6.0, 10.0, 50.0, 127.5, 128.0):
        got = power(x, np.full(x.shape, y, dtype=np.float32))
        for xi, gi in zip(x, got):
            exact = mpmath.power(mpmath.mpf(float(xi)), y)
            if exact < 1e-30 or exact > 1e30:
                continue
            allowed = a + b * abs(y * float(mpmath.log(float(xi), 2)))
            assert abs(float((mpmath.mpf(float(gi)) - exact) / exact)) <= allowed, (name, xi, y, gi)


@pytest.mark.parametrize("name", POWERS)
def test_power_matches_mpmath_on_random_samples(name: str) -> None:
    """Each pow against mpmath on seeded random bases (uniform in [0, 1.5], and 1 - 10^-k, where
    |y log2 x| is small and the b term of the bound is tight) and exponents (uniform in [0, 128]):
    the samples that find the largest b of the fast pows' polynomials."""
    import mpmath

    mpmath.mp.dps = 30
    make, (a, b) = POWERS[name]
    rng = np.random.default_rng(66)
    x = np.concatenate([rng.uniform(0, 1.5, 3000), 1 - 10 ** rng.uniform(-7, 0, 1000)]).astype(np.float32)
    y = rng.uniform(0, 128, len(x)).astype(np.float32)
    got = make()(x, y)
    worst = 0.0
    for xi, yi, gi in zip(x.tolist(), y.tolist(), got.tolist()):
        exact = mpmath.power(mpmath.mpf(xi), yi)
        if xi == 0 or not 2.0**-120 < exact < 2.0**120:
            continue
        t = abs(yi * float(mpmath.log(xi, 2)))
        worst = max(worst, float(abs((mpmath.mpf(gi) - exact) / exact)) / (a + b * t))
    assert worst <= 1, (name, worst)


@pytest.mark.parametrize("name", POWERS)
def test_power_edge_cases(name: str) -> None:
    """0^0 = 1 (the model's best value; the spec leaves it open), 1^y = 1 and x^0 = 1 exactly for
    every pow.  The kernels' also give 0^y = 0 for y > 0, and 0 for results below 2^-125 (the
    numpy fast pow floors the base at 2^-120 instead, tiers.py)."""
    power = POWERS[name][0]()
    f32 = np.float32
    cases = [(0.0, 0.0, 1.0), (1.0, 0.0, 1.0), (1.0, 128.0, 1.0), (1.0, 0.5, 1.0), (0.3, 0.0, 1.0)]
    if name != "numpy fast":
        cases += [(0.0, 1.0, 0.0), (0.0, 128.0, 0.0), (0.0, 0.5, 0.0), (1e-3, 128.0, 0.0), (0.5, 125.5, 0.0)]
    x, y, want = (f32([c[i] for c in cases]) for i in range(3))
    assert np.array_equal(power(x, y), want), (name, power(x, y))


@pytest.mark.parametrize("fast", [False, True])
def test_kernel_power_tiny_and_huge(fast: bool) -> None:
    """The float32 tier's kernel pow takes a subnormal base as it is and overflows to inf above
    2^128; the fast tier's takes a subnormal base for 0 and stops at 2^127 (compiled.power)."""
    got = _kernel_power(fast)(np.float32([1e-40, 2.0, 2.0]), np.float32([0.01, 127.5, 129.0]))
    if fast:
        assert got[0] == 0 and np.isfinite(got[2]) and got[2] >= 2.0**126
    else:
        assert abs(got[0] / 1e-40**0.01 - 1) < 1e-6 and abs(got[1] / 2.0**127.5 - 1) < 1e-6 and got[2] == np.inf
