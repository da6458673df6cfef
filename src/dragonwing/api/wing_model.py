"""Configuration -> wing model: :func:`as_config` (any mix of parts to a :class:`Config`),
:class:`WingModel` and :func:`wing`, the stage every result is computed from."""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..config import load
from ..errors import ParameterError
from ..model import config_modes
from ..params import SECTIONS, Config
from ..params.config import MODAL_READS
from ..plate.assembly import SystemMatrices
from ..plate.modes import Modes
from ..threads import blas_threads
from .common import _HasModes
from .validity import _warn, validity_warnings

__all__ = ["WingModel", "as_config", "configured", "wing"]


def as_config(*parts: Any, **sections: Any) -> Config:
    """A :class:`Config` from parts applied in order on top of the defaults.

    Parameters
    ----------
    *parts : Config, section, mapping or path
        A whole configuration (replaces what came before), a section instance
        (:class:`~dragonwing.Plate`, ...; replaces that section), a
        ``{section: {key: value}}`` mapping or a TOML file (applied on top).
    **sections : section or mapping
        Applied last, by section name: ``plate=Plate(...)`` or ``load={"pressure": 2.0}``.

    Raises
    ------
    ParameterError
        On an unknown part, section or key, or an invalid value.
    """
    cfg = Config()
    by_type = {cls: name for name, cls in SECTIONS.items()}
    for part in parts:
        if part is None:
            continue
        if isinstance(part, WingModel):
            part = part.config
        if isinstance(part, Config):
            cfg = part
        elif type(part) in by_type:
            cfg = replace(cfg, **{by_type[type(part)]: part})
        elif isinstance(part, Mapping):
            cfg = Config.from_dict(part, cfg)
        elif isinstance(part, (str, os.PathLike)):
            cfg = _load(part, cfg)
        else:
            raise ParameterError(
                "configuration",
                type(part).__name__,
                "a Config, a WingModel, a section ("
                + ", ".join(c.__name__ for c in SECTIONS.values())
                + "), a {section: {key: value}} mapping or a TOML path",
            )  # fmt: skip
    for name, value in sections.items():
        if name not in SECTIONS:
            raise ParameterError("configuration section", name, "one of " + ", ".join(SECTIONS))
        if isinstance(value, Mapping):
            cfg = Config.from_dict({name: value}, cfg)
        elif isinstance(value, SECTIONS[name]):
            cfg = replace(cfg, **{name: value})
        else:
            raise ParameterError(name, value, f"a {SECTIONS[name].__name__} or a mapping")
    return cfg


def configured(parts: tuple, sections: Mapping[str, Any], reads: Any, what: str) -> Config:
    """``as_config(*parts, **sections)``, refusing a keyword section's key that ``what``
    does not read (docs/cli.md, "Keys a command reads"; the CLI's rule for the API).

    Parameters
    ----------
    parts, sections
        As :func:`as_config`. A key of a keyword section given as a mapping is given
        explicitly (refused unless read, whatever its value); of a section instance, the
        keys that differ from the section's defaults are. The positional parts (a whole
        :class:`Config`, a file) are shared configurations and are not checked.
    reads : tuple of str or callable
        What ``what`` reads (:func:`dragonwing.params.config.reads_key`), or a function of the
        configuration returning it.
    what : str
        The function, for the message (``"dw.modes"``).

    Raises
    ------
    ParameterError
        As :func:`as_config`, or naming the first keyword key ``what`` does not read, or
        one read only for some values of another key that the configuration makes unread
        (:data:`dragonwing.params.conditional.CONDITIONS`, both keys named).
    """
    from dataclasses import fields

    from ..params import reads_key
    from ..params.conditional import check_conditional

    cfg = as_config(*parts, **sections)
    keys = reads(cfg) if callable(reads) else reads
    given = set()  # the keyword keys: a key read only for some values of another, checked
    for name, value in sections.items():
        if isinstance(value, Mapping):
            pairs = [(k, v) for k, v in value.items()]
        else:  # a section instance (as_config checked its type)
            default = type(value)()
            pairs = [(f.name, getattr(value, f.name)) for f in fields(value)
                     if getattr(value, f.name) != getattr(default, f.name)]  # fmt: skip
        for key, v in pairs:
            if not reads_key(keys, name, key):
                raise ParameterError(
                    f"{name}.{key}", v, f"left out: {what} does not read it "
                    "(docs/cli.md, 'Keys a command reads')",
                )  # fmt: skip
            given.add(f"{name}.{key}")
    check_conditional(cfg, keys, what, given)  # (dragonwing.params.conditional)
    return cfg


