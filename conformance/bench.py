"""``conformance bench``: the model's precision tiers, speed against error, and the real driver
on the same vertices in the same run.

    python -m conformance bench --out reports/bench [--quick]

For each scene (1 directional light; 1, 2, 4 and 8 spot lights with attenuation and specular; 8
lights of which 1 is enabled, specialized and not) and each size (10^3 to 10^7 vertices; 10^3 to
10^5 with ``--quick``), every tier of ``glfixed_ref.tiers`` on each of its engines (numba's
kernel and numpy; float64 on numpy only) lights the same random vertices
(``light_vertices(..., bounds=False)``), and llvmpipe (OSMesa, in a process of its own, run
before the model so that neither slows the other) draws them as ``GL_POINTS`` from vertex arrays
into a 64 x 64 viewport, timed with ``glFinish`` after a warm-up draw.  Errors are in LSB of
RGBA8 (colour x 255): against the float64 tier over all vertices, and against the driver's
``GL_3D_COLOR`` feedback colours over the first ``FEEDBACK_VERTICES``.

Writes ``DIR/bench.json``::

    {"machine": {..., "cold_start_s": {"cold": {"float32", "fast", "process"}, "warm": {...}}},
     "rows": [{"scene", "lights", "vertices", "tier", "engine", "model_vps", "gl_vps", "ratio",
      "max_abs_err", "mean_abs_err", "max_lsb_vs_gl", "peak_mib"}]}

(vps: vertices per second, of the fastest of repeated runs, the model's tiers taking turns so
that each meets the same load; ratio = model_vps / gl_vps;
peak_mib: the most memory the model's call held at once, its outputs included, its inputs not,
by ``tracemalloc`` in a separate run; the numba kernel's scratch rows, a few dozen KiB a thread,
are not traced), and ``DIR/index.html`` with its plots (PNG, matplotlib).

Each tier lights 16 vertices of a scene before it is timed there, so the plan's cache is warm and
the numba kernel is compiled (or loaded from numba's disk cache): JIT compile time is not counted
in any throughput.  Where numba does not import, the numba rows are left out, with a line saying
so.  ``cold_start_s`` is what a fresh process waits instead (``cold_start``): the seconds of its
first lit triangle in the float32 tier, then in the fast tier, and of the whole process, with an
empty numba cache ("cold") and with the one the cold process left ("warm").
"""

from __future__ import annotations

import html
import json
import math
import os
import pickle
import platform
import resource
import subprocess
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import glfixed_ref as gl
from glfixed_ref import enums
from glfixed_ref.evaluate import Lit, MaterialArrays, light_vertices
from glfixed_ref.plan import Plan, make_plan
from glfixed_ref.state import Material
from glfixed_ref.tiers import ENGINES, TIER_NAMES, TIERS, numba_imports

from . import frames

SIZES = (10**3, 10**4, 10**5, 10**6, 10**7)
QUICK_SIZES = (10**3, 10**4, 10**5)
#: How many of each size's vertices the driver's feedback colours are compared on.
FEEDBACK_VERTICES = 10**4
VIEWPORT = 64
SEED = 6
#: A timing repeats until this much time has passed (at least once), and keeps the fastest run.
TIMING_BUDGET_S = 0.5
#: Vertices per block when comparing a tier with float64 (bounds the comparison's memory).
ERROR_BLOCK = 2**20
LSB = 255.0

#: One GL call, as both executors take it: entry point and arguments (enums as ints).
Call = tuple[str, list[Any]]


@dataclass(frozen=True)
class BenchScene:
    """A lighting state to benchmark.  lights: how many are enabled.  setup: the GL calls that
    make it (modelview and projection identity, vertices in eye coordinates).  specialize: the
    model's plan is specialized (``make_plan(..., specialize=False)`` otherwise)."""

    name: str
    lights: int
    setup: tuple[Call, ...]
    specialize: bool = True


MATERIAL: tuple[Call, ...] = (
    ("glMaterialfv", [enums.GL_FRONT_AND_BACK, enums.GL_AMBIENT, [0.2, 0.2, 0.25, 1.0]]),
    ("glMaterialfv", [enums.GL_FRONT_AND_BACK, enums.GL_DIFFUSE, [0.8, 0.7, 0.6, 1.0]]),
    ("glMaterialfv", [enums.GL_FRONT_AND_BACK, enums.GL_SPECULAR, [0.9, 0.9, 0.8, 1.0]]),
    ("glMaterialfv", [enums.GL_FRONT_AND_BACK, enums.GL_EMISSION, [0.02, 0.01, 0.0, 1.0]]),
    ("glMaterialf", [enums.GL_FRONT_AND_BACK, enums.GL_SHININESS, 50.0]),
)


