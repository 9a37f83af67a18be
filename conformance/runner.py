"""Run cases on backends: the model and a real GL per case, compared layer by layer.

Results are appended to ``OUT/results.jsonl`` as each case finishes, after a line marking it
``incomplete`` when it starts (as piglit does): a killed run loses nothing it finished, and
``resume=True`` carries on from it, running again every case whose last line is that mark or a
half-written line (whatever the case's worker did as the run died is not its verdict); at the end ``OUT/results.json`` holds every case and the
summary, and ``OUT/junit.xml`` the same for CI.  Arrays a report needs (the model's and the
driver's pixels, the bounds) go to ``OUT/artifacts/BACKEND/CASE.npz`` for cases that are not a
plain pass (or all, with ``all_artifacts``).
"""

from __future__ import annotations

import fnmatch
import json
import os
import platform
import re
import sys
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any
from xml.etree import ElementTree

import numpy as np

from glfixed_ref.evaluate import REASON_UNDEFINED

from . import expectations
from .backends import BACKENDS
from .compare import (
    LAYER_GROUPS,
    MODEL_ERROR,
    NOT_RUN,
    PARTIAL,
    UNEXPECTED,
    LayerResult,
    PixelCounts,
    add_pixel_counts,
    compare_errors,
    compare_pixels,
    compare_queries,
    compare_vertices,
    json_float,
    query_equal,
    worst,
)
from .expectations.alternatives import ALTERNATIVES
from .gles1 import es_alternative, points_scene, to_gles1
from .model import ModelRun, hull_run, run_model
from .observation import Observation
from .scene import Case, decode
from .worker import PassResult, Worker

DEFAULT_BACKEND = "osmesa-llvmpipe"
DEFAULT_TIMEOUT_S = 20.0
#: The journal's mark of a case that has started and not finished (never a verdict).
INCOMPLETE = "incomplete"


@dataclass
class RunConfig:
    backends: Sequence[str] = (DEFAULT_BACKEND,)
    out: Path = Path("reports/latest")
    jobs: int = 2
    resume: bool = False
    timeout_s: float = DEFAULT_TIMEOUT_S
    all_artifacts: bool = False
    rerun_known: bool = False
    command: str = ""
    #: The messages of scene files the command could not load (the run goes on without them).
    scene_errors: Sequence[str] = ()


def select(cases: Iterable[Case], patterns: Sequence[str]) -> list[Case]:
    """The cases whose id matches any glob of ``patterns`` (all cases when there is none)."""
    cases = list(cases)
    if not patterns:
        return cases
    return [c for c in cases if any(fnmatch.fnmatchcase(c.id, p) for p in patterns)]


