"""Keys read only for some values of another key: the registry :data:`CONDITIONS` and
its check (docs/cli.md, "Keys a command reads").

A command declares the keys it reads (:func:`~dragonwing.params.config.reads_key`); some of
them it reads only when another key, the *controlling* key, has one of some values:
``pulse.frequency`` only with ``pulse.shape = "sine"``, ``distribution.force`` only with
``distribution.kind = "point"``. One :class:`Condition` per such dependency, in
:data:`CONDITIONS`. A dependency holds for a command that reads both keys (a command that
does not read the controlling key never varies it: ``damping.ratio`` depends on
``flapping.rigid`` in ``dragonwing flap`` only). A value of the dependent key other than its
default (:func:`changed`) is refused when the controlling key makes it unread, on every path:
the CLI (:func:`dragonwing.cli.app.refuse_unread`), the API's keyword sections
(:func:`dragonwing.api.wing_model.configured`) and a study's base and axes
(``dragonwing.studies.study.check_study_keys``). The defaults are never refused, so the
complete file that ``dragonwing config`` writes is accepted by every command.

Conditions that hold only inside one command's own reading (the blade-element strips of
``dragonwing flap``, the Chang series' terms of a Chang baseline, the lattice's keys with
``air.model = "uvlm"``) are declared by that command's reads
(:func:`~dragonwing.params.config.flap_reads`, :func:`~dragonwing.params.config.lift_reads`,
:func:`~dragonwing.params.config.static_reads`), not here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..errors import ParameterError
from .config import Config, reads_key
from .defaults import KeyDefault, KeyDefaultText

__all__ = [
    "CONDITIONS",
    "CONTROLLERS",
    "Condition",
    "changed",
    "check_conditional",
    "conditional_error",
    "conditions_table",
    "key_value",
    "unread_conditional",
]


@dataclass(frozen=True)
class Condition:
    """One dependency: ``key`` is read only when ``controller`` has one of ``values``.

    Attributes
    ----------
    key : str
        The dependent key, ``"section.key"``.
    controller : str
        The controlling key, ``"section.key"``.
    values : tuple
        The controller's values with which ``key`` is read (``invert``: with which it is
        not read).
    invert : bool
        ``values`` are those with which ``key`` is not read.
    unless : str or None
        A key whose reading makes a command read ``key`` on another path too: the condition
        does not hold for such a command (``air.density`` is the added mass's in the
        modes, and also Eq. 31's wherever the stream ``air.inflow_speed`` is read).
    why : str
        Where the code reads ``key`` (one line, for docs/cli.md).
    """

    key: str
    controller: str
    values: tuple
    invert: bool = False
    unless: str | None = None
    why: str = ""

    def __post_init__(self) -> None:
        for name in (self.key, self.controller, *((self.unless,) if self.unless else ())):
            if not isinstance(name, str) or name.count(".") != 1:
                raise ParameterError("Condition key", name, 'a configuration key "section.key"')
        if not self.values:
            raise ParameterError("Condition.values", self.values, "at least one value")

    def reads_with(self, value: Any) -> bool:
        """True when ``key`` is read with the controller at ``value``."""
        return (value in self.values) != self.invert

    @property
    def when(self) -> str:
        """The controller's values with which ``key`` is read, as text
        (``pulse.shape = 'sine'``, ``pulse.shape other than 'file'``, ``flapping.file
        unset``)."""
        if self.values == (None,):
            return f"{self.controller} {'set' if self.invert else 'unset'}"
        shown = " or ".join(repr(v) for v in self.values)
        if self.invert:
            return f"{self.controller} other than {shown}"
        return f"{self.controller} = {shown}"

    def applies(self, reads: tuple[str, ...]) -> bool:
        """True when the dependency holds for a command reading ``reads``: it reads both
        keys (and not the ``unless`` key)."""
        return (
            reads_key(reads, *self.key.split("."))
            and reads_key(reads, *self.controller.split("."))
            and not (self.unless is not None and reads_key(reads, *self.unless.split(".")))
        )


_SHAPED = ("triangle", "ramp-hold", "trapezoid")
_NOT_FILE = ("file",)
_SINE = "the sinusoidal angles, replaced by a kinematics file (refused by the solver too)"
_ELASTIC = "the elastic wing's periodic solution and coupling (flight/run.py, flight/uvlm.py)"

#: Every key read only for some values of another key (one entry per dependency; the
#: same key may depend on two controlling keys, and is then read when both allow it).
CONDITIONS: tuple[Condition, ...] = (
    # the pulse's time history (model.HISTORIES)
    Condition("pulse.frequency", "pulse.shape", ("sine",), why="the sine's s(t)"),
    Condition("pulse.phase", "pulse.shape", ("sine",), why="the sine's s(t)"),
    Condition("pulse.rise_time", "pulse.shape", _SHAPED, why="the piecewise-linear s(t)"),
    Condition("pulse.fall_time", "pulse.shape", ("triangle", "trapezoid"),
              why="the piecewise-linear s(t) that falls"),
    Condition("pulse.file", "pulse.shape", ("file",), why="the CSV series"),
    # a CSV series replaces the amplitude and the pulse's length (model.time_load)
    Condition("load.pressure", "pulse.shape", _NOT_FILE, invert=True,
              why="the amplitude p0, which a file series replaces"),
    Condition("distribution.force", "pulse.shape", _NOT_FILE, invert=True,
              why="the amplitude F, which a file series replaces"),
    Condition("load.duration", "pulse.shape", _NOT_FILE, invert=True,
              why="t0 of s(t): a file series ends with its last row"),
    Condition("load.duration_periods", "pulse.shape", _NOT_FILE, invert=True,
              why="t0 of s(t): a file series ends with its last row"),
    # the load in space (model.DISTRIBUTIONS)
    Condition("load.pressure", "distribution.kind", ("paper", "uniform"),
              why="the pressure distributions' amplitude p0"),
    Condition("distribution.force", "distribution.kind", ("point",), why="the point force"),
    Condition("distribution.point_x", "distribution.kind", ("point",), why="the point force"),
    Condition("distribution.point_y", "distribution.kind", ("point",), why="the point force"),
    Condition("distribution.heave_acceleration", "distribution.kind", ("root",),
              why="the root motion"),
    Condition("distribution.flap_acceleration", "distribution.kind", ("root",),
              why="the root motion"),
    # the weight (model.load_vector, model.time_load)
    Condition("load.gravity", "load.include_weight", (True,), why="the weight rho h g"),
    Condition("load.include_weight", "distribution.kind", ("paper", "uniform"),
              why="a constant pressure (refused by the solver too)"),
    Condition("load.include_weight", "pulse.shape", ("rectangular",),
              why="a load on during the pulse (refused by the solver too)"),
    # lengths given in first periods replace the seconds (model.resolve_window)
    Condition("load.duration", "load.duration_periods", (0.0,),
              why="t0 in seconds, unless given in periods"),
    Condition("time.end", "time.end_periods", (0.0,),
              why="the window in seconds, unless given in periods"),
    # the trial functions (plate.basis: the Legendre basis has no roots)
    Condition("discretisation.roots", "discretisation.basis", ("beam",),
              why="the beam functions' eigenvalues"),
    # the plate's shape (params.plate, refused by the section too)
    Condition("plate.tip_thickness", "plate.thickness_profile", ("uniform",), invert=True,
              why="a tapered thickness (refused by the section too)"),
    Condition("plate.tip_width", "plate.outline", (None,),
              why="the trapezoid (an outline sets the planform; refused by the section too)"),
    Condition("plate.tip_offset", "plate.outline", (None,),
              why="the trapezoid (an outline sets the planform; refused by the section too)"),
    # the air in the structural model (plate.added_mass): the density is the added mass's
    Condition("air.density", "air.added_mass", ("strip",), unless="air.inflow_speed",
              why="the strip added mass, where no stream reads it (modes, impulse, frf, fit)"),
    # the air models (flight/run.py, aero/uvlm/cases.py)
    Condition("air.added_mass", "air.model", ("none", "quasi-steady"),
              why="the lattice carries its own added mass (refused by the solver too)"),
    Condition("air.rotational_rate", "air.model", ("quasi-steady",),
              why="the quasi-steady rotational force (refused by the solver too)"),
    Condition("air.inflow_speed", "flapping.forward_flight", (True,),
              why="flapping's free stream (refused by the solver too)"),
    Condition("air.inflow_angle", "flapping.forward_flight", (True,),
              why="flapping's free stream (refused by the solver too)"),
    # a measured cycle replaces the sinusoidal angles (flight/run.build_kinematics)
    *(
        Condition(f"flapping.{k}", "flapping.file", (None,), why=_SINE)
        for k in ("stroke_amplitude", "stroke_phase", "deviation_amplitude", "deviation_phase",
                  "pitch_mean", "pitch_amplitude", "pitch_phase")
    ),
    Condition("flapping.file_harmonics", "flapping.file", (None,), invert=True,
              why="the Fourier fit of the kinematics file"),
    # the rigid wing does not deform: no modal solution, no damping, no coupling
    Condition("flapping.rotating_frame_terms", "flapping.rigid", (False,), why=_ELASTIC),
    Condition("flapping.tolerance", "flapping.rigid", (False,), why=_ELASTIC),
    Condition("uvlm.coupling_tolerance", "flapping.rigid", (False,), why=_ELASTIC),
    *(
        Condition(f"damping.{k}", "flapping.rigid", (False,), why=_ELASTIC)
        for k in ("ratio", "ratios", "rayleigh_alpha", "rayleigh_beta")
    ),
    # the lattice's step (aero/uvlm/cases.time_step, flight/uvlm.steps_per_cycle)
    Condition("uvlm.steps_per_cycle", "uvlm.time_step", (None,),
              why="the step, unless uvlm.time_step sets it"),
)  # fmt: skip

#: The keys the commands' own reads branch on (:func:`~dragonwing.params.config.lift_reads`,
#: :func:`~dragonwing.params.config.flap_reads`, :func:`~dragonwing.params.config.static_reads`),
#: with the controlling keys of :data:`CONDITIONS`: a study sweeping one of them reads
#: different keys in different cases.
CONTROLLERS: tuple[str, ...] = tuple(
    dict.fromkeys(
        ("air.model", "air.added_mass", "lift.static_method", "static.method",
         *(c.controller for c in CONDITIONS))
    )
)  # fmt: skip

_MARKS = (KeyDefault, KeyDefaultText)
_DEFAULT: list[Config] = []


def _default() -> Config:
    if not _DEFAULT:
        _DEFAULT.append(Config())
    return _DEFAULT[0]


def key_value(config: Config, key: str) -> Any:
    """The value of ``"section.key"`` in ``config``."""
    section, name = key.split(".")
    return getattr(getattr(config, section), name)


def changed(config: Config, key: str) -> bool:
    """True when ``key`` holds a value other than its default, given (a plate or flapping
    key filled in by a preset, a :class:`~dragonwing.params.defaults.KeyDefault`, is not
    given)."""
    value = key_value(config, key)
    return type(value) not in _MARKS and value != key_value(_default(), key)


def unread_conditional(
    config: Config, reads: tuple[str, ...], keys: Any = None
) -> list[tuple[Condition, Any, Any]]:
    """The dependencies of :data:`CONDITIONS` that hold for ``reads`` and whose dependent
    key has a value other than its default (:func:`changed`) that the controlling key makes
    unread, as ``(condition, value, controller's value)``, in registry order; ``keys``
    (optional): only the dependent keys in it."""
    out = []
    for c in CONDITIONS:
        if keys is not None and c.key not in keys:
            continue
        if not changed(config, c.key) or not c.applies(reads):
            continue
        control = key_value(config, c.controller)
        if not c.reads_with(control):
            out.append((c, key_value(config, c.key), control))
    return out


def conditional_error(c: Condition, value: Any, control: Any, where: str) -> ParameterError:
    """The refusal of ``c.key = value`` with the controller at ``control``: one line naming
    both keys, their values and the values with which the key is read."""
    default = key_value(_default(), c.key)
    return ParameterError(
        c.key, value, f"its default {default!r}, or {c.when}: {where} reads {c.key} only "
        f"with {c.when} (here {c.controller} = {control!r}; docs/cli.md, 'Keys a command "
        "reads')",
    )  # fmt: skip


def check_conditional(config: Config, reads: tuple[str, ...], where: str, keys: Any = None) -> None:
    """Refuse the first key :func:`unread_conditional` finds.

    Parameters
    ----------
    config : Config
        The configuration.
    reads : tuple of str
        What the command reads (:func:`~dragonwing.params.config.reads_key`).
    where : str
        The command, for the message (``"dragonwing impulse"``, ``"dw.respond"``).
    keys : collection of str, optional
        Only these dependent keys (the API: the keys of its keyword sections).

    Raises
    ------
    ParameterError
        Naming the dependent key, its value, the controlling key, its value and the values
        with which the dependent key is read.
    """
    for c, value, control in unread_conditional(config, reads, keys):
        raise conditional_error(c, value, control, where)


def conditions_table() -> str:
    """:data:`CONDITIONS` as the Markdown table of docs/cli.md (tested to be the same)."""
    rows = ["| key | read only with | where |", "|---|---|---|"]
    for c in CONDITIONS:
        extra = f" (where `{c.unless}` is not read)" if c.unless else ""
        rows.append(f"| `{c.key}` | `{c.when}`{extra} | {c.why} |")
    return "\n".join(rows)