def _spot_lights(count: int, enabled: int) -> tuple[Call, ...]:
    """``count`` spot lights with attenuation on a ring above the vertices, aimed at their centre;
    the first ``enabled`` of them on.  Every vertex lies well inside every cone (cutoff 80
    degrees), so the cone's edge, where the spec's result jumps, decides no error."""
    calls: list[Call] = []
    scale = 1.0 / count
    for i in range(count):
        light = enums.GL_LIGHT0 + i
        angle = 2 * math.pi * i / count
        position = [1.5 * math.cos(angle), 1.5 * math.sin(angle), 1.0, 1.0]
        calls += [
            ("glLightfv", [light, enums.GL_POSITION, position]),
            ("glLightfv", [light, enums.GL_SPOT_DIRECTION, [-position[0], -position[1], -3.0]]),
            ("glLightf", [light, enums.GL_SPOT_CUTOFF, 80.0]),
            ("glLightf", [light, enums.GL_SPOT_EXPONENT, 6.0]),
            ("glLightf", [light, enums.GL_CONSTANT_ATTENUATION, 1.0]),
            ("glLightf", [light, enums.GL_LINEAR_ATTENUATION, 0.1]),
            ("glLightf", [light, enums.GL_QUADRATIC_ATTENUATION, 0.02]),
            ("glLightfv", [light, enums.GL_AMBIENT, [0.05 * scale, 0.05 * scale, 0.05 * scale, 1.0]]),
            ("glLightfv", [light, enums.GL_DIFFUSE, [0.9 * scale, 0.8 * scale, 0.9 * scale, 1.0]]),
            ("glLightfv", [light, enums.GL_SPECULAR, [0.7 * scale, 0.7 * scale, 0.6 * scale, 1.0]]),
        ]
        if i < enabled:
            calls.append(("glEnable", [light]))
    return tuple(calls)


def scenes() -> list[BenchScene]:
    """The benchmark's scenes, simplest first."""
    lighting: tuple[Call, ...] = (("glEnable", [enums.GL_LIGHTING]), ("glDisable", [enums.GL_DITHER]),
                                  *MATERIAL)
    directional = (("glLightfv", [enums.GL_LIGHT0, enums.GL_POSITION, [0.3, 0.5, 0.8, 0.0]]),
                   ("glLightfv", [enums.GL_LIGHT0, enums.GL_AMBIENT, [0.1, 0.1, 0.1, 1.0]]),
                   ("glLightfv", [enums.GL_LIGHT0, enums.GL_DIFFUSE, [0.8, 0.8, 0.7, 1.0]]),
                   ("glLightfv", [enums.GL_LIGHT0, enums.GL_SPECULAR, [0.6, 0.6, 0.6, 1.0]]),
                   ("glEnable", [enums.GL_LIGHT0]))
    out = [BenchScene("directional-1", 1, lighting + directional)]
    out += [BenchScene(f"spot-{k}", k, lighting + _spot_lights(k, k)) for k in (1, 2, 4, 8)]
    one_of_8 = lighting + _spot_lights(8, 1)
    out += [BenchScene("1-of-8", 1, one_of_8), BenchScene("1-of-8-unspecialized", 1, one_of_8, False)]
    return out


def vertices(count: int) -> tuple[np.ndarray, np.ndarray]:
    """``count`` random points (N, 3) in the view volume, eye coordinates, and unit normals
    (N, 3) towards the viewer's side (n_z >= -0.2), float32 as the driver reads them."""
    rng = np.random.default_rng(SEED)
    points = rng.uniform((-0.95, -0.95, -3.0), (0.95, 0.95, -1.0), size=(count, 3)).astype(np.float32)
    normals = rng.standard_normal((count, 3))
    normals[:, 2] = np.abs(normals[:, 2]) - 0.2
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return points, normals.astype(np.float32)


def _projection() -> tuple[Call, ...]:
    """An orthographic view volume around the vertices, so that every point comes back."""
    return (("glViewport", [0, 0, VIEWPORT, VIEWPORT]), ("glMatrixMode", [enums.GL_PROJECTION]),
            ("glLoadIdentity", []), ("glOrtho", [-1.0, 1.0, -1.0, 1.0, 0.5, 3.5]),
            ("glMatrixMode", [enums.GL_MODELVIEW]), ("glLoadIdentity", []))


