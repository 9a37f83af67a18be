"""The API reference: ``make docs`` builds it with pdoc from the docstrings, the stable names of
docs/API.md are in it, and every public gl* entry point of Context has a docstring citing its
section of the spec."""

from __future__ import annotations

import html
import inspect
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import glfixed_ref as gl

ROOT = Path(__file__).resolve().parents[1]
ENTRY_POINTS = sorted(name for name in dir(gl.Context) if name.startswith("gl"))
#: The stable calls of Context besides its gl* entry points (docs/API.md, "Stability").
STABLE_CALLS = ("light", "pixel_bounds", "pixel_reasons", "feedback_records", "optional_feedback")


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> str:
    """The package page of the reference ``make docs`` builds (the installed venv taken as it is)."""
    out = tmp_path_factory.mktemp("api")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    subprocess.run(["make", "--no-print-directory", "-o", "install", "docs", f"PY={sys.executable}", f"DOCS={out}"],
                   cwd=ROOT, env=env, check=True, capture_output=True, timeout=300)
    return (out / "glfixed_ref.html").read_text()


def _documented(page: str, name: str) -> str:
    """The text pdoc wrote for ``name`` (its anchor's block up to the next anchor's), without
    the markup, its spaces collapsed."""
    match = re.search(rf'id="{re.escape(name)}"(.*?)(?=id="[A-Za-z_][\w.]*"|\Z)', page, re.S)
    assert match, f"{name} is not in the API reference"
    return _plain(html.unescape(re.sub(r"<[^>]+>", "", match.group(1))))


def _plain(text: str) -> str:
    return " ".join(text.replace("``", "").split())


def _opening(name: str) -> str:
    """The first line of Context.``name``'s docstring, as the reference shows it."""
    doc = inspect.getdoc(getattr(gl.Context, name))
    assert doc, f"Context.{name}: no docstring"
    return _plain(doc.split("\n")[0])


@pytest.mark.parametrize("name", ENTRY_POINTS)
def test_every_gl_entry_point_has_a_docstring_citing_the_spec(name: str) -> None:
    doc = inspect.getdoc(getattr(gl.Context, name))
    assert doc and "§" in doc, f"Context.{name}: give it a docstring citing its section of the spec"


def test_the_reference_documents_the_stable_names(reference: str) -> None:
    for name in ("Context", "GLError", "Lighting", "VertexRecord", "GL_LIGHTING", "GL_LIGHT0"):
        _documented(reference, name)
    for name in STABLE_CALLS:
        assert _opening(name) in _documented(reference, f"Context.{name}")


def test_the_reference_gives_each_gl_entry_point_its_docstring(reference: str) -> None:
    for name in ENTRY_POINTS:
        assert _opening(name) in _documented(reference, f"Context.{name}"), f"Context.{name}'s docstring is not shown"


def test_the_stable_names_are_the_packages_all() -> None:
    assert {"Context", "GLError", "Lighting", "VertexRecord"} <= set(gl.__all__)
    assert set(gl.__all__) - {"Context", "GLError", "Lighting", "VertexRecord"} == set(gl.enums.BY_NAME)
    assert "docs/API.md" in (ROOT / "README.md").read_text()