def slug(case_id: str) -> str:
    """A file name for a case id (``spot/cutoff-40`` -> ``spot__cutoff-40``)."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", case_id.replace("/", "__"))


@dataclass
class CaseOutcome:
    """Everything the run learnt about one case on one backend, JSON-ready in ``record``."""

    record: dict[str, Any]
    model: ModelRun | None = None
    actual: Observation | None = None


def evaluate_case(case: Case, backend: str, run_gl: Callable[[dict[str, Any], tuple[str, ...]], PassResult],
                  expected: expectations.Expectations, rerun_known: bool = False) -> CaseOutcome:
    """Run one case through the model and ``run_gl``; compare; apply the backend's expectations.

    A feedback pass that the expectations mark as a known crash (``"run": false``) is not run
    unless ``rerun_known``: the pixel pass then observes the errors and queries.
    """
    if backend in BACKENDS and BACKENDS[backend].api == "gles1":
        return evaluate_es_case(case, backend, run_gl, expected)
    start = time.perf_counter()
    scene = decode(case.scene, case.id)
    try:
        model = model_for(scene, backend, expected)
    except Exception as error:  # noqa: BLE001 - a model bug must not stop the run; it is a failure
        reason = f"the model raised {type(error).__name__}: {error}"
        failed = {name: LayerResult("fail", reason) for name in ("errors", "queries", "vertices", "pixels")}
        return CaseOutcome(_record(case, backend, "fail", reason, failed, None, {}, start))
    known_crash = next((d for d in expected.matching(case, "vertices") if not d.run), None)
    skip_feedback = known_crash is not None and not rerun_known
    result = run_gl(scene, ("pixels",) if skip_feedback else ("feedback", "pixels"))
    layers: dict[str, LayerResult] = {}
    feedback_obs = pixel_obs = result.observation
    if result.status in ("crash", "timeout"):
        # Salvage the pixel layer in a fresh worker: drivers that die in feedback mode
        # (softpipe with lighting) still draw.
        for name in ("errors", "queries", "vertices"):
            layers[name] = LayerResult(result.status, result.message)
        retry = run_gl(scene, ("pixels",))
        pixel_obs = retry.observation if retry.status == "ok" else None
        if pixel_obs is None:
            layers["pixels"] = LayerResult(retry.status, retry.message)
        feedback_obs = None
    elif result.status != "ok":
        verdict = "skip" if result.status == "skip" else "fail"
        layers = {name: LayerResult(verdict, result.message) for name in ("errors", "queries", "vertices", "pixels")}
        feedback_obs = pixel_obs = None
    state_obs = feedback_obs          # what the errors and queries layers compare
    if skip_feedback and result.status == "ok":
        assert known_crash is not None
        layers["errors"] = compare_errors(case.scene, model.observation, feedback_obs)
        layers["queries"] = compare_queries(case.scene, model.observation, feedback_obs)
        layers["vertices"] = LayerResult(NOT_RUN, f"not run: known deviation {known_crash.name}: {known_crash.observed} "
                                                  "(--rerun-known runs it)")
        feedback_obs = None
    if feedback_obs is not None:
        layers["errors"] = compare_errors(case.scene, model.observation, feedback_obs)
        layers["queries"] = compare_queries(case.scene, model.observation, feedback_obs)
        alternatives = [d.alternative for d in expected.matching(case, "vertices") if d.alternative]
        layers["vertices"] = compare_vertices(model, feedback_obs, alternatives)
    counts = None
    if pixel_obs is not None:
        layers["pixels"], counts = compare_pixels(model, pixel_obs)
    _judge_alternatives(case, model, layers, state_obs, feedback_obs, pixel_obs, expected)
    _apply_expectations(case, layers, expected)
    info = result.observation.info if result.observation else {}
    return CaseOutcome(_verdict(case, backend, layers, counts, info, start), model, pixel_obs)


def _verdict(case: Case, backend: str, layers: dict[str, LayerResult], counts: PixelCounts | None,
             info: dict[str, str], start: float) -> dict[str, Any]:
    """The case's record: the worst of its layers' verdicts (undefined where the spec defines
    no result), with the reason of the first layer that gave it."""
    if not case.defined:
        for layer in layers.values():
            if layer.verdict in ("pass", "ambiguous", "fail"):
                layer.reason = f"the spec defines no result here; the driver's behaviour is recorded ({layer.verdict})"
                layer.verdict = "undefined"
    verdict = worst([layer.verdict for layer in layers.values()])
    if verdict == PARTIAL:
        judged = [name for name, layer in layers.items() if layer.verdict == "pass"]
        unrun = [name for name, layer in layers.items() if layer.verdict == NOT_RUN]
        reason = (f"{', '.join(judged)} pass; {', '.join(unrun)} "
                  + "; ".join(layers[name].reason for name in unrun))
    else:
        reason = next((f"{name}: {layers[name].reason}" for name in ("errors", "queries", "vertices", "pixels")
                       if layers[name].verdict == verdict and layers[name].reason),
                      "every layer within its rule" if verdict == "pass" else "")
    return _record(case, backend, verdict, reason, layers, counts, info, start)


LAYERS = ("errors", "queries", "vertices", "pixels")


def evaluate_es_case(case: Case, backend: str, run_gl: Callable[[dict[str, Any], tuple[str, ...]], PassResult],
                     expected: expectations.Expectations) -> CaseOutcome:
    """One case on an OpenGL ES 1.1 backend (``BackendSpec.api == "gles1"``): the scene as ES says
    it (``gles1.to_gles1``; a skip where ES cannot), through ``Context(api="gles1")`` and the
    driver.  ES has no feedback: the errors, queries and pixels come from the pixel pass, and
    the vertex layer is the point scene's pixels (``gles1.points_scene``) inside the model's bound."""
    start = time.perf_counter()
    converted, why = to_gles1(case.scene)
    if converted is None:
        skipped = {name: LayerResult("skip", why) for name in LAYERS}
        return CaseOutcome(_record(case, backend, "skip", why, skipped, None, {}, start))
    case = replace(case, scene=converted)
    scene = decode(converted, case.id)
    points, no_points = points_scene(converted)
    try:
        model = model_for(scene, backend, expected, ("pixels",))
        point_model = model_for(decode(points, case.id), backend, expected, ("pixels",)) if points else None
    except Exception as error:  # noqa: BLE001 - a model bug must not stop the run; it is a failure
        reason = f"the model raised {type(error).__name__}: {error}"
        failed = {name: LayerResult("fail", reason) for name in LAYERS}
        return CaseOutcome(_record(case, backend, "fail", reason, failed, None, {}, start))
    result = run_gl(scene, ("pixels",))
    observed = result.observation if result.status == "ok" else None
    counts = None
    if observed is None:
        verdict = {"skip": "skip", "crash": "crash", "timeout": "timeout"}.get(result.status, "fail")
        layers = {name: LayerResult(verdict, result.message) for name in LAYERS}
    else:
        layers = {"errors": compare_errors(case.scene, model.observation, observed),
                  "queries": compare_queries(case.scene, model.observation, observed)}
        layers["pixels"], counts = compare_pixels(model, observed)
        if points is None or point_model is None:
            layers["vertices"] = LayerResult("skip", f"no point scene: {no_points}")
        else:
            point_result = run_gl(decode(points, case.id), ("pixels",))
            if point_result.status == "ok" and point_result.observation is not None:
                layer, _ = compare_pixels(point_model, point_result.observation)
                layer.reason = f"each vertex's lit colour as a point: {layer.reason}" if layer.reason else ""
                layers["vertices"] = layer
            else:
                layers["vertices"] = LayerResult(point_result.status if point_result.status in ("crash", "timeout", "skip")
                                                 else "fail", point_result.message)
        layers = {name: layers[name] for name in LAYERS}
        if points is not None and point_model is not None and point_result.observation is not None:
            _judge_point_alternatives(case, point_model, layers["vertices"], point_result.observation, expected)
    _judge_alternatives(case, model, layers, observed, None, observed, expected)
    _apply_expectations(case, layers, expected)
    info = observed.info if observed is not None else {}
    return CaseOutcome(_verdict(case, backend, layers, counts, info, start), model, observed)


def model_for(scene: dict[str, Any], backend: str, expected: expectations.Expectations,
              passes: Sequence[str] = ("feedback", "pixels")) -> ModelRun:
    """The model's run of a decoded scene as it predicts ``backend``: that backend's shading
    (per vertex, or per pixel for a +glsl variant) and its expectations' rasterizer profile."""
    spec = BACKENDS.get(backend)
    return run_model(scene, passes, shading=spec.model_shading if spec else "gouraud",
                     rasterizer=expected.rasterizer, api=spec.api if spec else "gl")


