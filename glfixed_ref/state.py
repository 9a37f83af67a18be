"""The lighting state of GL 1.5 and the rules that store it (§2.14.2, §2.14.3, Tables 6.9-6.11).

Small classes that hold values; each setter validates its argument exactly as GL does and raises
``GLError`` before it changes anything.  Positions and directions arrive here already in eye
coordinates: the caller transforms them by the modelview current at the call (§2.14.2).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from . import enums
from .errors import invalid_enum, invalid_value

GL_MAX_LIGHTS = 8


def _vec(*values: float) -> np.ndarray:
    return np.array(values, dtype=np.float64)


#: Light parameters that take one value (the glLightf/glLighti forms), §2.14.2 Table 2.10.
LIGHT_SCALARS = (
    enums.GL_SPOT_EXPONENT,
    enums.GL_SPOT_CUTOFF,
    enums.GL_CONSTANT_ATTENUATION,
    enums.GL_LINEAR_ATTENUATION,
    enums.GL_QUADRATIC_ATTENUATION,
)
#: Light parameters that are colours: the integer forms map them linearly (§2.14.2, Table 2.9).
LIGHT_COLORS = (enums.GL_AMBIENT, enums.GL_DIFFUSE, enums.GL_SPECULAR)
LIGHT_VECTORS = LIGHT_COLORS + (enums.GL_POSITION, enums.GL_SPOT_DIRECTION)
#: Number of values of each light parameter.
LIGHT_SIZES = {**{p: 1 for p in LIGHT_SCALARS}, **{p: 4 for p in LIGHT_COLORS},
               enums.GL_POSITION: 4, enums.GL_SPOT_DIRECTION: 3}

MATERIAL_COLORS = (enums.GL_AMBIENT, enums.GL_DIFFUSE, enums.GL_SPECULAR, enums.GL_EMISSION,
                   enums.GL_AMBIENT_AND_DIFFUSE)
MATERIAL_SIZES = {**{p: 4 for p in MATERIAL_COLORS}, enums.GL_SHININESS: 1, enums.GL_COLOR_INDEXES: 3}
#: The Material fields that each vector pname of glMaterial sets (§2.14.2), which are also the
#: fields a colour material mode tracks (§2.14.3; GL_COLOR_INDEXES is no such mode).
MATERIAL_FIELDS = {enums.GL_AMBIENT: ("ambient",), enums.GL_DIFFUSE: ("diffuse",), enums.GL_SPECULAR: ("specular",),
                   enums.GL_EMISSION: ("emission",), enums.GL_AMBIENT_AND_DIFFUSE: ("ambient", "diffuse"),
                   enums.GL_COLOR_INDEXES: ("color_indexes",)}
#: Faces that glMaterial accepts, and the ones glGetMaterial accepts.
MATERIAL_FACES = (enums.GL_FRONT, enums.GL_BACK, enums.GL_FRONT_AND_BACK)
QUERY_FACES = (enums.GL_FRONT, enums.GL_BACK)
COLOR_MATERIAL_MODES = (enums.GL_EMISSION, enums.GL_AMBIENT, enums.GL_DIFFUSE, enums.GL_SPECULAR,
                        enums.GL_AMBIENT_AND_DIFFUSE)

LIGHT_MODEL_SIZES = {enums.GL_LIGHT_MODEL_AMBIENT: 4, enums.GL_LIGHT_MODEL_LOCAL_VIEWER: 1,
                     enums.GL_LIGHT_MODEL_TWO_SIDE: 1, enums.GL_LIGHT_MODEL_COLOR_CONTROL: 1}
COLOR_CONTROLS = (enums.GL_SINGLE_COLOR, enums.GL_SEPARATE_SPECULAR_COLOR)


@dataclass
class Light:
    """One light source, §2.14.1 Table 2.10 (defaults from Table 6.10).

    ambient, diffuse, specular: (4,) RGBA.  position: (4,) homogeneous, eye coordinates.
    spot_direction: (3,) eye coordinates, not normalised.  spot_cutoff in degrees.
    attenuation: (3,) constant, linear, quadratic coefficients k0, k1, k2.
    """

    ambient: np.ndarray = field(default_factory=lambda: _vec(0, 0, 0, 1))
    diffuse: np.ndarray = field(default_factory=lambda: _vec(0, 0, 0, 1))
    specular: np.ndarray = field(default_factory=lambda: _vec(0, 0, 0, 1))
    position: np.ndarray = field(default_factory=lambda: _vec(0, 0, 1, 0))
    spot_direction: np.ndarray = field(default_factory=lambda: _vec(0, 0, -1))
    spot_exponent: float = 0.0
    spot_cutoff: float = 180.0
    attenuation: np.ndarray = field(default_factory=lambda: _vec(1, 0, 0))

    @classmethod
    def default(cls, index: int) -> Light:
        """LIGHT0 has white diffuse and specular; the others black (Table 6.10)."""
        light = cls()
        if index == 0:
            light.diffuse = _vec(1, 1, 1, 1)
            light.specular = _vec(1, 1, 1, 1)
        return light

    def get(self, pname: int) -> np.ndarray:
        """The stored value of ``pname`` as GL's glGetLightfv returns it (eye coordinates)."""
        scalars = {enums.GL_SPOT_EXPONENT: self.spot_exponent, enums.GL_SPOT_CUTOFF: self.spot_cutoff,
                   enums.GL_CONSTANT_ATTENUATION: self.attenuation[0],
                   enums.GL_LINEAR_ATTENUATION: self.attenuation[1],
                   enums.GL_QUADRATIC_ATTENUATION: self.attenuation[2]}
        if pname in scalars:
            return _vec(scalars[pname])
        vectors = {enums.GL_AMBIENT: self.ambient, enums.GL_DIFFUSE: self.diffuse,
                   enums.GL_SPECULAR: self.specular, enums.GL_POSITION: self.position,
                   enums.GL_SPOT_DIRECTION: self.spot_direction}
        return vectors[pname].copy()

    def set(self, function: str, pname: int, values: np.ndarray) -> None:
        """Store ``values`` (already in eye coordinates) for ``pname``; §2.14.2 ranges.

        Raises GL_INVALID_VALUE for a spot exponent outside [0, 128], a cutoff outside
        [0, 90] and not 180, or a negative attenuation coefficient; state is unchanged then.
        """
        v = np.asarray(values, dtype=np.float64)
        if pname == enums.GL_SPOT_EXPONENT:
            if not 0.0 <= v[0] <= 128.0:
                raise invalid_value(function, f"spot exponent {v[0]} outside [0, 128]")
            self.spot_exponent = float(v[0])
        elif pname == enums.GL_SPOT_CUTOFF:
            if not (0.0 <= v[0] <= 90.0 or v[0] == 180.0):
                raise invalid_value(function, f"spot cutoff {v[0]} outside [0, 90] and not 180")
            self.spot_cutoff = float(v[0])
        elif pname in (enums.GL_CONSTANT_ATTENUATION, enums.GL_LINEAR_ATTENUATION,
                       enums.GL_QUADRATIC_ATTENUATION):
            if not v[0] >= 0.0:
                raise invalid_value(function, f"attenuation {v[0]} is negative")
            index = (enums.GL_CONSTANT_ATTENUATION, enums.GL_LINEAR_ATTENUATION,
                     enums.GL_QUADRATIC_ATTENUATION).index(pname)
            self.attenuation = self.attenuation.copy()
            self.attenuation[index] = v[0]
        elif pname == enums.GL_AMBIENT:
            self.ambient = v[:4].copy()
        elif pname == enums.GL_DIFFUSE:
            self.diffuse = v[:4].copy()
        elif pname == enums.GL_SPECULAR:
            self.specular = v[:4].copy()
        elif pname == enums.GL_POSITION:
            self.position = v[:4].copy()
        elif pname == enums.GL_SPOT_DIRECTION:
            self.spot_direction = v[:3].copy()
        else:
            raise invalid_enum(function, "pname", pname)


