"""The runner and the CLI: fault injection, resume, malformed input (docs/SUITE.md, "Running")."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conformance import catalogue, expectations
from conformance.compare import FLAT_UNSHADED, compare_vertices
from conformance.model import ModelRun, run_model
from conformance.observation import Observation
from conformance.runner import RunConfig, _read_journal, run, select
from conformance.scene import Case, decode, load_scene
from conformance.worker import Worker
from glfixed_ref.evaluate import REASON_UNDEFINED, REASON_ZERO_POW
from glfixed_ref.raster import RASTERIZERS, color_to_rgba8

ROOT = Path(__file__).resolve().parent.parent
SMALL = select(catalogue.all_cases(), ["lambert/*"])[:6]


def _tagged(case: Case, tag: str) -> Case:
    scene = {**case.scene, "name": case.scene["name"] + "-" + tag, "tags": [*case.scene["tags"], tag]}
    return Case.of(scene, case.id + "-" + tag)


def _cli(*args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "conformance", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=timeout)


@pytest.mark.gl
@pytest.mark.parametrize("backend, tag, verdict", [("faulty-crash", "crash-me", "crash"),
                                                   ("faulty-hang", "hang-me", "timeout")])
def test_a_crash_or_hang_is_recorded_and_the_run_goes_on(tmp_path: Path, backend: str, tag: str,
                                                        verdict: str) -> None:
    cases = [SMALL[0], _tagged(SMALL[1], tag), SMALL[2]]
    results = run(cases, RunConfig(backends=[backend], out=tmp_path, jobs=1, timeout_s=3))
    verdicts = {r["id"]: r["verdict"] for r in results["cases"]}
    assert verdicts[cases[1].id] == verdict
    assert verdicts[cases[0].id] not in ("crash", "timeout", "fail")
    assert verdicts[cases[2].id] not in ("crash", "timeout", "fail")     # a fresh worker took over
    assert results["summary"]["unexpected"] == 1
    assert len(_finished(tmp_path / "results.jsonl")) == 3
    junit = (tmp_path / "junit.xml").read_text()
    assert junit.count("<testcase") == 3 and junit.count("<failure") == 1


def _stable(results: dict) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in ("duration_s", "info")} for r in results["cases"]]


def _finished(journal: Path) -> list[dict]:
    """The journal's finished records (runner._read_journal: no incomplete mark, no half line)."""
    return _read_journal(journal) if journal.exists() else []


def _children(pid: int) -> list[int]:
    """The processes whose parent is ``pid`` (the runner's workers, each a session of its own)."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found


#: A slice with clip/'s GL_FLAT cases (whose clipped vertices carry uninitialised colours on
#: llvmpipe: clip/quads-overlapping-at-edge-flat flipped with the worker's history) and lambert/.
RESUME_ARGS = ["run", "--select", "clip/*", "--select", "lambert/*", "--jobs", "2", "--no-report"]


#: A run of the CLI whose cases after the first ``allowed`` never return (a fault injected in its
#: own process: runner.evaluate_case held on an event nobody sets), so a kill lands at a known
#: point however fast the cases run or however loaded the machine is.
HELD_RUN = """
import itertools, runpy, sys, threading
import conformance.runner as runner
allowed, real, count, lock = int(sys.argv[1]), runner.evaluate_case, itertools.count(1), threading.Lock()
def held(*args, **kwargs):
    with lock:
        n = next(count)
    if n > allowed:
        threading.Event().wait()
    return real(*args, **kwargs)
runner.evaluate_case = held
sys.argv = ["conformance", *sys.argv[2:]]
runpy.run_module("conformance", run_name="__main__")
"""


def _held(journal: Path, point: int) -> bool:
    """Whether the journal has ``point`` finished records and ends in a held case's mark."""
    text = journal.read_text() if journal.exists() else ""
    return (len(_finished(journal)) == point and text.endswith("\n")
            and json.loads(text.splitlines()[-1])["verdict"] == "incomplete")