def _record(case: Case, backend: str, verdict: str, reason: str, layers: dict[str, LayerResult],
            counts: PixelCounts | None, info: dict[str, str], start: float) -> dict[str, Any]:
    """One results.json case record (JSON-ready: NaN and Inf spelled as strings)."""
    vertices = layers["vertices"].detail
    return json_safe({
        "id": case.id, "backend": backend, "verdict": verdict, "reason": reason, "tags": case.tags,
        "spec": case.spec, "defined": case.defined, "description": case.description,
        "layers": {name: layer.as_json() for name, layer in layers.items()},
        "pixels": asdict(counts) if counts else None,
        "pixels_judged": judged_pixels(case, layers["pixels"].verdict),
        "vertices": {"count": vertices.get("count", 0), "max_abs_diff": vertices.get("max_abs_diff", 0.0)},
        "info": info,
        "duration_s": round(time.perf_counter() - start, 4),
    })


def json_safe(value: Any) -> Any:
    """``value`` with NaN and infinities spelled "NaN", "Inf", "-Inf" (JSON has none)."""
    if isinstance(value, float):
        return json_float(value)
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def _judge_alternatives(case: Case, model: ModelRun, layers: dict[str, LayerResult], state_obs: Observation | None,
                        feedback_obs: Observation | None, pixel_obs: Observation | None,
                        expected: expectations.Expectations) -> None:
    """Each failed layer (not a model error) that the deviations matching it with an alternative
    of ``ALTERNATIVES`` explain becomes xfail: it passes against their alternative (the errors
    or queries they free, or the hull of the spec's bounds and those of the model's runs of
    their scenes).  A layer that fails against the alternative too stays a fail, its reason
    saying so.  state_obs: the observation the errors and queries layers compared (the pixel
    pass's where the feedback pass is a known crash, not run)."""
    for name, layer in layers.items():
        deviations = [d for d in expected.matching(case, name) if d.alternative in ALTERNATIVES]
        if layer.verdict != "fail" or layer.detail.get(MODEL_ERROR) or not deviations:
            continue
        observed = {"errors": state_obs, "queries": state_obs, "vertices": feedback_obs, "pixels": pixel_obs}[name]
        if observed is None:
            continue
        judged = _against_alternatives(case, model, name, observed, deviations, expected)
        names = ", ".join(d.name for d in deviations)
        # undefined: every vertex the spec defines lies within the alternative's bounds, and the
        # others are the spec's own undefined ones (an array draw's unspecified current colour,
        # §2.8, tracked by a material, §2.14.3): the deviation explains what failed.
        if judged is not None and judged.verdict in ("pass", "ambiguous", "undefined", "xfail"):
            layer.reason = (f"known deviation {names}: {'; '.join(d.observed for d in deviations)} "
                            f"(frees: {' '.join(d.frees for d in deviations)}) ({layer.reason})")
            layer.verdict = "xfail"
        else:
            layer.reason = f"{layer.reason}; beyond what known deviation {names} frees"
            if name == "vertices" and judged is not None:
                # The vertices outside the alternative's bounds, which the report's term analysis
                # reads (report.terms.layer_suspects): not those the deviation explains.
                layer.detail["alternative_worst"] = judged.detail.get("worst", [])


