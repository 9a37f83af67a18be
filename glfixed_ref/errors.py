"""GL errors as the model raises them internally (§2.5 GL Errors).

Entry points validate first and raise ``GLError``; ``Context`` catches it, records the code if no
error is pending (the first error sticks until glGetError reads it) and leaves state unchanged.
"""

from __future__ import annotations

from . import enums


class GLError(Exception):
    """A GL error: ``code`` is GL_INVALID_ENUM, GL_INVALID_VALUE, GL_INVALID_OPERATION, ...
    (``err`` too, PyOpenGL's name for it).

    ``str()`` names the error, the entry point and what was wrong, like Mesa's ``_mesa_error``
    messages: "GL_INVALID_ENUM in glLightf(pname = GL_AMBIENT)".
    """

    def __init__(self, code: int, message: str) -> None:
        super().__init__(f"{enum_name(code)} in {message}")
        self.code = code

    @property
    def err(self) -> int:
        return self.code


def invalid_enum(function: str, what: str, value: int) -> GLError:
    return GLError(enums.GL_INVALID_ENUM, f"{function}({what} = {enum_name(value)})")


def invalid_value(function: str, what: str) -> GLError:
    return GLError(enums.GL_INVALID_VALUE, f"{function}({what})")


def invalid_operation(function: str, what: str) -> GLError:
    return GLError(enums.GL_INVALID_OPERATION, f"{function}: {what}")


_NAMES: dict[int, str] = {}


def enum_name(value: int) -> str:
    """The GL name of an enum value for messages ('GL_LIGHT0'), or its hex where unknown."""
    if not _NAMES:
        for name, v in sorted(enums.BY_NAME.items(), reverse=True):
            _NAMES[v] = name
    try:
        return _NAMES.get(int(value), f"0x{int(value):04X}")
    except (TypeError, ValueError):
        return repr(value)