@pytest.mark.gl
def test_killed_run_resumes_to_the_same_results(tmp_path: Path) -> None:
    """kill -9 of the run's process group at several points (after 3, 14 and 30 of 52 cases;
    the second time its workers are killed first, as when a whole job is killed), each time
    resumed, gives the records of an uninterrupted run: a case running at a kill (its journal
    mark written, its record not) is run again, and no case's verdict depends on what ran
    before it. The run is held at each point (HELD_RUN) rather than raced."""
    whole = _cli(*RESUME_ARGS, "--out", str(tmp_path / "whole"))
    assert whole.returncode == 0, whole.stderr
    out = tmp_path / "killed"
    journal = out / "results.jsonl"
    for step, (point, workers_first) in enumerate([(3, False), (14, True), (30, False)]):
        allowed = point - len(_finished(journal))
        process = subprocess.Popen([sys.executable, "-c", HELD_RUN, str(allowed), *RESUME_ARGS, "--out", str(out),
                                    *(["--resume"] if step else [])], cwd=ROOT,
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        deadline = time.time() + 120
        while time.time() < deadline and not _held(journal, point):
            time.sleep(0.02)
        if workers_first:
            for child in _children(process.pid):
                try:
                    os.killpg(child, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            time.sleep(0.05)
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
        assert _held(journal, point), "the run was not held at its point"
        assert not (out / "results.json").exists()
    resumed = _cli(*RESUME_ARGS, "--out", str(out), "--resume")
    assert resumed.returncode == 0, resumed.stderr
    assert _stable(json.loads((out / "results.json").read_text())) == \
        _stable(json.loads((tmp_path / "whole" / "results.json").read_text()))
    assert len(_finished(journal)) == 52


@pytest.mark.gl
def test_a_case_the_run_died_in_is_run_again(tmp_path: Path) -> None:
    """The journal marks a case incomplete when it starts (piglit's way): a run killed there
    leaves the mark, or a half-written record, and --resume runs that case again rather than
    reading either as its verdict; the journal then holds one finished record per case."""
    cases = SMALL[:3]
    config = RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1)
    first = run(cases, config)
    lines = (tmp_path / "results.jsonl").read_text().splitlines()
    assert [json.loads(line)["verdict"] for line in lines[::2]] == ["incomplete"] * 3
    finished = [json.loads(line) for line in lines[1::2]]
    # A run that died in the second case (its worker killed as it was) and in the third's record.
    (tmp_path / "results.jsonl").write_text(
        lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n" + lines[4] + "\n" + lines[5][:40])
    resumed = run(cases, replace(config, resume=True))
    assert _stable(resumed) == _stable(first)
    again = (tmp_path / "results.jsonl").read_text().splitlines()
    assert sorted(json.loads(line)["id"] for line in again if json.loads(line)["verdict"] != "incomplete") == \
        sorted(r["id"] for r in finished)
    assert all(json.loads(line) for line in again)          # no half line left


@pytest.mark.parametrize("content, message", [
    ("{not json", "not JSON"),
    ('{"name": "x", "size": [8, 8], "tags": ["x"], "setup": [["glLightf", "GL_LIHGT0", "GL_SPOT_CUTOFF", 4]],'
     ' "queries": [], "draw": []}', "did you mean GL_LIGHT0"),
    ('{"name": "x", "size": [8, 8], "tags": ["x"], "setup": [["glNoSuchCall"]], "queries": [], "draw": []}',
     "glNoSuchCall"),
    ('{"name": "x", "size": [8, 8], "tags": [], "setup": [], "queries": [], "draw": []}', "tags: expected a non-empty list"),
])
def test_a_malformed_scene_file_exits_2_with_a_message(tmp_path: Path, content: str, message: str) -> None:
    """The file alone is run (no catalogue), so the exit comes at once."""
    path = tmp_path / "bad.json"
    path.write_text(content)
    result = _cli("run", "--scene", str(path), "--out", str(tmp_path / "out"), timeout=60)
    assert result.returncode == 2
    assert str(path) in result.stderr and message in result.stderr
    assert "Traceback" not in result.stderr


GOOD_SCENE = {"name": "good", "size": [8, 8], "tags": ["x"], "setup": [], "queries": [],
              "draw": [["glBegin", "GL_POINTS"], ["glVertex3f", 0, 0, 0], ["glEnd"]]}


@pytest.mark.gl
@pytest.mark.parametrize("bad, message", [
    ({"name": "bad", "setup": [["glNoSuchCall"]]}, "glNoSuchCall"),
    ({"name": "bad", "tags": []}, "tags: expected a non-empty list"),       # runner.judged_pixels reads tags[0]
    ({}, "'good' is also the name of"),                                     # its id, scene/good, is taken
])
def test_a_malformed_scene_file_loses_nothing_else(tmp_path: Path, bad: dict, message: str) -> None:
    """docs/SUITE.md, "Scene files": a wrong scene file gets its message, "the file is left out and
    nothing else is": the good scene beside it runs (alone: no catalogue), results.json and the report name the bad
    one, and the exit is 2."""
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "a-good.json").write_text(json.dumps(GOOD_SCENE))
    (tmp_path / "scenes" / "b-bad.json").write_text(json.dumps({**GOOD_SCENE, **bad}))
    out = tmp_path / "out"
    result = _cli("run", "--scene", str(tmp_path / "scenes"), "--out", str(out))
    assert result.returncode == 2, result.stdout + result.stderr
    assert "b-bad.json" in result.stderr and message in result.stderr and "Traceback" not in result.stderr
    results = json.loads((out / "results.json").read_text())
    assert [r["id"] for r in results["cases"]] == ["scene/good"] and results["cases"][0]["verdict"] == "pass"
    assert len(results["meta"]["scene_errors"]) == 1 and message in results["meta"]["scene_errors"][0]
    index = (out / "index.html").read_text()
    assert "1 scene file(s) not loaded" in index and message.replace("'", "&#39;") in index
    listed = _cli("list", "--scene", str(tmp_path / "scenes"))
    assert listed.returncode == 2 and listed.stdout.split() == ["scene/good"]


def test_scene_files_run_alone_unless_the_catalogue_is_asked_for(tmp_path: Path) -> None:
    """Like pytest's paths: ``--scene`` replaces the catalogue, ``--catalogue`` adds it back,
    and ``--select`` picks among what is taken."""
    (tmp_path / "good.json").write_text(json.dumps(GOOD_SCENE))
    catalogue_ids = [c.id for c in catalogue.all_cases()]
    alone = _cli("list", "--scene", str(tmp_path / "good.json"))
    assert alone.returncode == 0 and alone.stdout.split() == ["scene/good"]
    both = _cli("list", "--scene", str(tmp_path / "good.json"), "--catalogue")
    assert both.returncode == 0 and both.stdout.split() == [*catalogue_ids, "scene/good"]
    picked = _cli("list", "--scene", str(tmp_path / "good.json"), "--catalogue", "--select", "hard/*")
    assert picked.stdout.split() == [i for i in catalogue_ids if i.startswith("hard/")]
    assert _cli("list").stdout.split() == catalogue_ids
    empty = _cli("run", "--scene", str(tmp_path / "no-such-folder"), "--out", str(tmp_path / "out"))
    assert empty.returncode == 2 and "cannot read the file" in empty.stderr
    (tmp_path / "empty").mkdir()
    nothing = _cli("run", "--scene", str(tmp_path / "empty"), "--out", str(tmp_path / "out"))
    assert nothing.returncode == 2 and "no scene file in" in nothing.stderr and "Traceback" not in nothing.stderr


def test_bad_usage_exits_2() -> None:
    result = _cli("run", "--backend", "no-such-backend")
    assert result.returncode == 2 and "unknown backend" in result.stderr
    assert _cli("show", "no/such-case").returncode == 2


def test_list_and_show() -> None:
    listed = _cli("list", "--select", "hard/*").stdout.split()
    assert listed and all(i.startswith("hard/") for i in listed)
    shown = _cli("show", "lambert/angle-0-smooth")
    assert shown.returncode == 0, shown.stderr
    assert '"glBegin"' in shown.stdout or "glDrawArrays" in shown.stdout
    assert "diffuse" in shown.stdout      # the term-by-term breakdown


def test_scene_folder_lists_its_files(tmp_path: Path) -> None:
    """``--scene DIR`` takes every ``*.json`` in the folder, in name order."""
    for name in ("b-scene", "a-scene"):
        scene = {"name": name, "size": [8, 8], "tags": ["x"], "setup": [], "queries": [],
                 "draw": [["glBegin", "GL_POINTS"], ["glVertex3f", 0, 0, 0], ["glEnd"]]}
        (tmp_path / f"{name}.json").write_text(json.dumps(scene))
    (tmp_path / "notes.txt").write_text("not a scene")
    listed = _cli("list", "--scene", str(tmp_path)).stdout.split()
    assert listed == ["scene/a-scene", "scene/b-scene"]


def test_a_deviation_applies_to_any_scene_with_its_calls() -> None:
    """A known deviation with ``when`` applies to a scene the catalogue never had whose calls hold
    its trigger in order (Mesa's back colour material: glColorMaterial(GL_BACK, ..) with
    GL_COLOR_MATERIAL on), and not to one that tracks the front only."""
    def scene(face: str, enable_first: bool) -> Case:
        calls = [["glColorMaterial", face, "GL_DIFFUSE"], ["glEnable", "GL_COLOR_MATERIAL"]]
        return Case.of({"name": "mine", "size": [8, 8], "tags": ["mine"], "queries": [],
                        "setup": [["glEnable", "GL_LIGHTING"], *(calls[::-1] if enable_first else calls)],
                        "draw": [["glBegin", "GL_POINTS"], ["glVertex3f", 0, 0, 0], ["glEnd"]]}, "scene/mine")

    known = expectations.load("osmesa-llvmpipe")
    for enable_first in (False, True):
        assert [d.name for d in known.matching(scene("GL_BACK", enable_first), "pixels")] == ["back-color-material"]
        assert known.matching(scene("GL_FRONT", enable_first), "pixels") == []


@pytest.mark.parametrize("face, inside, deviates", [("GL_BACK", True, True), ("GL_BACK", False, False),
                                                    ("GL_FRONT", True, False)])
def test_a_back_material_between_begin_and_end_is_mesas_known_deviation(face: str, inside: bool, deviates: bool) -> None:
    """glMaterialfv for the back face between glBegin and glEnd triggers Mesa's known deviation;
    the same call outside a primitive, or for the front face, does not."""
    material = ["glMaterialfv", face, "GL_DIFFUSE", [0.2, 0.7, 0.5, 1.0]]
    primitive = [["glBegin", "GL_TRIANGLES"], ["glVertex3f", 0, 0, 0], *([material] if inside else []),
                 ["glVertex3f", 1, 0, 0], ["glVertex3f", 0, 1, 0], ["glEnd"]]
    draw = primitive if inside else [*primitive, material, *primitive]
    mine = Case.of({"name": "mine", "size": [8, 8], "tags": ["mine"], "queries": [], "setup": [], "draw": draw}, "scene/mine")
    names = [d.name for d in expectations.load("osmesa-llvmpipe").matching(mine, "pixels")]
    assert names == (["back-material-in-primitive"] if deviates else [])


@pytest.mark.parametrize("setup, trigger", [
    ([["glLightf", "GL_LIGHT0", "GL_POSITION", 1.0]], "scalar-form-of-vector-pname"),
    ([["glMateriali", "GL_FRONT", "GL_DIFFUSE", 1]], "scalar-form-of-vector-pname"),
    ([["glLightModelf", "GL_LIGHT_MODEL_AMBIENT", 0.5]], "scalar-form-of-vector-pname"),
    ([["glLightf", "GL_LIGHT0", "GL_SPOT_EXPONENT", 2.0], ["glMaterialf", "GL_FRONT", "GL_SHININESS", 9.0]], None),
    ([["glMaterialfv", "GL_FRONT", "GL_DIFFUSE", [1, 0, 0, 1]], ["glColor4f", 0, 1, 0, 1], ["glEnable", "GL_COLOR_MATERIAL"]],
     "color-material-enabled-after-material"),
    ([["glMaterialfv", "GL_FRONT", "GL_DIFFUSE", [1, 0, 0, 1]], ["glEnable", "GL_COLOR_MATERIAL"], ["glColor4f", 0, 1, 0, 1]], None),
    ([["glVertex4f", 0, 0, 0, 2]], None),
    ([["glEnable", "GL_LIGHTING"], ["glLightfv", "GL_LIGHT0", "GL_POSITION", [0, 0, 1, 1]], ["glVertex4f", 0, 0, 0, 2]],
     ["vertex-w-not-one", "lighting-enabled"]),
    ([["glEnable", "GL_LIGHTING"], ["glLightModeli", "GL_LIGHT_MODEL_LOCAL_VIEWER", 1], ["glVertex4f", 0, 0, 0, 2]],
     ["vertex-w-not-one", "lighting-enabled"]),
    ([["glEnable", "GL_LIGHTING"], ["glVertex4f", 0, 0, 0, 2]], "lighting-enabled"),
    ([["glEnable", "GL_LIGHTING"], ["glLightfv", "GL_LIGHT0", "GL_POSITION", [0, 0, 1, 1]], ["glVertex4fv", [0, 0, 0, 1]]],
     "lighting-enabled"),
    ([["glPointSize", 2.5]], ["wide-points", "fractional-point-size"]),
    ([["glPointSize", 3.0]], "wide-points"),
    ([["glMaterialfv", "GL_FRONT", "GL_SPECULAR", [0.5, 0.5, 0.5, 1]], ["glLightf", "GL_LIGHT0", "GL_LINEAR_ATTENUATION", 0.5]],
     "zero-shininess-attenuated"),
    ([["glLightf", "GL_LIGHT0", "GL_LINEAR_ATTENUATION", 0.5]], None),
    ([["glMaterialfv", "GL_FRONT", "GL_SPECULAR", [0.5, 0.5, 0.5, 1]], ["glLightf", "GL_LIGHT1", "GL_LINEAR_ATTENUATION", 0.5]],
     None),
    ([["glMaterialfv", "GL_FRONT", "GL_SPECULAR", [0.5, 0.5, 0.5, 1]], ["glLightf", "GL_LIGHT0", "GL_LINEAR_ATTENUATION", 0.0]],
     None),
    ([["glMaterialfv", "GL_FRONT", "GL_SPECULAR", [0.5, 0.5, 0.5, 1]], ["glLightfv", "GL_LIGHT0", "GL_SPECULAR", [0, 0, 0, 1]],
      ["glLightf", "GL_LIGHT0", "GL_SPOT_CUTOFF", 30.0]], None),
    ([["glMaterialf", "GL_FRONT", "GL_SHININESS", 5.0], ["glColor4f", 0, 1, 0, 1], ["glEnable", "GL_COLOR_MATERIAL"]], None),
    ([["glLightf", "GL_LIGHT0", "GL_SPOT_CUTOFF", 30.0], ["glMaterialf", "GL_FRONT", "GL_SHININESS", 5.0]], None),
    ([["glPushAttrib", "GL_ENABLE_BIT"], ["glDisable", "GL_LIGHT0"], ["glPopAttrib"]], "pop-attrib-incomplete"),
    ([["glPushAttrib", 0xFFFFFFFF], ["glColor4f", 0, 1, 0, 1], ["glPopAttrib"]], "pop-attrib-incomplete"),
    ([["glPushAttrib", "GL_LIGHTING_BIT"], ["glEnable", 0x4003], ["glPopAttrib"]], "pop-attrib-incomplete"),
    ([["glPushAttrib", "GL_LIGHTING_BIT"], ["glPushAttrib", "GL_POINT_BIT"], ["glMaterialf", "GL_FRONT", "GL_SHININESS", 5.0],
      ["glPopAttrib"], ["glPopAttrib"]], "pop-attrib-incomplete"),
    ([["glPushAttrib", "GL_CURRENT_BIT"], ["glMaterialf", "GL_FRONT", "GL_SHININESS", 5.0], ["glPopAttrib"]], None),
    ([["glPushAttrib", "GL_ENABLE_BIT"], ["glEnable", "GL_NORMALIZE"], ["glPopAttrib"]], None),
    ([["glPushAttrib", "GL_LIGHTING_BIT"], ["glPopAttrib"], ["glMaterialf", "GL_FRONT", "GL_SHININESS", 5.0]], None),
    ([["glBlendFunc", "GL_ONE", "GL_SRC_ALPHA_SATURATE"]], "blend-destination-saturate"),
    ([["glBlendFunc", "GL_SRC_ALPHA_SATURATE", "GL_ONE"]], None),
    ([["glEnable", "GL_POLYGON_OFFSET_FILL"], ["glPolygonOffset", 1.0, 1.0]], "polygon-offset-enabled"),
    ([["glPolygonOffset", 1.0, 1.0]], None),
    ([["glEnable", "GL_NORMAL_ARRAY"]], "client-array-cap"),
    ([["glDisable", 0x8078]], "client-array-cap"),
    ([["glEnable", "GL_FOG_COORDINATE_ARRAY"]], "client-array-cap"),
    ([["glEnableClientState", "GL_NORMAL_ARRAY"], ["glDisableClientState", "GL_COLOR_ARRAY"]], None),
    # snorm-normal-array-draw: an array draw of an enabled GL_BYTE/GL_SHORT/GL_INT normal array,
    # outside a display list (glArrayElement and a compiled draw take the spec's rule in Mesa).
    *((calls, trigger) for pointer_type, draw_call, around, enable, trigger in [
        ("GL_BYTE", ["glDrawArrays", "GL_TRIANGLES", 0, 3], False, "glEnableClientState", "snorm-normal-array-draw"),
        ("GL_SHORT", ["glDrawElements", "GL_TRIANGLES", 3, "GL_UNSIGNED_BYTE", [0, 1, 2]], False, "glEnableClientState",
         "snorm-normal-array-draw"),
        ("GL_INT", ["glDrawArrays", "GL_TRIANGLES", 0, 3], False, "glEnableClientState", "snorm-normal-array-draw"),
        ("GL_BYTE", ["glDrawArrays", "GL_TRIANGLES", 0, 3], False, "glEnable", ["client-array-cap", "snorm-normal-array-draw"]),
        ("GL_FLOAT", ["glDrawArrays", "GL_TRIANGLES", 0, 3], False, "glEnableClientState", None),
        ("GL_BYTE", ["glArrayElement", 0], False, "glEnableClientState", None),
        ("GL_BYTE", ["glDrawArrays", "GL_TRIANGLES", 0, 3], True, "glEnableClientState", None),
        ("GL_BYTE", ["glDrawArrays", "GL_TRIANGLES", 0, 3], False, None, None)]
      for calls in [[["glVertexPointer", 2, "GL_FLOAT", 0, [[0, 0], [1, 0], [0, 1]]],
                     ["glNormalPointer", pointer_type, 0, [[0, 0, 1]] * 3], ["glEnableClientState", "GL_VERTEX_ARRAY"],
                     *([[enable, "GL_NORMAL_ARRAY"]] if enable else []),
                     *([["glNewList", 1, "GL_COMPILE"], draw_call, ["glEndList"]] if around else [draw_call])]]),
])
def test_each_trigger_reads_its_calls(setup: list, trigger: str | list[str] | None) -> None:
    """Each trigger of ``expectations.TRIGGERS`` fires on the calls that reveal its deviation
    (in this order, before points are drawn), and no other fires on these calls: none where the
    deviation cannot change a byte (no specular material or light, w != 1 with no positional
    light or local viewer, shininess is no tracked parameter)."""
    calls = [*setup, ["glBegin", "GL_POINTS"], ["glVertex3f", 0, 0, 0], ["glEnd"]]
    fired = [name for name, fires in expectations.TRIGGERS.items() if fires(calls)]
    assert fired == (trigger if isinstance(trigger, list) else [trigger] if trigger else [])


def test_rasterizer_profiles_of_the_backends() -> None:
    """The measured drivers' pixel predictions follow their profiles; a backend the project has
    not measured (a GPU through egl-device) gets the generic one, whose bounds assume the least
    sub-pixel precision GL allows (4 bits), not llvmpipe's exact 8-bit snapping."""
    profiles = {b: expectations.load(b).rasterizer for b in ("osmesa-llvmpipe", "egl-llvmpipe", "osmesa-softpipe", "egl-device",
                                                              "egl-llvmpipe-gles1", "angle-swiftshader")}
    assert profiles == {"osmesa-llvmpipe": "llvmpipe", "egl-llvmpipe": "llvmpipe", "osmesa-softpipe": "softpipe",
                        "egl-device": "generic", "egl-llvmpipe-gles1": "llvmpipe", "angle-swiftshader": "swiftshader"}
    assert RASTERIZERS["generic"].subpixel_bits == 4 and not RASTERIZERS["generic"].exact_snapping



@pytest.mark.gl
def test_flat_feedback_deviation_covers_vertices_clipping_made_at_the_far_plane(tmp_path: Path) -> None:
    """Mesa's flat-feedback deviation: each vertex reports its own colour, and a vertex clipping
    made carries uninitialised colours.  Clipping makes vertices on the viewport's border and at
    the depth range's ends (window z = 0 and 1): in this scene (random scene 17039's last draw)
    llvmpipe reports zeros or garbage at window z = 1, beside a vertex of the strip that lies
    there, and the case is the known deviation, not a failure."""
    case = load_scene(ROOT / "tests" / "data" / "flat-quad-strip-through-far-plane.json")
    results = run([case], RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1))
    (record,) = results["cases"]
    assert record["verdict"] == "xfail", record["reason"]
    assert record["layers"]["vertices"]["reason"].startswith("each vertex reports its own colour")