def _against_alternatives(case: Case, model: ModelRun, layer: str, observed: Observation,
                          deviations: Sequence[expectations.Deviation],
                          expected: expectations.Expectations) -> LayerResult | None:
    """``layer`` judged against the alternatives of ``deviations`` together (None where their
    scenes' model runs do not line up with the case's)."""
    free = [ALTERNATIVES[d.alternative] for d in deviations if d.alternative]
    if layer == "errors":
        errors = list(model.observation.errors)
        for alternative in free:
            for i, code in (alternative.errors(case.scene["setup"] + case.scene["queries"] + case.scene["draw"])
                            if alternative.errors else {}).items():
                errors[i] = code if observed.errors[i] == code else errors[i]
        return compare_errors(case.scene, replace(model.observation, errors=errors), observed)
    passes = ("feedback", "pixels") if model.observation.feedback is not None else ("pixels",)   # ES: no feedback
    runs = [model, *(_scaled(run_model(decode(_for_api(alt, alternative.api or model.api), case.id), passes,
                                       shading=model.shading, rasterizer=expected.rasterizer,
                                       api=alternative.api or model.api),
                             alternative.scale_for(case.scene))
                     for alternative in free if alternative.scenes for alt in alternative.scenes(case.scene))]
    if layer == "queries":
        queries = list(model.observation.queries)
        for alternative in free:
            for i, value in (alternative.queries(case.scene) if alternative.queries else {}).items():
                if value is None or query_equal(case.scene["queries"][i], value, observed.queries[i]):
                    queries[i] = observed.queries[i]
        for i, call in enumerate(case.scene["queries"]):
            queries[i] = next((r.observation.queries[i] for r in runs
                               if query_equal(call, r.observation.queries[i], observed.queries[i])), queries[i])
        return compare_queries(case.scene, replace(model.observation, queries=queries), observed)
    hull = hull_run(runs)
    if hull is None:
        return None
    if layer == "vertices":
        exact = [d.alternative for d in expected.matching(case, "vertices") if d.alternative
                 and d.alternative not in ALTERNATIVES]
        judged = compare_vertices(hull, observed, exact)
        if judged.verdict == "undefined" and _undefined(hull) != _undefined(model):
            # A vertex the spec defines that only an alternative's scene leaves undefined is
            # still judged: the deviation frees its channels, not the whole colour.
            return replace(judged, verdict="fail", reason="the alternative leaves vertices undefined that the spec "
                                                          "defines")
        return judged
    return compare_pixels(hull, observed)[0]