@dataclass
class Material:
    """One face's material, §2.14.1 Table 2.10 (defaults from Table 6.9).

    Colours (4,) RGBA; shininess is the specular exponent s_rm in [0, 128]; color_indexes (3,)
    the ambient, diffuse and specular indexes of colour-index lighting (§2.14.5), stored and
    queried only: Mesa no longer renders in colour-index mode.
    """

    ambient: np.ndarray = field(default_factory=lambda: _vec(0.2, 0.2, 0.2, 1))
    diffuse: np.ndarray = field(default_factory=lambda: _vec(0.8, 0.8, 0.8, 1))
    specular: np.ndarray = field(default_factory=lambda: _vec(0, 0, 0, 1))
    emission: np.ndarray = field(default_factory=lambda: _vec(0, 0, 0, 1))
    shininess: float = 0.0
    color_indexes: np.ndarray = field(default_factory=lambda: _vec(0, 1, 1))

    def get(self, function: str, pname: int) -> np.ndarray:
        values = {enums.GL_AMBIENT: self.ambient, enums.GL_DIFFUSE: self.diffuse,
                  enums.GL_SPECULAR: self.specular, enums.GL_EMISSION: self.emission,
                  enums.GL_SHININESS: _vec(self.shininess), enums.GL_COLOR_INDEXES: self.color_indexes}
        if pname not in values:
            raise invalid_enum(function, "pname", pname)
        return values[pname].copy()

    def with_param(self, function: str, pname: int, values: np.ndarray) -> Material:
        """A copy with ``pname`` set (materials are shared between vertices, so never mutated).

        Raises GL_INVALID_VALUE for a shininess outside [0, 128] (§2.14.2).
        """
        v = np.asarray(values, dtype=np.float64)
        if pname == enums.GL_SHININESS:
            if not 0.0 <= v[0] <= 128.0:
                raise invalid_value(function, f"shininess {v[0]} outside [0, 128]")
            return replace(self, shininess=float(v[0]))
        if pname not in MATERIAL_FIELDS:
            raise invalid_enum(function, "pname", pname)
        changes: dict[str, Any] = {name: v[: MATERIAL_SIZES[pname]].copy() for name in MATERIAL_FIELDS[pname]}
        return replace(self, **changes)