@pytest.mark.gl
def test_flat_feedback_deviation_excuses_no_vertex_of_a_smooth_primitive(tmp_path: Path) -> None:
    """The flat-feedback deviation's trigger is GL_FLAT: a SMOOTH colour-material triangle whose
    vertices lie on the viewport's border (tests/data/smooth-color-material-border.json) is judged
    as without it.  §2.14.1 with §2.14.3: ambient 0.2 c (the scene's) + 0 + diffuse 1 · 1 · c, so
    the first vertex (c = 0.5, 0.25, 0.25) is (0.6, 0.3, 0.3): llvmpipe passes; faulty-offby's
    diffuse × 1.02 gives 0.61 there, and the flat alternative listed for it does not excuse it."""
    case = load_scene(ROOT / "tests" / "data" / "smooth-color-material-border.json")
    results = run([case], RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1))
    (record,) = results["cases"]
    assert record["layers"]["vertices"]["verdict"] == "pass", record["reason"]
    scene = decode(case.scene, case.id)
    model = run_model(scene)
    assert model.flat == [False, False, False]
    np.testing.assert_allclose(model.observation.feedback[0].vertices[0, 3:], [0.6, 0.3, 0.3, 1.0], atol=1e-6)
    with Worker("faulty-offby") as worker:
        observed = worker.run(scene, ("feedback",)).observation
    assert observed is not None
    np.testing.assert_allclose(observed.feedback[0].vertices[0, 3:6], [0.61, 0.305, 0.305], atol=1e-6)
    assert compare_vertices(model, observed, [FLAT_UNSHADED]).verdict == "fail"


