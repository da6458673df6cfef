"""Errors raised for invalid input.

Every validation failure in dragonwing raises :class:`ParameterError`, a
:class:`ValueError` whose message names the parameter, the value it was given
and the allowed range, so that the CLI can print it as one line.
"""

from __future__ import annotations

__all__ = ["ParameterError"]


class ParameterError(ValueError):
    """A parameter is outside its allowed range.

    Parameters
    ----------
    name : str
        Dotted name of the parameter, e.g. ``"plate.thickness"``.
    value : object
        The rejected value.
    allowed : str
        Human-readable description of the allowed values, e.g. ``"> 0"``.
    """

    def __init__(self, name: str, value: object, allowed: str) -> None:
        self.name = name
        self.value = value
        self.allowed = allowed
        super().__init__(f"{name} = {value!r} is not allowed: must be {allowed}")