@dataclass
class ModelScene:
    """A scene as the model evaluates it: its plan and the front material."""

    plan: Plan
    material: Material

    def arrays(self, count: int) -> MaterialArrays:
        """The material for ``count`` vertices as read-only broadcast views (no memory)."""
        m = self.material
        return MaterialArrays(*(np.broadcast_to(np.asarray(c, np.float64), (count, 4))
                                for c in (m.ambient, m.diffuse, m.specular, m.emission)),
                              shininess=np.broadcast_to(np.float64(m.shininess), (count,)))


def model_scene(scene: BenchScene) -> ModelScene:
    """Run the scene's GL calls on a glfixed_ref Context and compile its plan."""
    ctx = gl.Context(VIEWPORT, VIEWPORT)
    for name, args in _projection() + scene.setup:
        getattr(ctx, name)(*args)
    if ctx.glGetError() != enums.GL_NO_ERROR:
        raise RuntimeError(f"bench scene {scene.name}: its setup raised a GL error in the model")
    enabled = [ctx.is_on(enums.GL_LIGHT0 + i) for i in range(len(ctx.lights))]
    plan = make_plan(ctx.lights, enabled, ctx.light_model, specialize=scene.specialize)
    return ModelScene(plan, ctx.materials[0])


#: One model evaluation to measure: (tier, engine).
Run = tuple[str, str]


def homogeneous(points: np.ndarray) -> np.ndarray:
    """(N, 4) float32 eye coordinates (x, y, z, 1) of (N, 3) points: made once per size, outside
    the timings, as the driver's vertex array is."""
    return np.hstack([points, np.ones((len(points), 1), np.float32)])


def _light(model: ModelScene, eye: np.ndarray, normals: np.ndarray, run: Run) -> Lit:
    tier, engine = run
    return light_vertices(model.plan, eye, normals, model.arrays(len(eye)), tier=tier, bounds=False,
                          engine=engine)


def _fastest(run: Callable[[], object]) -> float:
    """Seconds of the fastest of as many runs as fit in TIMING_BUDGET_S (at least one)."""
    return _fastest_of_each({0: run})[0]


def _fastest_of_each(calls: dict[Any, Callable[[], object]]) -> dict[Any, float]:
    """Seconds of each call's fastest run, the calls taking turns until each has run for
    TIMING_BUDGET_S (at least once), so that on a shared machine they all meet the same load."""
    best = dict.fromkeys(calls, math.inf)
    spent = dict.fromkeys(calls, 0.0)
    while any(total <= TIMING_BUDGET_S for total in spent.values()):
        for key, call in calls.items():
            if spent[key] <= TIMING_BUDGET_S:
                t0 = time.perf_counter()
                call()
                seconds = time.perf_counter() - t0
                best[key], spent[key] = min(best[key], seconds), spent[key] + seconds
    return best


def _peak_mib(run: Callable[[], object]) -> float:
    """The most memory (MiB) that ``run`` held at once, by tracemalloc (numpy reports to it)."""
    tracemalloc.start()
    try:
        run()
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def _errors(model: ModelScene, eye: np.ndarray, normals: np.ndarray,
            measured: Sequence[Run]) -> dict[Run, tuple[float, float]]:
    """Each run's (max, mean) |c - c_float64| over all channels of primary and secondary, in LSB;
    the float64 colours computed once for all runs, ERROR_BLOCK vertices at a time."""
    worst = dict.fromkeys(measured, 0.0)
    total = dict.fromkeys(measured, 0.0)
    for start in range(0, len(eye), ERROR_BLOCK):
        e, n = eye[start:start + ERROR_BLOCK], normals[start:start + ERROR_BLOCK]
        ref = _light(model, e, n, ("float64", "numpy"))
        expected = np.hstack([ref.primary, ref.secondary])
        for run in measured:
            got = _light(model, e, n, run)
            diff = np.abs(np.hstack([got.primary, got.secondary]) - expected)
            worst[run] = max(worst[run], float(diff.max()))
            total[run] += float(diff.sum())
    return {run: (worst[run] * LSB, total[run] * LSB / (len(eye) * 8)) for run in measured}


def _colours(lit: Lit) -> np.ndarray:
    """(N, 4) what GL's feedback reports for a point: primary + secondary, clamped (§3.9)."""
    return np.clip(lit.primary + lit.secondary, 0.0, 1.0)


# --- the driver, in a process of its own --------------------------------------------------------