@pytest.mark.gl
@pytest.mark.parametrize("specular, verdict", [(None, "pass"), ([0.5, 0.5, 0.5, 1.0], "ambiguous")])
def test_a_reason_is_ambiguous_only_where_its_bound_admits_several_bytes(tmp_path: Path, specular: list | None,
                                                                        verdict: str) -> None:
    """Light 0 at direction (1, 0, 0), the normal (1, 0, -1) (not normalised): n.VP = 1 and
    h = VP + (0, 0, 1) = (1, 0, 1), so n.h = 0 and the power is 0^0 at the default shininess 0
    (§2.14.1; the spec does not settle it).  Under the default black specular material the term
    is 0 either way: 0.2 · 0.2 + 0.8 · 1 = 0.84, byte 214 (§2.14.9) and no other, so the vertex
    layer passes; with a specular material of 0.5 the term is 0 or 0.5 and it is ambiguous."""
    material = [] if specular is None else [["glMaterialfv", "GL_FRONT", "GL_SPECULAR", specular]]
    case = Case.of({"name": "zero-power", "size": [8, 8], "tags": ["specular"], "queries": [],
                    "setup": [["glDisable", "GL_DITHER"], ["glEnable", "GL_LIGHTING"], ["glEnable", "GL_LIGHT0"],
                              ["glLightfv", "GL_LIGHT0", "GL_POSITION", [1, 0, 0, 0]], *material],
                    "draw": [["glNormal3f", 1, 0, -1], ["glBegin", "GL_TRIANGLES"], ["glVertex3f", -0.5, -0.5, 0],
                             ["glVertex3f", 0.5, -0.5, 0], ["glVertex3f", 0, 0.5, 0], ["glEnd"]]}, "scene/zero-power")
    results = run([case], RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1))
    (record,) = results["cases"]
    vertices = record["layers"]["vertices"]
    assert vertices["verdict"] == verdict, vertices["reason"]
    records = run_model(decode(case.scene, case.id)).vertex_records
    assert all(r is not None and r.reasons & REASON_ZERO_POW for r in records)
    if specular is None:
        assert all(r is not None and np.all(color_to_rgba8(r.lo) == color_to_rgba8(r.hi)) for r in records)
        assert all(r is not None and color_to_rgba8(r.lo)[0] == 214 for r in records)


