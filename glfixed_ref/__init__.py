"""glfixed_ref: a reference model of the OpenGL 1.x fixed-function lighting pipeline.

    import glfixed_ref as gl
    ctx = gl.Context(width=64, height=64)
    ctx.glEnable(gl.GL_LIGHTING); ctx.glEnable(gl.GL_LIGHT0)
    ctx.glBegin(gl.GL_TRIANGLES); ...; ctx.glEnd()
    img = ctx.glReadPixels(0, 0, 64, 64, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE)
    lo, hi = ctx.pixel_bounds(0, 0, 64, 64)

numpy only: it never imports PyOpenGL.  ``from glfixed_ref import *`` gives Context, GLError, the
types Context's own calls return (Lighting from ``Context.light``, VertexRecord from
``Context.feedback_records``) and every GL_ constant, as ``from OpenGL.GL import *`` gives
PyOpenGL's; the submodules of SUBMODULES
(``glfixed_ref.glsl``, ``glfixed_ref.tiers``, ...) are attributes, imported on first use.
"""

from __future__ import annotations

import importlib
from importlib import metadata
from types import ModuleType

from . import enums
from .context import Context, Lighting
from .enums import *  # noqa: F401,F403  (GL_* constants with the Khronos values)
from .errors import GLError
from .pipeline import VertexRecord

try:
    __version__ = metadata.version("glfixed")
except metadata.PackageNotFoundError:     # a source tree that pip has not installed
    __version__ = "0+unknown"

__all__ = ["Context", "GLError", "Lighting", "VertexRecord", *enums.BY_NAME]

#: The submodules a user may reach as attributes without importing them.
SUBMODULES = frozenset({"arguments", "assembly", "attrib", "clip", "compiled", "enums", "errors", "evaluate",
                        "feedback", "fragment", "glsl", "matrix", "pipeline", "plan", "queries", "raster",
                        "shading", "state", "tiers"})


def __getattr__(name: str) -> ModuleType:
    if name in SUBMODULES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'glfixed_ref' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *SUBMODULES})