def gl_measure(jobs: list[tuple[BenchScene, int]]) -> dict[tuple[str, int], dict[str, Any]]:
    """For each (scene, vertex count): the driver's vertices per second ("vps") and its feedback
    colours of the first FEEDBACK_VERTICES vertices ("colours", (n, 4)), from an OSMesa llvmpipe
    process (PyOpenGL binds one platform per process).  Also "info": the renderer."""
    env = {**os.environ, "PYOPENGL_PLATFORM": "osmesa", "GALLIUM_DRIVER": "llvmpipe"}
    root = str(Path(__file__).resolve().parent.parent)
    env["PYTHONPATH"] = root + os.pathsep + env.get("PYTHONPATH", "")
    child = subprocess.run([sys.executable, "-c", "from conformance.bench import gl_child; gl_child()"],
                           input=pickle.dumps([(scene.setup, count) for scene, count in jobs]),
                           capture_output=True, env=env, cwd=root, check=False)
    if child.returncode != 0:
        raise RuntimeError(f"the OSMesa benchmark process failed (exit {child.returncode}): "
                           f"{child.stderr.decode(errors='replace')[-2000:]}")
    results = pickle.loads(child.stdout)
    return {(scene.name, count): result for (scene, count), result in zip(jobs, results)}


def gl_child() -> None:
    """The OSMesa process: reads pickled (setup, count) jobs on stdin, writes results on stdout."""
    from .backends import osmesa

    jobs = pickle.loads(sys.stdin.buffer.read())
    executor = osmesa.open_executor()
    results = [_gl_job(executor, setup, count) for setup, count in jobs]
    sys.stdout.buffer.write(pickle.dumps(results))


def _gl_job(executor: Any, setup: Sequence[Call], count: int) -> dict[str, Any]:
    executor.reset(VIEWPORT, VIEWPORT)
    for name, args in _projection() + tuple(setup):
        executor.call(name, list(args))
    points, normals = vertices(count)
    executor.call("glEnableClientState", [enums.GL_VERTEX_ARRAY])
    executor.call("glEnableClientState", [enums.GL_NORMAL_ARRAY])
    executor.call("glVertexPointer", [3, enums.GL_FLOAT, 0, points])
    executor.call("glNormalPointer", [enums.GL_FLOAT, 0, normals])
    error = executor.get_error()
    if error != enums.GL_NO_ERROR:
        raise RuntimeError(f"GL error {error:#x} setting up a bench scene")

    def draw() -> None:
        executor.call("glDrawArrays", [enums.GL_POINTS, 0, count])
        executor.call("glFinish", [])

    draw()                                   # compiles the state's shaders
    seconds = _fastest(draw)
    shown = min(count, FEEDBACK_VERTICES)
    executor.begin_feedback(shown * 8 + 16)
    executor.call("glDrawArrays", [enums.GL_POINTS, 0, shown])
    used, buffer = executor.end_feedback()
    records = buffer[:used].reshape(-1, 8)   # GL_POINT_TOKEN, x, y, z, r, g, b, a
    if len(records) != shown or not np.all(records[:, 0] == enums.GL_POINT_TOKEN):
        raise RuntimeError(f"feedback gave {len(records)} point records for {shown} points")
    return {"vps": count / seconds, "colours": records[:, 4:8].copy(), "info": dict(executor.info)}


# --- the run ------------------------------------------------------------------------------------

def machine(gl_info: dict[str, str]) -> dict[str, Any]:
    """The machine, the versions, the threads and the load (``os.getloadavg``, after the run)."""
    return {"cpu": _cpu_name(), "cores": os.cpu_count(), "python": platform.python_version(),
            "numpy": np.__version__, "numba": _numba_version(), "platform": platform.platform(),
            "gl_renderer": gl_info.get("renderer", ""), "gl_version": gl_info.get("version", ""),
            "gl_threads": "llvmpipe's default (one per core)",
            "model_threads": f"numpy engine 1; numba engine {_numba_threads()}",
            "load_average": " ".join(f"{x:.2f}" for x in os.getloadavg()),
            "max_rss_mib": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)}


def _numba_version() -> str:
    if not numba_imports():
        return "(does not import)"
    import numba

    return str(numba.__version__)


def _numba_threads() -> str:
    if not numba_imports():
        return "(numba does not import)"
    from glfixed_ref import parallel

    return str(parallel.threads())


