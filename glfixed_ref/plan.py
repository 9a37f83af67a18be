"""The lighting state compiled into only what a scene needs (like Mesa's ``ffvertex_prog.c``).

A ``Program`` is the shape of the computation: which lights are on and, for each, whether it is
positional, a spot, attenuated, and which of its ambient/diffuse/specular terms can be non-zero;
plus the infinite-or-local viewer and single-or-separate specular.  It is hashable and cached by
that key, as a shader would be.  The numbers (colours, positions, exponents) are a separate
``Uniforms`` record, so changing a light's colour reuses the same program.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from . import enums
from .state import Light, LightModel


@dataclass(frozen=True)
class LightProgram:
    """The terms one enabled light contributes (§2.14.1)."""

    index: int
    positional: bool   # w != 0: VP from the vertex to the point, attenuation applies
    spot: bool         # cutoff != 180
    attenuated: bool   # positional and (k0, k1, k2) != (1, 0, 0)
    ambient: bool      # a_cli != 0 (times a material ambient, which may vary per vertex)
    diffuse: bool      # d_cli != 0
    specular: bool     # s_cli != 0


@dataclass(frozen=True)
class Program:
    """The key of a compiled lighting state.  An empty ``lights`` means ambient and emission only."""

    lights: tuple[LightProgram, ...]
    local_viewer: bool
    separate_specular: bool

    @property
    def terms(self) -> int:
        """How many per-vertex factors and terms the program evaluates: for each light its
        direction, and each of distance (positional), attenuation, spot, ambient, diffuse and
        specular that it keeps.  The measure of specialization (the benchmark times it)."""
        return sum(1 + light.positional + light.attenuated + light.spot + light.ambient
                   + light.diffuse + light.specular for light in self.lights)


@dataclass(frozen=True)
class LightUniforms:
    """One light's numbers, eye coordinates (§2.14.1).

    position: (3,) the light's point (x, y, z)/w, or its unit direction when directional.
    spot_direction: (3,) unit s_dli.  cos_cutoff: cos(c_rli) (-1 when c_rli = 180).
    ambient, diffuse, specular: (4,) RGBA.  attenuation: (3,) k0, k1, k2.
    """

    position: np.ndarray
    spot_direction: np.ndarray
    spot_exponent: float
    cos_cutoff: float
    attenuation: np.ndarray
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    w: float           # the stored position's w, for the homogeneous rules of VP


@dataclass(frozen=True)
class Plan:
    program: Program
    lights: tuple[LightUniforms, ...]
    scene_ambient: np.ndarray   # (4,) a_cs


def _nonzero(color: np.ndarray) -> bool:
    return bool(np.any(color[:3] != 0.0))


def make_plan(lights: Sequence[Light], enabled: Sequence[bool], model: LightModel,
              specialize: bool = True) -> Plan:
    """Compile the enabled lights and the light model into a cached Program and its Uniforms.

    specialize=False gives the unspecialized program that the benchmark compares against: every
    light, enabled or not (a disabled one with black colours), with every term and factor, as an
    evaluation of the whole equation computes them.  Its colours are the same.
    """
    programs = []
    uniforms = []
    for index, (light, on) in enumerate(zip(lights, enabled)):
        if not on and specialize:
            continue
        w = float(light.position[3])
        positional = w != 0.0
        xyz = light.position[:3] / w if positional else _unit(light.position[:3])
        spot = light.spot_cutoff != 180.0 or not specialize
        attenuated = positional and (bool(np.any(light.attenuation != (1.0, 0.0, 0.0))) or not specialize)
        colours = [c.copy() if on else np.zeros(4) for c in (light.ambient, light.diffuse, light.specular)]
        programs.append(LightProgram(index, positional, spot, attenuated,
                                     *(_nonzero(c) or not specialize for c in colours)))
        uniforms.append(LightUniforms(
            position=xyz,
            spot_direction=_unit(light.spot_direction),
            spot_exponent=light.spot_exponent,
            cos_cutoff=math.cos(math.radians(light.spot_cutoff)) if spot else -1.0,
            attenuation=light.attenuation.copy(),
            ambient=colours[0], diffuse=colours[1], specular=colours[2],
            w=w,
        ))
    program = _program(tuple(programs), model.local_viewer,
                       model.color_control == enums.GL_SEPARATE_SPECULAR_COLOR)
    return Plan(program, tuple(uniforms), model.ambient.copy())


def plan_key(lights: Sequence[Light], enabled: Sequence[bool], model: LightModel) -> bytes:
    """All that ``make_plan`` (specialized) reads of the state, as bytes: equal keys make
    bitwise equal Plans."""
    def values(light: Light) -> list[np.ndarray]:
        return [light.ambient, light.diffuse, light.specular, light.position, light.spot_direction,
                np.array([light.spot_exponent, light.spot_cutoff], np.float64), light.attenuation]
    state = [np.array([bool(on) for on in enabled], np.bool_), model.ambient,
             np.array([model.local_viewer, model.color_control], np.int64)]
    state += [array for light, on in zip(lights, enabled) if on for array in values(light)]
    return b"".join(np.ascontiguousarray(array, np.float64 if array.dtype.kind == "f" else array.dtype).tobytes()
                    for array in state)


@lru_cache(maxsize=1024)
def _program(lights: tuple[LightProgram, ...], local_viewer: bool, separate: bool) -> Program:
    """One Program object per key, so identical states share it (and its identity)."""
    return Program(lights, local_viewer, separate)


def _unit(v: np.ndarray) -> np.ndarray:
    """v / |v|; a zero vector stays zero (the spec leaves such a direction undefined)."""
    norm = float(np.sqrt(np.dot(v, v)))
    return v / norm if norm > 0.0 and math.isfinite(norm) else np.zeros_like(v)
