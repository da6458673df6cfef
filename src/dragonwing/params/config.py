"""The complete configuration: :data:`SECTIONS` (TOML table -> section), :class:`Config`
(one instance of each section) and :func:`field_docs` (the keys' one-line descriptions)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from ..errors import ParameterError
from .air import Air
from .defaults import validated_base
from .flapping import Flapping
from .load import Damping, Distribution, InitialConditions, Load, Pulse
from .outputs import Lift, Static
from .plate import Plate
from .solver import Discretisation, TimeWindow
from .uvlm import Uvlm

__all__ = [
    "EQ31_READS",
    "FIXED_WING_READS",
    "FLAP_READS",
    "FRF_READS",
    "MODAL_READS",
    "RESPONSE_READS",
    "SECTIONS",
    "Config",
    "field_docs",
    "flap_reads",
    "lift_reads",
    "reads_key",
    "static_reads",
    "unread_keys",
]

#: :meth:`Config.from_dict` skips the checks of the values its base holds already
#: (:func:`~dragonwing.params.defaults.validated_base`); False checks every field again,
#: the reference that tests/test_keys_take_effect.py and benchmarks/batch.py compare with.
_SKIP_VALIDATED = True

#: Configuration sections by TOML table name.
SECTIONS: dict[str, type] = {
    "plate": Plate,
    "load": Load,
    "initial": InitialConditions,
    "air": Air,
    "discretisation": Discretisation,
    "time": TimeWindow,
    "lift": Lift,
    "static": Static,
    "damping": Damping,
    "pulse": Pulse,
    "distribution": Distribution,
    "flapping": Flapping,
    "uvlm": Uvlm,
}


@dataclass(frozen=True)
class Config:
    """A complete, validated configuration: one instance of each section."""

    plate: Plate = field(default_factory=Plate)
    load: Load = field(default_factory=Load)
    initial: InitialConditions = field(default_factory=InitialConditions)
    air: Air = field(default_factory=Air)
    discretisation: Discretisation = field(default_factory=Discretisation)
    time: TimeWindow = field(default_factory=TimeWindow)
    lift: Lift = field(default_factory=Lift)
    static: Static = field(default_factory=Static)
    damping: Damping = field(default_factory=Damping)
    pulse: Pulse = field(default_factory=Pulse)
    distribution: Distribution = field(default_factory=Distribution)
    flapping: Flapping = field(default_factory=Flapping)
    uvlm: Uvlm = field(default_factory=Uvlm)

    def __post_init__(self) -> None:
        for name, cls in SECTIONS.items():
            if not isinstance(getattr(self, name), cls):
                raise ParameterError(name, getattr(self, name), f"a {cls.__name__} instance")

    def __repr__(self) -> str:
        """Only the sections that differ from the defaults (still valid Python)."""
        parts = [
            f"{name}={getattr(self, name)!r}"
            for name, cls in SECTIONS.items()
            if getattr(self, name) != cls()
        ]
        return f"Config({', '.join(parts)})"

    def to_dict(self) -> dict[str, dict[str, Any]]:
        """Plain nested dict ``{section: {key: value}}``."""
        return {
            name: {f.name: getattr(getattr(self, name), f.name) for f in fields(cls)}
            for name, cls in SECTIONS.items()
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], base: Config | None = None) -> Config:
        """Build a configuration from ``{section: {key: value}}`` on top of ``base``.

        Raises
        ------
        ParameterError
            On an unknown section or key, or an invalid value.
        """
        base = base if base is not None else cls()
        updates: dict[str, Any] = {}
        for section, values in data.items():
            if section not in SECTIONS:
                raise ParameterError(
                    "config section", section, "one of " + ", ".join(repr(s) for s in SECTIONS)
                )
            if not isinstance(values, Mapping):
                raise ParameterError(section, values, "a table of key = value pairs")
            known = _names(SECTIONS[section])
            for key in values:
                if key not in known:
                    raise ParameterError(
                        f"{section} key", key, "one of " + ", ".join(repr(k) for k in sorted(known))
                    )
            # a plate's preset is one key: every plate key given (here or in ``base``)
            # overrides it, the others follow it (Plate.__post_init__, docs/wings.md)
            old = getattr(base, section)
            with validated_base(old if _SKIP_VALIDATED else None):  # its checks passed
                updates[section] = _replace(old, values)
        return _replace(base, updates)


_NAMES: dict[type, tuple[str, ...]] = {}


def _names(cls: type) -> tuple[str, ...]:
    """The field names of a dataclass, in order (cached)."""
    names = _NAMES.get(cls)
    if names is None:
        names = _NAMES[cls] = tuple(f.name for f in fields(cls))
    return names


def _replace(old: Any, changes: Mapping[str, Any]) -> Any:
    """``dataclasses.replace(old, **changes)`` (``changes``' keys are fields of ``old``,
    checked by the caller) without its per-call overhead: a new instance holding every
    field, then its ``__post_init__``, as the generated ``__init__`` of a frozen dataclass
    does; ``_SKIP_VALIDATED`` False uses ``dataclasses.replace`` itself."""
    if not _SKIP_VALIDATED:
        from dataclasses import replace

        return replace(old, **changes)
    cls = type(old)
    new = object.__new__(cls)
    have, into = old.__dict__, new.__dict__
    for name in _names(cls):
        into[name] = changes[name] if name in changes else have[name]
    new.__post_init__()
    return new


def field_docs(section: str) -> dict[str, str]:
    """One-line description of each key of a section, for the default TOML."""
    return {f.name: f.metadata.get("doc", "") for f in fields(SECTIONS[section])}


#: The wing and its modes: the plate, the discretisation, the air's added mass (docs/air.md).
MODAL_READS = ("plate", "discretisation", "air.added_mass", "air.density")
#: The pulse response: the wing, the load, the initial state, the window and damping.
RESPONSE_READS = (*MODAL_READS, "load", "initial", "time", "damping", "pulse", "distribution")
#: L(t) of Eq. 31: the stream and the chord reading of the lift.
EQ31_READS = ("air.inflow_speed", "air.density", "lift.chord", "lift.span_points")
#: The flapping cycle (``flap``, ``animate --flap``): the air's keys but Eqs. 28-29's.
FLAP_READS = ("plate", "discretisation", "damping", "flapping", "air", "!air.averaging_time")


def lift_reads(cfg: Config, uvlm: bool = True) -> tuple[str, ...]:
    """What the lift of the pulse response reads: with ``air.model = "uvlm"`` (and
    ``uvlm``, the command has the vortex lattice) the lattice and Eq. 31 beside it (not the
    readings of Eqs. 28-30), else Eqs. 28-31 (the Chang series' terms only with the
    ``chang`` static baseline)."""
    if uvlm and cfg.air.model == "uvlm":  # the impact: no flapping cycles
        impact = ("uvlm", "!uvlm.cycles", "!uvlm.coupling_tolerance")
        return (*RESPONSE_READS, *EQ31_READS, "air.model", *impact)
    static = ("static.series_terms",) if cfg.lift.static_method == "chang" else ()
    return (*RESPONSE_READS, *EQ31_READS, "air.model", "air.averaging_time", "lift", *static)


#: The frequency response (``dragonwing frf``, ``dw.frequency_response``): per unit load
#: (per Pa of p0, per N of a point force, per unit root acceleration), harmonic.
FRF_READS = (*MODAL_READS, "damping", "distribution", "!distribution.force",
             "load.include_weight",  # refused by name (a constant load)
             "!distribution.heave_acceleration", "!distribution.flap_acceleration",
             "pulse.shape")  # fmt: skip


#: A rigid wing in the stream (``dragonwing aero``, ``dw.fixed_wing``): no modes, no
#: response; the lattice's impact keys are refused by name.
FIXED_WING_READS = ("plate", "air.model", "air.inflow_speed", "air.density", "uvlm",
                    "!uvlm.steps_per_cycle", "!uvlm.modes", "!uvlm.cycles",
                    "!uvlm.coupling_tolerance")  # fmt: skip


def flap_reads(cfg: Config) -> tuple[str, ...]:
    """What the flapping cycle reads: :data:`FLAP_READS`, and with ``air.model = "uvlm"``
    the lattice's keys (but the impact's ``uvlm.modes``); the blade-element strips
    (``flapping.strips``) only where strips are integrated: the quasi-steady air, or the
    strip added mass without the lattice (which carries its own); the air's density not in
    the vacuum (``air.model = "none"`` without the strip added mass);
    ``flapping.rigid_reference`` only where a rigid wing is run beside the elastic one (an
    elastic wing in air)."""
    air = cfg.air
    reads = (*FLAP_READS, "uvlm", "!uvlm.modes") if air.model == "uvlm" else FLAP_READS
    strips = air.model == "quasi-steady" or (air.model != "uvlm" and air.added_mass == "strip")
    if air.model == "none" and air.added_mass != "strip":
        reads = (*reads, "!air.density")
    reads = reads if strips else (*reads, "!flapping.strips")
    # the rigid wing beside the elastic one: only an elastic wing in air has one
    beside = not cfg.flapping.rigid and (air.model != "none" or air.added_mass == "strip")
    return reads if beside else (*reads, "!flapping.rigid_reference")


def static_reads(cfg: Config) -> tuple[str, ...]:
    """What the static deflection reads (``dragonwing static``, the ``static_tip`` of a
    study): the plate, the load at its peak and the solver (the Ritz model's terms, or the
    Chang series')."""
    solver = ("discretisation",) if cfg.static.method == "ritz" else ("static.series_terms",)
    peak = ("load.pressure", "load.include_weight", "load.gravity", "distribution")
    return ("plate", "static.method", *peak, *solver)


def reads_key(reads: tuple[str, ...], section: str, key: str) -> bool:
    """True when a declaration of what is read, ``reads``, covers ``section.key``.

    ``reads`` holds ``"*"`` (every key), ``"section"`` (every key of a section, those added
    later included) or ``"section.key"``; an entry ``"!section.key"`` (or ``"!section"``)
    takes a key (a section) back out of what the others cover. A key named exactly wins
    over its section: ``("!load", "load.pressure")`` reads the pressure alone of
    ``[load]``, ``("load", "!load.gravity")`` all of it but the gravity. The rule is
    documented in docs/cli.md ("Keys a command reads").
    """
    name = f"{section}.{key}"
    if f"!{name}" in reads:
        return False
    if name in reads:
        return True
    if f"!{section}" in reads:
        return False
    return "*" in reads or section in reads


def unread_keys(config: Config, reads: tuple[str, ...]) -> list[tuple[str, str, Any, Any]]:
    """The keys of ``config`` that ``reads`` does not cover and whose value differs from
    the default, as ``(section, key, value, default)``, in the order of the sections.

    A key left at its default (a value equal to it: a file written by ``dragonwing
    config`` holds every key) changes nothing whether it is read or not, and is not listed.
    """
    out = []
    default = _DEFAULT[0] if _DEFAULT else _DEFAULT.append(Config()) or _DEFAULT[0]
    for section in SECTIONS:
        have, ref = getattr(config, section), getattr(default, section)
        if have == ref:
            continue
        for f in fields(SECTIONS[section]):
            value, base = getattr(have, f.name), getattr(ref, f.name)
            if value != base and not reads_key(reads, section, f.name):
                out.append((section, f.name, value, base))
    return out


#: The default configuration, built once (by :func:`unread_keys`).
_DEFAULT: list[Config] = []
