"""Error types shared by the library, the CLI and the studio.

Every bad input raises :class:`InvalidParameterError`, a :class:`ValueError` and :class:`TypeError`
subclass (so both ``except ValueError`` and ``except TypeError`` catch a wrong value or a wrong type)
whose message names the parameter, the value received and what is allowed. The CLI prints that one line
and exits with status 2; web endpoints answer 4xx with the same text.
"""

from __future__ import annotations

from typing import Any

__all__ = ["ConvergenceError", "InvalidParameterError", "invalid"]


class InvalidParameterError(ValueError, TypeError):
    """A parameter is outside what is allowed.

    Attributes
    ----------
    parameter : str
        Name of the offending parameter as the user typed it (``"z"``, ``"--r0"``, ``"cells"``).
    value : Any
        The value received.
    allowed : str
        Human-readable description of the allowed values.
    """

    def __init__(self, parameter: str, value: Any, allowed: str) -> None:
        self.parameter = parameter
        self.value = value
        self.allowed = allowed
        super().__init__(f"invalid {parameter}: got {value!r}; allowed: {allowed}")


class ConvergenceError(RuntimeError):
    """A numerical solve did not converge; its state is never returned as a result."""


def invalid(parameter: str, value: Any, allowed: str) -> InvalidParameterError:
    """Build an :class:`InvalidParameterError` (to ``raise invalid(...)``)."""
    return InvalidParameterError(parameter, value, allowed)
