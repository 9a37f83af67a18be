"""The numba kernels' disk cache across processes (``glfixed_ref/compiled.py``, issue 16 item 3).

A fresh process that lights a triangle in the float32 and fast tiers loads the kernels an earlier
process compiled from numba's disk cache, compiles nothing, and writes nothing: the cache's files
and their sizes after the second and third processes are those after the first.  Three
processes run one after the other with ``NUMBA_CACHE_DIR`` in a temporary directory; the first
compiles the two kernels a uniform material uses (tens of seconds).  How long a start takes is
the benchmark's business (``conformance bench``), never asserted here.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

#: Lights one triangle through a Context of each kernel tier, recording numba's compilations
#: (its "numba:compile" events, one pair per compiled function, none for a cache load), and
#: prints them with the kernels' disk-cache hits as JSON.
_SCRIPT = """
import json
from numba.core import event
import glfixed_ref as gl
from glfixed_ref import compiled

with event.install_recorder("numba:compile") as compiles:
    for precision in ("float32", "fast"):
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
compiled_names = [e.data["dispatcher"].py_func.__qualname__ for _, e in compiles.buffer if e.is_start]
hits = {name: sum(k.stats.cache_hits.values()) for name, k in
        (("float32", compiled.kernel(False, False)), ("fast", compiled.kernel(True, False)))}
print(json.dumps({"compiled": compiled_names, "hits": hits}))
"""


def _start(cache: Path) -> dict[str, object]:
    """Runs _SCRIPT in a fresh process with numba's cache in ``cache``; its JSON line."""
    environment = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    done = subprocess.run([sys.executable, "-c", _SCRIPT], capture_output=True, text=True, check=False,
                          env=environment, cwd=Path(__file__).resolve().parent.parent)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.splitlines()[-1])


def _files(cache: Path) -> dict[str, int]:
    """Every file under ``cache`` (its path relative to it) and its size in bytes."""
    return {str(path.relative_to(cache)): path.stat().st_size for path in cache.rglob("*") if path.is_file()}


def test_a_second_process_compiles_nothing_and_the_cache_stays_as_it_is(tmp_path: Path) -> None:
    """The first process compiles the float32 and fast kernels and caches them; the second and
    third load both from the cache (a hit each), compile nothing, and leave the cache's files and
    sizes as the first left them."""
    pytest.importorskip("numba")
    cache = tmp_path / "numba-cache"
    first = _start(cache)
    assert first["compiled"] and first["hits"] == {"float32": 0, "fast": 0}, first
    after_first = _files(cache)
    assert after_first
    for run in ("second", "third"):
        later = _start(cache)
        assert later == {"compiled": [], "hits": {"float32": 1, "fast": 1}}, (run, later)
        assert _files(cache) == after_first, run