#: Light 0 at (0, 0, 0.5) (eye coordinates: the modelview is the identity) and two triangles,
#: the first with a vertex exactly there: §2.14.1 gives that vertex no VP_pli (unit(P_pli - V)
#: of a zero vector), so its colour is undefined; the five others are defined.
_AT_LIGHT = {"name": "vertex-at-light", "size": [16, 16], "tags": ["light"], "queries": [],
             "setup": [["glDisable", "GL_DITHER"], ["glEnable", "GL_LIGHTING"], ["glEnable", "GL_LIGHT0"],
                       ["glLightfv", "GL_LIGHT0", "GL_POSITION", [0, 0, 0.5, 1]]],
             "draw": [["glNormal3f", 0, 0, 1], ["glBegin", "GL_TRIANGLES"],
                      ["glVertex3f", 0, 0, 0.5], ["glVertex3f", 0.5, 0, 0], ["glVertex3f", 0, 0.5, 0],
                      ["glVertex3f", -0.5, -0.5, 0], ["glVertex3f", -0.2, -0.5, 0], ["glVertex3f", -0.5, -0.2, 0],
                      ["glEnd"]]}


@pytest.mark.gl
def test_an_undefined_vertex_leaves_the_others_judged(tmp_path: Path) -> None:
    """One vertex at a positional light is undefined (the layer says so), and the five beside it
    are still judged: at (-0.5, -0.5, 0), VP = (0.5, 0.5, 0.5) / 0.866 and n.VP = 0.57735, so the
    colour is 0.2 · 0.2 + 0.8 · 0.57735 = 0.50188 (§2.14.1, the default material and light 0):
    llvmpipe gives it (the layer is undefined), faulty-offby's diffuse × 1.02 (0.51112) fails."""
    case = Case.of(_AT_LIGHT, "scene/vertex-at-light")
    scene = decode(case.scene, case.id)
    model = run_model(scene)
    defined = [r for r in model.vertex_records if r is not None and not r.reasons & REASON_UNDEFINED]
    assert len(defined) == 5
    np.testing.assert_allclose(model.observation.feedback[1].vertices[0, 3:6], 0.50188, atol=1e-5)
    verdicts = {}
    for backend in ("osmesa-llvmpipe", "faulty-offby"):
        with Worker(backend) as worker:
            observed = worker.run(scene, ("feedback",)).observation
        assert observed is not None
        verdicts[backend] = compare_vertices(model, observed).verdict
    assert verdicts == {"osmesa-llvmpipe": "undefined", "faulty-offby": "fail"}


@pytest.mark.gl
def test_a_known_deviation_beside_undefined_vertices_is_the_known_deviation(tmp_path: Path) -> None:
    """glColorMaterial(GL_BACK, GL_AMBIENT_AND_DIFFUSE), two-sided lighting, light 0's defaults:
    a back-facing triangle from a colour array (0.2, 0.6, 0.4, 1) with n = (0, 0, -1), lit with
    -n (§2.14.1): n.VP = 1, so its colour is 0.2 · c + 1 · c = (0.24, 0.72, 0.48), alpha the
    diffuse's 1.  The array draw leaves the current colour, and with it the tracked back material,
    unspecified (§2.8; §2.14.3), so the next, back-facing triangle's colours are undefined; the
    front material tracks nothing, so the last, front-facing triangle's are defined: the default
    front material and light 0, 0.2 · 0.2 + 0.8 · 1 = 0.84, alpha 1.  llvmpipe's first triangle
    is the known deviation back-color-material (green and blue wrong, red right); the undefined
    ones beside it leave the layer the known deviation, not a failure."""
    case = load_scene(ROOT / "tests" / "data" / "back-color-material-after-array-draw.json")
    model = run_model(decode(case.scene, case.id))
    np.testing.assert_allclose(model.observation.feedback[0].vertices[:, 3:], [[0.24, 0.72, 0.48, 1.0]] * 3, atol=1e-6)
    np.testing.assert_allclose(model.observation.feedback[2].vertices[:, 3:], [[0.84, 0.84, 0.84, 1.0]] * 3, atol=1e-6)
    undefined = [bool(r.reasons & REASON_UNDEFINED) for r in model.vertex_records if r is not None]
    assert undefined == [False] * 3 + [True] * 3 + [False] * 3
    results = run([case], RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1))
    (record,) = results["cases"]
    vertices = record["layers"]["vertices"]
    assert vertices["verdict"] == "xfail", record["reason"]
    assert "known deviation back-color-material" in vertices["reason"]
    assert "3 of 9 vertex colours outside the model's bound" in vertices["reason"]