def _undefined(run: ModelRun) -> list[bool]:
    """Whether each feedback vertex of ``run`` (and each of its optional ones) is REASON_UNDEFINED."""
    return [bool(r.reasons & REASON_UNDEFINED) for r in [*run.vertex_records, *run.optional_records] if r is not None]


def _judge_point_alternatives(case: Case, point_model: ModelRun, layer: LayerResult, observed: Observation,
                              expected: expectations.Expectations) -> None:
    """An ES vertex layer (the point scene's pixels) that fails, judged against the alternatives
    of the deviations matching the case's vertices or pixels: the hull of the point scenes of
    their alternative scenes (``_judge_alternatives`` does the same for the other layers)."""
    if layer.verdict != "fail" or layer.detail.get(MODEL_ERROR):
        return
    deviations = [d for name in ("vertices", "pixels") for d in expected.matching(case, name)
                  if d.alternative in ALTERNATIVES and ALTERNATIVES[d.alternative].scenes]
    runs = [point_model]
    for deviation in deviations:
        alternative = ALTERNATIVES[deviation.alternative or ""]
        for alt in (alternative.scenes(case.scene) if alternative.scenes else []):
            points, _ = points_scene(_for_api(alt, alternative.api or point_model.api))
            if points is not None:
                runs.append(_scaled(run_model(decode(points, case.id), ("pixels",), shading=point_model.shading,
                                              rasterizer=expected.rasterizer, api=alternative.api or point_model.api),
                                    alternative.scale_for(case.scene)))
    hull = hull_run(runs) if len(runs) > 1 else None
    if hull is None:
        return
    names = ", ".join(d.name for d in deviations)
    if compare_pixels(hull, observed)[0].verdict in ("pass", "ambiguous"):
        layer.reason = f"known deviation {names}: {'; '.join(d.observed for d in deviations)} ({layer.reason})"
        layer.verdict = "xfail"
    else:
        layer.reason = f"{layer.reason}; beyond what known deviation {names} frees"


def _for_api(scene: dict[str, Any], api: str) -> dict[str, Any]:
    """An alternative's scene as the profile ``api`` runs it (``gles1.es_alternative`` for ES)."""
    return es_alternative(scene) if api == "gles1" else scene


def _scaled(run: ModelRun, scale: float | None) -> ModelRun:
    """``run`` with its RGB pixel bounds multiplied by ``scale`` (an alternative that lit its
    scene with colours divided by it): a byte b of the divided scene stands for a colour in
    [b - 1/2, b + 1/2] / 255, so [lo, hi] becomes [floor(scale (lo - 1/2)), ceil(scale (hi + 1/2))],
    clamped to [0, 255]; alpha, never divided, is kept."""
    if scale is None or run.pixel_lo is None or run.pixel_hi is None:
        return run
    lo, hi = run.pixel_lo.astype(np.float64), run.pixel_hi.astype(np.float64)
    lo[..., :3] = np.floor(scale * (lo[..., :3] - 0.5))
    hi[..., :3] = np.ceil(scale * (hi[..., :3] + 0.5))
    return replace(run, pixel_lo=np.clip(lo, 0, 255).astype(np.uint8), pixel_hi=np.clip(hi, 0, 255).astype(np.uint8))


def _apply_expectations(case: Case, layers: dict[str, LayerResult], expected: expectations.Expectations) -> None:
    for name, layer in layers.items():
        for deviation in expected.matching(case, name):
            if layer.detail.get(MODEL_ERROR):
                break             # the model's own error: no deviation of the driver explains it
            if deviation.alternative in ALTERNATIVES:
                if layer.verdict == "pass" and deviation.names(case) and "pass" not in deviation.status:
                    layer.reason = f"known deviation {deviation.name} did not occur"
                    layer.verdict = "xpass"
                continue          # judged by _judge_alternatives
            if deviation.alternative or (not deviation.run and layer.verdict == NOT_RUN):
                continue          # already judged: exactly (compare_vertices) or not run
            if layer.verdict == "pass" and ("pass" in deviation.status or not deviation.names(case)):
                pass      # the deviation may or may not show in this layer (or this scene)
            elif layer.verdict in deviation.status:
                layer.reason = f"known deviation {deviation.name}: {deviation.observed} ({layer.reason})"
                layer.verdict = "xfail"
            elif layer.verdict == "pass":
                layer.reason = f"known deviation {deviation.name} did not occur"
                layer.verdict = "xpass"
            break