@dataclass
class LightModel:
    """glLightModel state, §2.14.1 Table 2.10 (defaults from Table 6.9).

    ambient: (4,) the scene ambient a_cs.  local_viewer: v_bs.  two_side: t_bs.
    color_control: GL_SINGLE_COLOR or GL_SEPARATE_SPECULAR_COLOR (c_es).
    """

    ambient: np.ndarray = field(default_factory=lambda: _vec(0.2, 0.2, 0.2, 1))
    local_viewer: bool = False
    two_side: bool = False
    color_control: int = enums.GL_SINGLE_COLOR

    def get(self, pname: int) -> np.ndarray:
        values = {enums.GL_LIGHT_MODEL_AMBIENT: self.ambient,
                  enums.GL_LIGHT_MODEL_LOCAL_VIEWER: _vec(self.local_viewer),
                  enums.GL_LIGHT_MODEL_TWO_SIDE: _vec(self.two_side),
                  enums.GL_LIGHT_MODEL_COLOR_CONTROL: _vec(self.color_control)}
        return values[pname].copy()

    def set(self, function: str, pname: int, values: np.ndarray) -> None:
        """Store a light-model parameter; GL_INVALID_ENUM for an unknown pname or colour control."""
        v = np.asarray(values, dtype=np.float64)
        if pname == enums.GL_LIGHT_MODEL_AMBIENT:
            self.ambient = v[:4].copy()
        elif pname == enums.GL_LIGHT_MODEL_LOCAL_VIEWER:
            self.local_viewer = bool(v[0] != 0.0)
        elif pname == enums.GL_LIGHT_MODEL_TWO_SIDE:
            self.two_side = bool(v[0] != 0.0)
        elif pname == enums.GL_LIGHT_MODEL_COLOR_CONTROL:
            if v[0] not in COLOR_CONTROLS:
                raise invalid_enum(function, "GL_LIGHT_MODEL_COLOR_CONTROL", int(v[0]))
            self.color_control = int(v[0])
        else:
            raise invalid_enum(function, "pname", pname)


@dataclass
class ColorMaterial:
    """glColorMaterial state, §2.14.3: which face and parameter track the current colour."""

    face: int = enums.GL_FRONT_AND_BACK
    mode: int = enums.GL_AMBIENT_AND_DIFFUSE
    enabled: bool = False

    def set(self, function: str, face: int, mode: int) -> None:
        if face not in MATERIAL_FACES:
            raise invalid_enum(function, "face", face)
        if mode not in COLOR_MATERIAL_MODES:
            raise invalid_enum(function, "mode", mode)
        self.face, self.mode = face, mode

    def faces(self) -> tuple[int, ...]:
        """Indices (0 front, 1 back) of the materials that track the colour."""
        return {enums.GL_FRONT: (0,), enums.GL_BACK: (1,), enums.GL_FRONT_AND_BACK: (0, 1)}[self.face]


def check_light(function: str, light: int) -> int:
    """The index of GL_LIGHTi, or GL_INVALID_ENUM (§2.14.2)."""
    index = int(light) - enums.GL_LIGHT0
    if not 0 <= index < GL_MAX_LIGHTS:
        raise invalid_enum(function, "light", light)
    return index


def integer_to_float(values: np.ndarray, bits: int, signed: bool) -> np.ndarray:
    """Integer colour or normal components of a ``bits``-bit type to floats (Table 2.9): signed
    c to (2c + 1) / (2^bits - 1), in [-1, 1]; unsigned c to c / (2^bits - 1), in [0, 1].  The
    integer forms of glLight/glMaterial/glLightModel colours take GLint (§2.14.2)."""
    c = np.asarray(values, dtype=np.float64)
    return (2.0 * c + 1.0) / (2.0**bits - 1.0) if signed else c / (2.0**bits - 1.0)



@dataclass(frozen=True)
class ClientArray:
    """One client array given by glVertexPointer, glNormalPointer or glColorPointer (§2.8).

    size: components per element; gl_type: their GL type; step: values from one element to the
    next (the stride in values, or ``size`` for a stride of 0); data: the values GL reads, by
    reference, when a draw command executes (writing the array between the pointer call and
    the draw changes what is drawn, as in GL).
    """

    size: int
    gl_type: int
    step: int
    data: np.ndarray

    def count(self) -> int:
        """How many whole elements the data holds."""
        values = self.data.size
        return (values - self.size) // self.step + 1 if values >= self.size else 0

    def rows(self) -> np.ndarray:
        """(count, size) the elements as they are now: a view of ``data`` where it is contiguous
        (a C-contiguous one where the elements are packed, ``step == size``)."""
        flat = self.data.reshape(-1)
        if flat.size < self.size:
            return np.empty((0, self.size), self.data.dtype)
        if self.step == self.size:
            return flat[:self.count() * self.size].reshape(-1, self.size)
        return np.lib.stride_tricks.sliding_window_view(flat, self.size)[::self.step][: self.count()]