@pytest.mark.gl
def test_slivers_llvmpipe_culls_otherwise_than_the_model_pass(tmp_path: Path) -> None:
    """§3.5.1: a polygon's facing is the sign of its window area, which float32 rounding decides
    for a sliver.  In this scene (random scene 23000's, ``--dense``) llvmpipe returns two slivers
    that the model's float64 area culls and culls two that it keeps: the model keeps the first as
    polygons GL may return and marks the second's vertices droppable, so the case passes."""
    case = load_scene(ROOT / "tests" / "data" / "sliver-facing.json")
    results = run([case], RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1))
    (record,) = results["cases"]
    assert record["layers"]["vertices"]["verdict"] == "pass", record["reason"]
    assert record["layers"]["pixels"]["verdict"] == "pass", record["reason"]


def _zero_area_deviation(tmp_path: Path, name: str) -> tuple[ModelRun, Observation]:
    """Run tests/data/``name``.json on llvmpipe through the runner, check that its vertex layer is
    the known deviation of a zero-area triangle (and its pixels hold), and return the model's run
    and GL's feedback of it, to compare without the alternatives."""
    case = load_scene(ROOT / "tests" / "data" / f"{name}.json")
    results = run([case], RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1))
    (record,) = results["cases"]
    assert record["layers"]["vertices"]["verdict"] == "xfail", record["reason"]
    assert "zero-area triangle takes the other face's colours" in record["layers"]["vertices"]["reason"]
    assert record["layers"]["pixels"]["verdict"] in ("pass", "ambiguous")
    scene = decode(case.scene, case.id)
    with Worker("osmesa-llvmpipe") as worker:
        observed = worker.run(scene, ("feedback",)).observation
    assert observed is not None
    return run_model(scene), observed


@pytest.mark.gl
def test_a_zero_area_piece_of_a_two_sided_quad_is_the_known_deviation(tmp_path: Path) -> None:
    """A sphere's pole drawn as a quad strip with the pole repeated (quads a, P, P, b) under
    two-sided lighting: llvmpipe returns the zero-area triangle of each quad with the back
    colours (each triangle of its split taking the facing of its own area, where §2.14.1 gives
    the quad one facing).  compare_vertices tests that exactly: the case is the known deviation,
    and without it (no alternatives) a failure."""
    model, observed = _zero_area_deviation(tmp_path, "pole-quad-strip-two-sided")
    assert compare_vertices(model, observed).verdict == "fail"


@pytest.mark.gl
def test_a_zero_area_triangle_kept_by_front_culling_is_the_known_deviation(tmp_path: Path) -> None:
    """Under GL_FLAT, two-sided lighting and glCullFace(GL_FRONT), llvmpipe keeps a zero-area
    triangle (§3.5.1: a zero sign is back facing) but returns it lit with the front colours, each
    vertex its own (random scene 24501's triangles, ``--dense``).  The case is the two known
    deviations at once; without them (no alternatives), and with the flat one alone, a failure."""
    model, observed = _zero_area_deviation(tmp_path, "zero-area-triangle-flat-cull-front")
    assert compare_vertices(model, observed).verdict == "fail"
    assert compare_vertices(model, observed, [FLAT_UNSHADED]).verdict == "fail"


@pytest.mark.gl
def test_a_black_specular_term_that_overflows_is_undefined(tmp_path: Path) -> None:
    """A black light (GL_LIGHT7's defaults), shininess 128 and a normal 1000 long: llvmpipe
    computes the zero specular term as inf * 0 = NaN and fills the triangle white.  The model
    flags the vertex UNDEFINED (past §2.1.1's 2^32), so its pixels are possible, not outside."""
    case = load_scene(ROOT / "tests" / "data" / "black-specular-long-normal.json")
    results = run([case], RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1))
    (record,) = results["cases"]
    assert record["layers"]["vertices"]["verdict"] == "undefined", record["reason"]
    assert record["layers"]["pixels"]["verdict"] in ("pass", "ambiguous"), record["reason"]
    assert record["pixels"]["outside"] == 0 and record["pixels"]["wide"] > 300


@pytest.mark.gl
def test_a_quad_with_its_apex_repeated_is_split_as_given(tmp_path: Path) -> None:
    """A cone's last stack as GL_QUADS, the apex as v1 and v2 with two slices' normals: llvmpipe
    splits each quad v0-v2, so the apex pixels take v2's colour.  The model dropped v2 as a
    vertex clipping repeats and predicted the triangle v0 v1 v3 (1,032 pixels outside)."""
    case = load_scene(ROOT / "tests" / "data" / "cone-apex-quads.json")
    results = run([case], RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1))
    (record,) = results["cases"]
    assert record["verdict"] == "pass", record["reason"]
    assert record["pixels"]["outside"] == 0 and record["pixels"]["exact"] == record["pixels"]["total"]


@pytest.mark.gl
@pytest.mark.parametrize("backend, driver, outside", [("osmesa-llvmpipe", 214, 0), ("faulty-offby", 218, 48)])
def test_show_writes_the_prediction_its_bounds_the_drivers_image_and_the_mask(tmp_path: Path, backend: str,
                                                                              driver: int, outside: int) -> None:
    """A quad over the whole 8 x 6 window, its normal at the directional GL_LIGHT0 (defaults
    otherwise, §2.14.1): 0.2 · 0.2 (scene ambient · material ambient) + 0.8 · 1 (diffuse, n·VP = 1)
    = 0.84, 0.84 · 255 = 214.2, so 214 in R, G and B and alpha 1 (the diffuse alpha).
    faulty-offby scales the light's diffuse by 1.02: 0.04 + 0.816 = 0.856, 218.28, so 218, and
    every one of the 48 pixels is outside the bound."""
    scene = {"name": "quad", "size": [8, 6], "tags": ["x"],
             "setup": [["glEnable", "GL_LIGHTING"], ["glEnable", "GL_LIGHT0"], ["glDisable", "GL_DITHER"]],
             "queries": [],
             "draw": [["glBegin", "GL_QUADS"], ["glNormal3f", 0, 0, 1], ["glVertex2f", -1, -1], ["glVertex2f", 1, -1],
                      ["glVertex2f", 1, 1], ["glVertex2f", -1, 1], ["glEnd"]]}
    (tmp_path / "quad.json").write_text(json.dumps(scene))
    shown = _cli("show", "scene/quad", "--scene", str(tmp_path / "quad.json"), "--backend", backend,
                 "--images", str(tmp_path / "images"))
    assert shown.returncode == 0, shown.stderr
    assert f"{backend}: {outside} of 48 pixels outside the model's bound" in shown.stdout

    def png(kind: str) -> np.ndarray:
        return np.asarray(Image.open(tmp_path / "images" / f"scene__quad-{kind}.png"))

    assert np.all(png("reference") == [214, 214, 214, 255])
    assert np.all(png("lo")[..., :3] <= 214) and np.all(png("hi")[..., :3] >= 214)
    assert png("lo").shape == png("hi").shape == (6, 8, 4)
    assert np.all(png("actual") == [driver, driver, driver, 255])
    assert np.all(png("mask") == ([230, 0, 0] if outside else [0, 150, 60]))   # MASK_CLASSES: outside, exact