#: A fresh process's first draws (``first_draws``): one lit triangle through a Context of each
#: tier the numba engine has a kernel for, each timed, with numba's compilations meanwhile (its
#: "numba:compile" events, none for a kernel loaded from the disk cache) and the kernels' cache
#: hits, printed as JSON.
_FIRST_DRAWS = """
import json, time
import glfixed_ref as gl
from glfixed_ref.tiers import numba_imports

seconds = {}
def draw(precision):
    started = time.perf_counter()
    ctx = gl.Context(width=8, height=8, precision=precision)
    ctx.glEnable(gl.GL_LIGHTING); ctx.glEnable(gl.GL_LIGHT0)
    ctx.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, (1, 1, 1, 1))
    ctx.glMaterialfv(gl.GL_FRONT, gl.GL_SPECULAR, (1, 1, 1, 1))
    ctx.glMaterialf(gl.GL_FRONT, gl.GL_SHININESS, 20)
    ctx.glBegin(gl.GL_TRIANGLES)
    ctx.glNormal3f(0, 0, 1)
    ctx.glVertex3f(-1, -1, 0); ctx.glVertex3f(1, -1, 0); ctx.glVertex3f(0, 1, 0)
    ctx.glEnd()
    assert ctx.glReadPixels(0, 0, 8, 8, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE).any()
    seconds[precision] = time.perf_counter() - started

if numba_imports():
    from numba.core import event
    from glfixed_ref import compiled
    with event.install_recorder("numba:compile") as compiles:
        draw("float32"); draw("fast")
    names = [e.data["dispatcher"].py_func.__qualname__ for _, e in compiles.buffer if e.is_start]
    hits = {tier: sum(compiled.kernel(tier == "fast", False).stats.cache_hits.values()) for tier in seconds}
else:
    draw("float32"); draw("fast")
    names, hits = [], {}
print(json.dumps({"seconds": seconds, "compiled": names, "hits": hits}))
"""


def first_draws(cache: Path) -> dict[str, Any]:
    """A fresh Python process's first lit triangle through ``Context(precision="float32")`` and
    then ``"fast"``, with numba's disk cache in ``cache`` (``NUMBA_CACHE_DIR``; the kernels are
    compiled, or loaded from it, in those draws): {"seconds": {"float32": s, "fast": s,
    "process": s (the whole process, its imports included)}, "compiled": the qualified names of
    the functions numba compiled, "hits": {"float32": n, "fast": n} the kernels' cache loads}
    (both empty where numba does not import)."""
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", _FIRST_DRAWS], capture_output=True, text=True, check=False,
                          env={**os.environ, "NUMBA_CACHE_DIR": str(cache)}, cwd=Path(__file__).resolve().parent.parent)
    if done.returncode != 0:
        raise RuntimeError(f"bench.first_draws: the fresh process failed (exit {done.returncode}):\n{done.stderr}")
    result = json.loads(done.stdout.splitlines()[-1])
    result["seconds"]["process"] = time.perf_counter() - started
    return result


def cold_start() -> dict[str, dict[str, float]]:
    """Seconds of a fresh process's first float32 and fast draws and of the whole process
    (``first_draws``): "cold" with an empty numba cache, "warm" with what the cold one cached."""
    with tempfile.TemporaryDirectory(prefix="glfixed-bench-numba-") as cache:
        return {start: {k: round(v, 3) for k, v in first_draws(Path(cache))["seconds"].items()}
                for start in ("cold", "warm")}


def runs(log: Callable[[str], None] = print) -> list[Run]:
    """Each (tier, engine) to measure, in TIER_NAMES and ENGINES order: numba for the tiers that
    have a kernel (where numba imports; else ``log`` says so), numpy for every tier."""
    kernel = numba_imports()
    if not kernel:
        log("numba does not import: the numba engine's rows are left out (pip install 'glfixed[fast]')")
    return [(tier, engine) for tier in TIER_NAMES for engine in ENGINES
            if engine == "numpy" or (kernel and TIERS[tier].kernel)]


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def rows(sizes: Sequence[int], log: Callable[[str], None] = print,
         names: Sequence[str] | None = None) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Measure every scene (or those ``names``), size and run: bench.json's rows, and the machine."""
    chosen = [scene for scene in scenes() if names is None or scene.name in names]
    measured = runs(log)
    started = time.perf_counter()
    gl_results = gl_measure([(scene, count) for scene in chosen for count in sizes])
    log(f"driver: {len(gl_results)} scene sizes in {time.perf_counter() - started:.0f} s")
    out: list[dict[str, Any]] = []
    for scene in chosen:
        model = model_scene(scene)
        for count in sizes:
            points, normals = vertices(count)
            eye = homogeneous(points)
            driver = gl_results[(scene.name, count)]
            shown = len(driver["colours"])
            for run in measured:
                _light(model, eye[:16], normals[:16], run)    # warm the plan's cache and the JIT
            # B023: each lambda is called within this iteration of the loop, with its variables as they are
            fastest = _fastest_of_each({run: lambda run=run: _light(model, eye, normals, run) for run in measured})  # noqa: B023
            timed = {run: (fastest[run], _peak_mib(lambda: _light(model, eye, normals, run))) for run in measured}  # noqa: B023
            errors = _errors(model, eye, normals, [run for run in measured if run[0] != "float64"])
            for run in measured:
                seconds, peak = timed[run]
                max_err, mean_err = errors.get(run, (0.0, 0.0))
                vs_gl = np.abs(_colours(_light(model, eye[:shown], normals[:shown], run)) - driver["colours"])
                row = {"scene": scene.name, "lights": scene.lights, "vertices": count, "tier": run[0],
                       "engine": run[1], "model_vps": count / seconds, "gl_vps": driver["vps"],
                       "ratio": count / seconds / driver["vps"], "max_abs_err": max_err,
                       "mean_abs_err": mean_err, "max_lsb_vs_gl": float(vs_gl.max()) * LSB,
                       "peak_mib": peak}
                out.append(row)
                log(f"{scene.name:20s} {count:>8d} {run[0]:7s} {run[1]:5s} model {row['model_vps'] / 1e6:7.2f} M/s  "
                    f"gl {row['gl_vps'] / 1e6:5.2f} M/s  x{row['ratio']:6.2f}  err max {max_err:.4f} "
                    f"mean {mean_err:.5f} LSB  vs gl {row['max_lsb_vs_gl']:.3f} LSB  peak {peak:6.1f} MiB")
    info = next(iter(gl_results.values()))["info"]
    return out, machine(info)