class _Workers:
    """One Worker per thread of the pool, for one backend."""

    def __init__(self, backend: str, timeout_s: float) -> None:
        self.backend, self.timeout_s = backend, timeout_s
        self.local = threading.local()
        self.all: list[Worker] = []
        self.lock = threading.Lock()

    def run(self, scene: dict[str, Any], passes: tuple[str, ...]) -> PassResult:
        worker = getattr(self.local, "worker", None)
        if worker is None:
            worker = self.local.worker = Worker(self.backend, self.timeout_s)
            with self.lock:
                self.all.append(worker)
        return worker.run(scene, passes)

    def close(self) -> None:
        for worker in self.all:
            worker.close()


def run(cases: Sequence[Case], config: RunConfig, progress: Callable[[dict[str, Any]], None] | None = None
        ) -> dict[str, Any]:
    """Run every case on every backend of ``config``; write the results; return results.json's data."""
    out = Path(config.out)
    out.mkdir(parents=True, exist_ok=True)
    journal = out / "results.jsonl"
    done: dict[tuple[str, str], dict[str, Any]] = {}
    if config.resume and journal.exists():
        done = {(r["id"], r["backend"]): r for r in _read_journal(journal)}
        # The journal again, of the finished records alone: a half line left by the kill would
        # swallow the first line appended after it, and the incomplete marks are run again.
        scratch = journal.with_name(journal.name + ".tmp")
        scratch.write_text("".join(json.dumps(r, allow_nan=False) + "\n" for r in done.values()))
        os.replace(scratch, journal)
    elif journal.exists():
        journal.unlink()
    started = time.time()
    lock = threading.Lock()
    with journal.open("a") as sink:
        for backend in config.backends:
            expected = expectations.load(backend)
            todo = [c for c in cases if (c.id, backend) not in done]
            workers = _Workers(backend, config.timeout_s)

            def one(case: Case, backend: str = backend, workers: _Workers = workers,
                    expected: expectations.Expectations = expected) -> None:
                with lock:
                    sink.write(json.dumps({"id": case.id, "backend": backend, "verdict": INCOMPLETE}) + "\n")
                    sink.flush()
                outcome = evaluate_case(case, backend, workers.run, expected, config.rerun_known)
                if config.all_artifacts or outcome.record["verdict"] != "pass":
                    _save_artifacts(out, backend, case, outcome)
                with lock:
                    sink.write(json.dumps(outcome.record, allow_nan=False) + "\n")
                    sink.flush()
                    done[(case.id, backend)] = outcome.record
                if progress:
                    progress(outcome.record)

            try:
                with ThreadPoolExecutor(max_workers=max(1, config.jobs)) as pool:
                    for future in [pool.submit(one, c) for c in todo]:
                        future.result()
            finally:
                workers.close()
    order = {c.id: i for i, c in enumerate(cases)}
    records = sorted(done.values(), key=lambda r: (config.backends.index(r["backend"])
                                                   if r["backend"] in config.backends else 99,
                                                   order.get(r["id"], 1 << 30)))
    results = {"backends": list(config.backends), "summary": summarize(records),
               "meta": _meta(config, time.time() - started), "cases": records}
    (out / "results.json").write_text(json.dumps(results, indent=1, allow_nan=False))
    write_junit(records, out / "junit.xml")
    return results


def _read_journal(path: Path) -> list[dict[str, Any]]:
    """The finished records of a journal, one per case and backend (its last line), in the order
    they finished: not a case whose last line marks it incomplete (the run died while it ran), nor
    a half-written line (a run killed mid-write leaves one)."""
    records: dict[tuple[str, str], dict[str, Any]] = {}
    for line in path.read_text().splitlines():
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            continue
        if not isinstance(record, dict) or "id" not in record or "backend" not in record:
            continue
        key = (record["id"], record["backend"])
        records.pop(key, None)
        if record.get("verdict") != INCOMPLETE:
            records[key] = record
    return list(records.values())


def judged_pixels(case: Case, verdict: str) -> bool:
    """Whether a case's pixel layer counts in the pixel figures: compared against the model's
    bound (pass, ambiguous or fail; not a known deviation, not undefined by the spec), and not
    one of the deliberately hard cases (family ``hard``)."""
    return verdict in ("pass", "ambiguous", "fail") and case.tags[0] != "hard"