_M = ["glMaterialfv", "GL_FRONT_AND_BACK", "GL_DIFFUSE", [0.6, 0, 0, 1]]
_C, _C2 = ["glColor4f", 0, 0.5, 0, 1], ["glColor4f", 0, 0, 0.5, 1]
_E, _D = ["glEnable", "GL_COLOR_MATERIAL"], ["glDisable", "GL_COLOR_MATERIAL"]


def _mode(mode: str) -> list:
    return ["glColorMaterial", "GL_FRONT_AND_BACK", mode]


# Two points of one colour at one position: compare_vertices leaves one unmatched, so apart.
_V, _V2 = ["glVertex3f", 0, 0, 0], ["glVertex3f", 0.5, 0, 0]
_POINT = [["glBegin", "GL_POINTS"], _V, ["glEnd"]]
#: name: (setup, draw, whether Mesa keeps a glMaterial value there), as probed on llvmpipe.
_ORDERS: dict[str, tuple[list, list, bool]] = {
    "m-c-e": ([_M, _C, _E], _POINT, True), "c-m-e": ([_C, _M, _E], _POINT, True),
    "m-e": ([_M, _E], _POINT, True), "m-e-c": ([_M, _E, _C], _POINT, False),
    "c-e-m": ([_C, _E, _M], _POINT, False), "e-m-c": ([_E, _M, _C], _POINT, False),
    "e-c-m": ([_E, _C, _M], _POINT, False), "e-m": ([_E, _M], _POINT, False),
    "c-e": ([_C, _E], _POINT, False), "m": ([_M], _POINT, False),
    "m-finish-c-e": ([_M, ["glFinish"], _C, _E], _POINT, True),
    "m-e-m": ([_M, _E, [*_M[:3], [0.3, 0, 0, 1]]], _POINT, True),
    "m-c-e-m": ([_M, _C, _E, [*_M[:3], [0.3, 0, 0, 1]]], _POINT, True),
    "front-m-c-e": ([["glMaterialfv", "GL_FRONT", "GL_DIFFUSE", [0.6, 0, 0, 1]], _C, _E], _POINT, True),
    "ambient-m-c-e": ([["glMaterialfv", "GL_FRONT_AND_BACK", "GL_AMBIENT", [0, 0, 0.6, 1]], _C, _E], _POINT, True),
    # glColor after the enable: one that changes the colour tracks, one that repeats it keeps
    "m-c-e-c": ([_M, _C, _E, _C], _POINT, True), "m-c-e-color3f-same": ([_M, _C, _E, ["glColor3f", 0, 0.5, 0]], _POINT, True),
    "m-e-white": ([_M, _E, ["glColor4f", 1, 1, 1, 1]], _POINT, True),
    "m-c-e-c2": ([_M, _C, _E, _C2], _POINT, False), "m-c-e-ub": ([_M, _C, _E, ["glColor4ub", 0, 0, 128, 255]], _POINT, False),
    # glColor between glBegin and glEnd: tracks from there on, the vertices before it keep
    "m-c-e-inside-c2": ([_M, _C, _E], [["glBegin", "GL_POINTS"], _V, _C2, _V2, ["glEnd"]], True),
    "m-c-e-inside-c": ([_M, _C, _E], [["glBegin", "GL_POINTS"], _V, _C, _V2, ["glEnd"]], True),
    "m-e-inside-c2": ([_M, _E], [["glBegin", "GL_POINTS"], _C2, _V2, ["glEnd"], *_POINT], True),
    # glDisable and glEnable again
    "m-c-e-d": ([_M, _C, _E, _D], _POINT, True), "m-c-e-d-c2": ([_M, _C, _E, _D, _C2], _POINT, True),
    "m-c-e-d-e": ([_M, _C, _E, _D, _E], _POINT, False), "m-e-d-c2-e": ([_M, _E, _D, _C2, _E], _POINT, False),
    "e-d-m-c-e": ([_E, _D, _M, _C, _E], _POINT, True), "m-c-e-e": ([_M, _C, _E, _E], _POINT, True),
    # glColorMaterial before and after the enable
    "diffuse-m-c-e": ([_mode("GL_DIFFUSE"), _M, _C, _E], _POINT, True),
    "m-c-diffuse-e": ([_M, _C, _mode("GL_DIFFUSE"), _E], _POINT, True),
    "specular-m-c-e": ([_mode("GL_SPECULAR"), _M, _C, _E], _POINT, False),
    "ambient-mode-m-c-e": ([_mode("GL_AMBIENT"), _M, _C, _E], _POINT, False),
    "m-c-e-ambient": ([_M, _C, _E, _mode("GL_AMBIENT")], _POINT, True),
    "m-c-e-ambient-c2": ([_M, _C, _E, _mode("GL_AMBIENT"), _C2], _POINT, True),
    "m-c-e-same-mode": ([_M, _C, _E, _mode("GL_AMBIENT_AND_DIFFUSE")], _POINT, True),
    "m-c-e-diffuse": ([_M, _C, _E, _mode("GL_DIFFUSE")], _POINT, False),
    "m-c-e-specular-back": ([_M, _C, _E, _mode("GL_SPECULAR"), _mode("GL_AMBIENT_AND_DIFFUSE")], _POINT, False),
}


@pytest.mark.gl
def test_color_material_keeps_material_in_every_order(tmp_path: Path) -> None:
    """color-material-enable-keeps-material for each order of glMaterial(GL_DIFFUSE), glColor,
    glEnable/glDisable(GL_COLOR_MATERIAL) and glColorMaterial (probed on llvmpipe, Mesa 22.3.6):
    the orders where Mesa keeps the glMaterial value read xfail (the alternative gives Mesa's
    queries and colours), the others pass: the trigger is exactly as wide as the behaviour.
    §2.14.3 with light 0's defaults: a tracked colour (0, 0.5, 0) lights to 0.2 · 0.5 + 0.5 = 0.6
    green; the kept diffuse (0.6, 0, 0) with the tracked ambient to (0.6, 0.1, 0)."""
    queries = [["glGetMaterialfv", "GL_FRONT", pname] for pname in ("GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR")]
    light = [["glDisable", "GL_DITHER"], ["glEnable", "GL_LIGHTING"], ["glEnable", "GL_LIGHT0"],
             ["glLightfv", "GL_LIGHT0", "GL_SPECULAR", [0, 0, 0, 1]]]
    cases = [Case.of({"name": name, "size": [8, 8], "tags": ["colormaterial"], "queries": queries,
                      "setup": [*light, *setup], "draw": draw}, f"scene/{name}")
             for name, (setup, draw, _) in _ORDERS.items()]
    known = expectations.load("osmesa-llvmpipe")
    fired = {c.id.split("/")[1] for c in cases if known.matching(c, "queries")}
    assert fired == {name for name, (_, _, keeps) in _ORDERS.items() if keeps}
    results = run(cases, RunConfig(backends=["osmesa-llvmpipe"], out=tmp_path, jobs=1))
    verdicts = {r["id"].split("/")[1]: r["verdict"] for r in results["cases"]}
    assert verdicts == {name: "xfail" if keeps else "pass" for name, (_, _, keeps) in _ORDERS.items()}