def main(out: Path, quick: bool = False) -> int:
    """Run the benchmark into ``out`` (bench.json, index.html, PNG plots); 0 when it ran."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    table, info = rows(QUICK_SIZES if quick else SIZES)
    frame_rows = frames.rows(quick)
    info["cold_start_s"] = cold_start()
    print(f"cold start (a fresh process's first draws, s): {info['cold_start_s']}")
    info["wall_s"] = round(time.perf_counter() - started, 1)
    (out / "bench.json").write_text(json.dumps({"machine": info, "rows": table, "frames": frame_rows}, indent=1))
    write_page(out, info, table, frame_rows)
    print(f"wrote {out / 'bench.json'} and {out / 'index.html'} in {info['wall_s']:.0f} s")
    for line in frames.summary(frame_rows) + summary(table):
        print(line)
    return 0


def _row(table: list[dict[str, Any]], scene: str, tier: str, count: int) -> dict[str, Any] | None:
    """The row of ``tier`` on the engine a plain evaluation uses."""
    engine = default_engine(table, tier)
    return next((r for r in table if r["scene"] == scene and r["tier"] == tier and r["engine"] == engine
                 and r["vertices"] == count), None)


def default_engine(table: list[dict[str, Any]], tier: str) -> str:
    """The engine of ``tier`` that a plain evaluation uses: numba where ``table`` has its rows."""
    return "numba" if any(r["tier"] == tier and r["engine"] == "numba" for r in table) else "numpy"


def summary(table: list[dict[str, Any]]) -> list[str]:
    """The headline figures (README.md, docs/RESULTS.md), from the largest size measured up to 10^6, for each tier on the
    engine a plain evaluation uses: speed against the driver and error, fast against float32,
    specialization, and time against vertices and against lights."""
    count = max(r["vertices"] for r in table if r["vertices"] <= 10**6)
    lines = [f"figures at {count} vertices (each tier on its default engine):"]
    for scene in ("directional-1", "spot-1", "spot-8"):
        for tier in TIER_NAMES:
            r = _row(table, scene, tier, count)
            if r:
                lines.append(f"  {scene:14s} {tier:7s} {r['engine']:5s} {r['model_vps'] / 1e6:7.2f} M/s = "
                             f"x{r['ratio']:.2f} the driver; max err {r['max_abs_err']:.4f} LSB vs float64, "
                             f"{r['max_lsb_vs_gl']:.3f} LSB vs GL")
    for scene in ("directional-1", "spot-1", "spot-8"):
        f32, fast = _row(table, scene, "float32", count), _row(table, scene, "fast", count)
        if f32 and fast:
            lines.append(f"  {scene}: fast / float32 = x{fast['model_vps'] / f32['model_vps']:.2f}")
    for tier in TIER_NAMES:
        spec, full = _row(table, "1-of-8", tier, count), _row(table, "1-of-8-unspecialized", tier, count)
        if spec and full:
            lines.append(f"  1 of 8 lights, {tier}: specialized / unspecialized = x{spec['model_vps'] / full['model_vps']:.2f}")
    lines += _linearity(table, count)
    return lines


def _linearity(table: list[dict[str, Any]], count: int) -> list[str]:
    """Time against vertices (ns a vertex at each size, spot-8) and against enabled lights (ns a
    vertex for 1, 2, 4, 8 spot lights at ``count`` vertices, with the least-squares line
    a + b lights and its largest deviation)."""
    lines = []
    for tier in TIER_NAMES:
        sizes = sorted({r["vertices"] for r in table if r["vertices"] >= 10**4})
        per_size = [(n, _row(table, "spot-8", tier, n)) for n in sizes]
        ns = [f"{n:.0e}: {1e9 / r['model_vps']:.1f}" for n, r in per_size if r]
        if ns:
            lines.append(f"  spot-8 {tier} ns/vertex by size: {', '.join(ns)}")
        points = [(k, _row(table, f"spot-{k}", tier, count)) for k in (1, 2, 4, 8)]
        found = [(k, 1e9 / r["model_vps"]) for k, r in points if r]
        if len(found) >= 3:
            lights, ns_per = np.array([k for k, _ in found], float), np.array([t for _, t in found])
            slope, intercept = np.polyfit(lights, ns_per, 1)
            deviation = float(np.max(np.abs(ns_per - (intercept + slope * lights)) / ns_per))
            lines.append(f"  {tier} ns/vertex by spot lights: "
                         f"{', '.join(f'{k}: {t:.1f}' for k, t in found)} = {intercept:.1f} + {slope:.1f} x lights "
                         f"(largest deviation {deviation:.0%})")
    return lines


# --- the page -----------------------------------------------------------------------------------

def write_page(out: Path, info: dict[str, Any], table: list[dict[str, Any]],
               frame_rows: Sequence[dict[str, Any]] = ()) -> None:
    """index.html and its PNG plots: whole frames against the driver (``frames.py``), speed
    against error, and the scaling in vertices and lights (each tier on each engine it has rows
    of)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    largest = max(r["vertices"] for r in table if r["vertices"] <= 10**6)
    markers = {"float64": "o", "float32": "s", "fast": "^"}
    colours = {"float64": "C0", "float32": "C1", "fast": "C2"}
    styles = {"numba": "-", "numpy": ":"}
    measured = [run for run in ((t, e) for t in TIER_NAMES for e in ENGINES)
                if any((r["tier"], r["engine"]) == run for r in table)]

    def of(run: Run, **where: Any) -> list[dict[str, Any]]:
        return [r for r in table if (r["tier"], r["engine"]) == run and all(r[k] == v for k, v in where.items())]

    plots = []
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for run in measured:
        pts = [r for r in of(run, vertices=largest) if r["scene"].startswith(("spot", "directional"))]
        colour = colours[run[0]]
        ax.scatter([max(r["max_abs_err"], 1e-6) for r in pts], [r["model_vps"] / 1e6 for r in pts],
                   marker=markers[run[0]], edgecolors=colour, facecolors="none" if run[1] == "numpy" else colour,
                   label=" ".join(run))
        for r in pts:
            ax.annotate(r["scene"], (max(r["max_abs_err"], 1e-6), r["model_vps"] / 1e6), fontsize=6)
    ax.set(xscale="log", yscale="log", xlabel="max error against float64 (LSB of RGBA8; float64 drawn at 1e-6)",
           ylabel="million vertices / s", title=f"speed against error, {largest} vertices")
    ax.legend(fontsize=7)
    plots.append(_save(fig, out, "speed-error.png"))

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for scene in ("directional-1", "spot-8"):
        for run in measured:
            pts = sorted(of(run, scene=scene), key=lambda r: r["vertices"])
            ax.plot([r["vertices"] for r in pts], [r["vertices"] / r["model_vps"] for r in pts],
                    styles[run[1]], color=colours[run[0]], marker=markers[run[0]], label=f"{scene} {' '.join(run)}")
        pts = sorted(of(("float64", "numpy"), scene=scene), key=lambda r: r["vertices"])
        ax.plot([r["vertices"] for r in pts], [r["vertices"] / r["gl_vps"] for r in pts], "k--", label=f"{scene} llvmpipe")
    ax.set(xscale="log", yscale="log", xlabel="vertices", ylabel="seconds", title="time against vertices")
    ax.legend(fontsize=6)
    plots.append(_save(fig, out, "scaling-vertices.png"))

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for run in measured:
        pts = sorted((r for r in of(run, vertices=largest) if r["scene"].startswith("spot-")), key=lambda r: r["lights"])
        ax.plot([r["lights"] for r in pts], [1e9 / r["model_vps"] for r in pts], styles[run[1]],
                color=colours[run[0]], marker=markers[run[0]], label=" ".join(run))
    pts = sorted((r for r in of(("float64", "numpy"), vertices=largest) if r["scene"].startswith("spot-")),
                 key=lambda r: r["lights"])
    ax.plot([r["lights"] for r in pts], [1e9 / r["gl_vps"] for r in pts], "k--", label="llvmpipe")
    ax.set(yscale="log", xlabel="enabled spot lights", ylabel="ns per vertex", title=f"time against lights, {largest} vertices")
    ax.legend(fontsize=7)
    plots.append(_save(fig, out, "scaling-lights.png"))
    plt.close("all")
    frame_plots = frames.plots(out, frame_rows, _save) if frame_rows else []

    columns = ("scene", "lights", "vertices", "tier", "engine", "model_vps", "gl_vps", "ratio", "max_abs_err",
               "mean_abs_err", "max_lsb_vs_gl", "peak_mib")
    body = "\n".join("<tr>" + "".join(f"<td>{html.escape(_cell(r[c]))}</td>" for c in columns) + "</tr>" for r in table)
    machine_rows = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in info.items())
    figures = "".join(f'<p><img src="{p}" alt="{p}"></p>' for p in plots)
    notes = "".join(f"<li>{html.escape(line.strip())}</li>" for line in summary(table)[1:])
    frame_columns = ("scene", "shade", "triangles", "points", "size", "tier", "bounds", "model_ms", "gl_ms", "ratio",
                     "peak_mib", "covered", "differ", "max_lsb", "outside")
    frame_body = "\n".join("<tr>" + "".join(f"<td>{html.escape(_cell(r.get(c, '')))}</td>" for c in frame_columns)
                           + "</tr>" for r in frame_rows)
    frame_notes = "".join(f"<li>{html.escape(line.strip())}</li>" for line in frames.summary(frame_rows))
    frame_figures = "".join(f'<p><img src="{p}" alt="{p}"></p>' for p in frame_plots)
    page = f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>glfixed bench</title>