def _load(path: str | os.PathLike, cfg: Config) -> Config:
    """A TOML file on top of ``cfg``; its errors name the API's argument, not a CLI flag."""
    try:
        return load(path, cfg)
    except ParameterError as exc:
        if exc.name == "--config":
            raise ParameterError("configuration file", exc.value, exc.allowed) from None
        raise


@dataclass(frozen=True, repr=False)
class WingModel(_HasModes):
    """The wing a configuration describes, built once: the stage between the keys and
    every result (:func:`wing`).

    Every path that turns keys into a wing goes through :func:`wing`: the API's
    functions, the CLI's commands (which call them) and a study's cases (whose fast batch
    path is tested to agree with it). One rule for presets, overrides and validation then
    holds everywhere: the keys are validated by the configuration's sections (a preset and
    its overrides by :class:`~dragonwing.Plate`), and the validity warnings come from
    :func:`validity_warnings`.

    Attributes
    ----------
    config : Config
        The configuration (its plate and discretisation define the wing).
    modes : Modes
        All N modes of (K, M), ascending.
    system : SystemMatrices
        The basis, the planform and the matrices.
    plate : Plate
    discretisation : Discretisation
    mass_matrix, stiffness_matrix : ndarray, shape (N, N)
        M [kg] and K [N/m] in the basis coefficients (in air, ``air.added_mass``, M holds
        the plate's mass plus the air's added mass; ``system.structure.M`` the plate's).
    frequencies : ndarray, shape (N,)
        f_k [Hz], ascending.
    warnings : tuple of str
        The configuration's validity warnings (a thick plate); the results add theirs.
    """

    config: Config
    modes: Modes
    warnings: tuple[str, ...] = ()

    @property
    def system(self) -> SystemMatrices:
        return self.modes.system

    @property
    def plate(self):
        return self.config.plate

    @property
    def discretisation(self):
        return self.config.discretisation

    @property
    def mass_matrix(self) -> np.ndarray:
        return self.modes.system.M

    @property
    def stiffness_matrix(self) -> np.ndarray:
        return self.modes.system.K

    @property
    def frequencies(self) -> np.ndarray:
        return self.modes.frequencies_hz

    @property
    def planform(self):
        return self.modes.system.planform

    def __repr__(self) -> str:
        d, p = self.discretisation, self.plate
        name = f"preset {p.preset!r}, " if p.preset is not None else ""
        return (
            f"WingModel({name}{p.planform_kind} {p.length:.4g} m, f1 = "
            f"{self.frequencies[0]:.4g} Hz, {d.basis} {d.nx}x{d.ny} {d.form}"
            f"{', warnings' if self.warnings else ''})"
        )


def _wing(cfg: Config) -> WingModel:
    with blas_threads():
        m = config_modes(cfg)  # in air with [air] added_mass (docs/air.md)
    return WingModel(cfg, m, validity_warnings(cfg))


def wing(*config: Any, **sections: Any) -> WingModel:
    """The wing model of a configuration: plate, discretisation, M, K and modes.

    Parameters
    ----------
    *config, **sections
        The configuration (see :func:`as_config`); a :class:`WingModel` passes as its own.

    Returns
    -------
    WingModel
        Built once (cached by plate and discretisation) and passed down: the results of
        :func:`modes`, :func:`static`, :func:`respond`, :func:`lift` and
        :func:`frequency_response` for the same keys use this wing.
    """
    if len(config) == 1 and isinstance(config[0], WingModel) and not sections:
        w = config[0]
    else:
        w = _wing(configured(config, sections, MODAL_READS, "dw.wing"))
    _warn(w.warnings)
    return w