@pytest.mark.gl
@pytest.mark.parametrize("backend", ["osmesa-llvmpipe", "osmesa-softpipe"])
def test_a_client_array_given_to_glenable_is_mesas_known_deviation(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                                   backend: str) -> None:
    """glEnable/glDisable(GL_NORMAL_ARRAY) (primitive/normal-array-by-glenable): GL 1.5 gives
    GL_INVALID_ENUM and leaves the array disabled, so the mesh is lit with the current normal;
    Mesa 22.3.6 takes them as glEnableClientState/glDisableClientState (probed: no error,
    glIsEnabled reads 1, the array's normals light it).  With client-array-cap-accepted the case
    reads xfail in every layer that ran; with its entries dropped the errors, queries and pixels
    fail.  The model keeps to the spec: glIsEnabled of a client array is allowed there."""
    (case,) = select(catalogue.all_cases(), ["primitive/normal-array-by-glenable"])
    model = run_model(decode(case.scene, case.id)).observation
    assert model.errors[:len(case.scene["setup"])].count(0x0500) == 1 and model.queries == [[0.0], [1.0]]
    results = run([case], RunConfig(backends=[backend], out=tmp_path / "with", jobs=1))
    (record,) = results["cases"]
    layers = record["layers"]
    assert record["verdict"] == "xfail", record["reason"]
    assert all(layers[n]["reason"].startswith("known deviation client-array-cap-accepted") for n in ("errors", "queries", "pixels"))
    load = expectations.load

    def without(name: str) -> expectations.Expectations:
        known = load(name)
        known.deviations = [d for d in known.deviations if d.alternative != "client-array-cap-accepted"]
        return known
    monkeypatch.setattr(expectations, "load", without)
    results = run([case], RunConfig(backends=[backend], out=tmp_path / "without", jobs=1))
    (record,) = results["cases"]
    assert {n: record["layers"][n]["verdict"] for n in ("errors", "queries", "pixels")} == {
        "errors": "fail", "queries": "fail", "pixels": "fail"}


@pytest.mark.gl
def test_a_vertex_clipping_made_under_flat_does_not_decide_the_verdict() -> None:
    """clip/quads-overlapping-at-edge-flat flipped between pass and xfail across identical runs:
    llvmpipe's feedback vertices that clipping made under GL_FLAT (at x = 32, the viewport's right
    edge) carry uninitialised memory, so their colour depended on which case the worker process
    had run before (zeros in a fresh worker; the lit white (1, 1, 1, 1) after
    clip/quad-strip-wide-smooth, which passed).  The flat alternative frees that colour: whatever
    it is, the layer is the known deviation, the same after any predecessor."""
    cases = {c.id: c for c in catalogue.all_cases()}
    target = decode(cases["clip/quads-overlapping-at-edge-flat"].scene, "target")
    model = run_model(target)
    with Worker("osmesa-llvmpipe") as worker:
        observed = worker.run(target, ("feedback",)).observation
    assert observed is not None
    gv = np.concatenate([item.vertices for item in observed.feedback if item.kind != "pass_through"])
    on_edge = np.abs(gv[:, 0] - 32.0) < 1e-3
    verdicts = set()
    for colour in ([0.0, 0.0, 0.0, 0.0], [1.5e9, 0.0, -0.0, 7.0], [1.0, 1.0, 1.0, 1.0]):
        row = 0
        for item in observed.feedback:
            if item.kind == "pass_through":
                continue
            item.vertices[on_edge[row:row + len(item.vertices)], 3:] = colour
            row += len(item.vertices)
        result = compare_vertices(model, observed, [FLAT_UNSHADED])
        verdicts.add((result.verdict, result.reason))
    assert len(verdicts) == 1, verdicts
    ((verdict, reason),) = verdicts
    assert verdict == "xfail" and "clipping made" in reason
    # Judged without the alternative, the lit white is the spec's colour: the layer passes.
    assert compare_vertices(model, observed).verdict == "pass"


@pytest.mark.gl
def test_verdicts_per_layer_and_a_layer_not_run(tmp_path: Path) -> None:
    """On softpipe a lit case's feedback pass is a known crash, not run: its
    vertices layer is "notrun" and the case, whose errors, queries and pixels pass, is "partial"
    with a reason that says so, not "xfail".  On llvmpipe a GL_FLAT case is xfail by its feedback
    alone: the summary and the report's family table count each layer's verdicts per backend,
    so its pixels' pass shows."""
    from conformance.report import build
    cases = [*select(catalogue.all_cases(), ["lambert/*"])[:2], *select(catalogue.all_cases(),
                                                                          ["clip/left-flat"])]
    results = run(cases, RunConfig(backends=["osmesa-llvmpipe", "osmesa-softpipe"], out=tmp_path, jobs=2))
    records = {(r["id"], r["backend"]): r for r in results["cases"]}
    soft = records[(cases[0].id, "osmesa-softpipe")]
    assert soft["verdict"] == "partial", soft["reason"]
    assert soft["layers"]["vertices"]["verdict"] == "notrun"
    assert soft["reason"].startswith("errors, queries, pixels pass; vertices not run: known deviation "
                                     "lit-feedback-crash"), soft["reason"]
    flat = records[("clip/left-flat", "osmesa-llvmpipe")]
    assert flat["verdict"] == "xfail" and flat["layers"]["pixels"]["verdict"] == "pass"
    layers = results["summary"]["by_backend"]["osmesa-llvmpipe"]["layers"]
    assert layers["pixels"] == {"pass": 3} and layers["vertices"].get("xfail") == 1
    assert results["summary"]["by_backend"]["osmesa-softpipe"]["layers"]["vertices"] == {"notrun": 3}
    build(tmp_path, lecture_page=False)
    index = (tmp_path / "index.html").read_text()
    table = index[index.index("Families by layer"):]
    row = table[table.index("<tr><th>clip</th>"):]
    row = row[:row.index("</tr>")]
    # clip/ on llvmpipe: errors/queries pass, vertices xfail, pixels pass; on softpipe the
    # vertices not run.
    assert row.count('<span class="v-pass">pass 1</span>') == 4 and '<span class="v-xfail">xfail 1</span>' in row
    assert '<span class="v-notrun">notrun 1</span>' in row