<style>body{{font:14px system-ui,sans-serif;margin:2em;max-width:80em}}table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:2px 6px;text-align:right}}img{{max-width:100%}}</style></head>
<body><h1>Frames</h1>
<p><a href="../latest/index.html">conformance report</a> &middot; <a href="bench.json">bench.json</a></p>
<p>What a user waits for: a whole frame (glClear, the draw, glReadPixels; the model also every
pixel's bound) of a lit sphere, through the model in each tier and through llvmpipe in the same
run (conformance/frames.py). ratio = model_ms / gl_ms; differ: pixels whose prediction is not the
driver's byte; outside: the driver's pixels outside the model's bound.  The points-feedback rows
are lit points drawn from arrays in feedback mode (glRenderMode(GL_FEEDBACK), glDrawArrays,
glRenderMode(GL_RENDER), GL_3D_COLOR): differ counts the points whose colour values are not the
driver's (floats: rounding differs), max_lsb the largest difference, outside the points whose
driver colour lies outside the model's bound.</p>
<ul>{frame_notes}</ul>
{frame_figures}
<table><tr>{"".join(f"<th>{c}</th>" for c in frame_columns)}</tr>
{frame_body}</table>
<h1>Speed against error</h1>
<p>The model's tiers (glfixed_ref/tiers.py), each on its engines (numba's kernel, solid; numpy,
dotted), light the same random vertices as llvmpipe draws as GL_POINTS from vertex arrays
(64&times;64 viewport, timed with glFinish after a warm-up draw, best of repeated runs; the driver
runs first, in a process of its own). Errors in LSB of RGBA8 (colour &times; 255): against float64
over all vertices, and against the driver's GL_3D_COLOR feedback over the first
{FEEDBACK_VERTICES} vertices. The numpy engine runs on one core, the numba engine on one thread
per core; llvmpipe uses its threads. Each tier is warmed up once per scene (16 vertices) before it
is timed, so JIT compile time is not counted. Every vertex is inside every spot cone, so the
spec's discontinuities decide no error here (tests/test_tiers.py checks the tiers where they do).</p>
<h2>Figures at {largest} vertices</h2><ul>{notes}</ul>
{figures}
<h2>Machine</h2><table>{machine_rows}</table>
<h2>All rows</h2><table><tr>{"".join(f"<th>{c}</th>" for c in columns)}</tr>
{body}</table></body></html>
"""
    (out / "index.html").write_text(page)


def _save(fig: Any, out: Path, name: str) -> str:
    fig.tight_layout()
    fig.savefig(out / name, dpi=110)
    return name


def _cell(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)