def layer_verdicts(record: dict[str, Any]) -> dict[str, str]:
    """A case record's verdict per layer group (``compare.LAYER_GROUPS``: errors/queries, the
    worse of the two; vertices; pixels)."""
    layers = record.get("layers") or {}
    return {group: worst([layers[name]["verdict"] for name in names if name in layers] or ["skip"])
            for group, names in LAYER_GROUPS.items()}


def count_layers(records: Iterable[dict[str, Any]]) -> dict[str, dict[str, int]]:
    """{layer group: {verdict: cases}} of ``records`` (``layer_verdicts``)."""
    counts: dict[str, dict[str, int]] = {group: {} for group in LAYER_GROUPS}
    for r in records:
        for group, verdict in layer_verdicts(r).items():
            counts[group][verdict] = counts[group].get(verdict, 0) + 1
    return counts


def summarize(records: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Totals per backend and verdict, and per backend, layer group and verdict
    (``count_layers``); unexpected results; and the pixel counts of the judged pixel layers
    (``judged_pixels``), with the wide ones by reason."""
    summary: dict[str, Any] = {"total": len(records), "unexpected": 0, "by_backend": {}}
    for backend in dict.fromkeys(r["backend"] for r in records):
        summary["by_backend"][backend] = {"verdicts": {}, "pixels": asdict(PixelCounts()),
                                          "layers": count_layers(r for r in records if r["backend"] == backend)}
    for r in records:
        b = summary["by_backend"][r["backend"]]
        b["verdicts"][r["verdict"]] = b["verdicts"].get(r["verdict"], 0) + 1
        if r["verdict"] in UNEXPECTED:
            summary["unexpected"] += 1
        if r.get("pixels_judged") and r.get("pixels"):
            add_pixel_counts(b["pixels"], r["pixels"])
    return summary


def _meta(config: RunConfig, duration: float) -> dict[str, Any]:
    versions: dict[str, str] = {"python": platform.python_version(), "numpy": np.__version__}
    try:
        from importlib.metadata import version
        versions["PyOpenGL"] = version("PyOpenGL")
    except Exception:  # noqa: BLE001 - the package may be absent; the report says so
        versions["PyOpenGL"] = "not installed"
    return {"command": config.command or " ".join(sys.argv), "duration_s": round(duration, 2),
            "versions": versions, "jobs": config.jobs, "platform": platform.platform(),
            "scene_errors": list(config.scene_errors)}


def _save_artifacts(out: Path, backend: str, case: Case, outcome: CaseOutcome) -> None:
    model, actual = outcome.model, outcome.actual
    if model is None or model.observation.pixels is None:
        return
    arrays = {"expected": model.observation.pixels, "lo": model.pixel_lo, "hi": model.pixel_hi,
              "reasons": model.pixel_reasons}
    if actual is not None and actual.pixels is not None:
        arrays["actual"] = actual.pixels
    folder = out / "artifacts" / backend
    folder.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(folder / f"{slug(case.id)}.npz", **{k: v for k, v in arrays.items() if v is not None})
    outcome.record["artifacts"] = f"artifacts/{backend}/{slug(case.id)}.npz"


def write_junit(records: Sequence[dict[str, Any]], path: Path) -> None:
    """JUnit XML: a testsuite per backend, a testcase per case; unexpected verdicts are failures."""
    root = ElementTree.Element("testsuites")
    for backend in dict.fromkeys(r["backend"] for r in records):
        rows = [r for r in records if r["backend"] == backend]
        suite = ElementTree.SubElement(root, "testsuite", name=backend, tests=str(len(rows)),
                                       failures=str(sum(r["verdict"] in UNEXPECTED for r in rows)),
                                       skipped=str(sum(r["verdict"] == "skip" for r in rows)))
        for r in rows:
            family, _, name = r["id"].partition("/")
            case = ElementTree.SubElement(suite, "testcase", classname=f"{backend}.{family}", name=name or family,
                                          time=str(r["duration_s"]))
            if r["verdict"] in UNEXPECTED:
                ElementTree.SubElement(case, "failure", message=f"{r['verdict']}: {r['reason']}")
            elif r["verdict"] == "skip":
                ElementTree.SubElement(case, "skipped", message=r["reason"])
            elif r["verdict"] != "pass":
                ElementTree.SubElement(case, "system-out").text = f"{r['verdict']}: {r['reason']}"
    ElementTree.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
