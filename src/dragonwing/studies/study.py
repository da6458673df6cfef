"""Study files: a base configuration, the cases to run and the outputs to collect.

A study is a TOML file (all tables optional except one of ``[[axis]]``/``[axes.NAME]``
or ``[design]``)::

    [study]
    name = "thickness and stiffness"   # free text, kept in the result's attributes
    chunk = 250                        # cases per stored chunk (resume granularity)
    max_cases = 100000                 # more need --yes (yes=True); HARD_MAX_CASES at most
    on_error = "raise"                 # or "nan": a failing case gets NaN and its message

    [base]                             # the base configuration, on the defaults
    file = "wing.toml"                 # optional: a configuration file (relative to the study)
    [base.plate]                       # optional: any configuration section, on top of file
    thickness = 4e-4

    [[axis]]                           # a grid axis: exactly one of values/linspace/logspace
    key = "plate.thickness"            # any configuration key, "section.key"
    values = [3e-4, 4e-4, 5e-4]
    name = "h"                         # optional dimension name (default: the key)
    [[axis]]
    key = "plate.youngs_modulus"
    linspace = [5e9, 1e10, 6]          # numpy.linspace(start, stop, num)
    # logspace = [1e9, 1e11, 5]        # numpy.geomspace(start, stop, num): values, not exponents

    [outputs]
    names = ["frequencies", "kinds", "xi"]   # see dragonwing.studies.batch.OUTPUTS
    modes = 6                                # how many modes "frequencies"/"kinds" keep

``[axes.NAME]`` tables are the same as ``[[axis]]`` entries with ``name = NAME``. The grid is
the outer product of the axes (the first axis varies slowest). A random design replaces the
axes::

    [design]
    kind = "lhs"            # "montecarlo" | "lhs" | "sobol" (scipy.stats.qmc; sobol scrambled)
    n = 1000
    seed = 1
    correlation = [[1.0, 0.5], [0.5, 1.0]]   # optional: of (h, E), a Gaussian copula
    [design.variables.h]    # one table per random variable (real-valued keys only)
    key = "plate.thickness"
    distribution = "uniform"    # low, high
    low = 3e-4
    high = 6e-4
    [design.variables.E]
    key = "plate.youngs_modulus"
    distribution = "lognormal"  # mu, sigma of log(value) (numpy's convention)
    mu = 22.7                   # or mean, std of the value itself (converted to mu, sigma)
    sigma = 0.1
    # distribution = "normal"   # mean, std

The cases of a random design are drawn from the unit hypercube by the chosen generator and
mapped through each variable's inverse distribution function, so a seeded design is
reproducible. Every input error is a :class:`~dragonwing.errors.ParameterError` naming the
study key.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from .._version import __version__
from ..config import dumps, load
from ..errors import ParameterError
from ..files import MAX_CONFIG_BYTES, read_input_text
from ..params import SECTIONS, Config, reads_key

__all__ = [
    "DESIGN_KINDS",
    "DISTRIBUTIONS",
    "HARD_MAX_CASES",
    "MAX_CASES",
    "Axis",
    "Design",
    "Study",
    "Variable",
    "load_study",
    "loads_study",
]

#: Default limit on the number of cases of a study run without ``--yes``.
MAX_CASES = 100_000
#: Largest number of cases of any study, ``--yes`` or not (split a larger one): the
#: cases are counted from the axes (or ``design.n``) before any array is made.
HARD_MAX_CASES = 10_000_000
#: The configuration keys that name input files (an output may be none of them).
PATH_KEYS = ("plate.outline", "pulse.file")
#: Default number of cases per stored chunk.
DEFAULT_CHUNK = 250
#: The random designs a study file may name.
DESIGN_KINDS = ("montecarlo", "lhs", "sobol")
#: Distributions of random design variables and their parameters.
DISTRIBUTIONS: dict[str, tuple[str, ...]] = {
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "lognormal": ("mu", "sigma"),
}
#: The other parameter pair a distribution accepts: a lognormal by the mean and standard
#: deviation of the value itself (a measurement "8.8 +- 1.8 mg"), converted to (mu, sigma).
ALTERNATIVE_PARAMETERS: dict[str, tuple[str, ...]] = {"lognormal": ("mean", "std")}
_SPEC_KEYS = ("values", "linspace", "logspace")


def _field(key: Any, where: str):
    """The dataclass field of a "section.key" name, or a ParameterError naming ``where``."""
    if not isinstance(key, str) or key.count(".") != 1:
        raise ParameterError(where, key, 'a configuration key "section.key"')
    section, name = key.split(".")
    if section not in SECTIONS:
        raise ParameterError(where, key, "a key of a section " + ", ".join(SECTIONS))
    known = {f.name: f for f in fields(SECTIONS[section])}
    if name not in known:
        raise ParameterError(where, key, f"a key of [{section}]: " + ", ".join(sorted(known)))
    return section, name, known[name]


def output_reads(output: str, base: Config) -> tuple[str, ...]:
    """The keys a study output depends on in a case of configuration ``base`` (the
    vocabulary of :func:`dragonwing.params.config.reads_key`), as the command computing it
    reads them (``static``, ``impulse``, ``lift``, ``flap``): a solver choice's branch
    (the Ritz terms or the Chang series') is the one ``base`` takes, so a study sweeping the
    choice reads each branch in some of its cases (``check_study_keys``)."""
    from ..params.config import MODAL_READS, RESPONSE_READS, flap_reads, lift_reads, static_reads
    from .batch import FLAP_OUTPUTS, OUTPUTS

    if output in ("frequencies", "kinds"):
        return MODAL_READS
    if output == "static_tip":
        return static_reads(base)
    if output == "max_tip":
        return RESPONSE_READS
    if output in FLAP_OUTPUTS:  # the lattice's keys with air.model = "uvlm"
        return flap_reads(base)
    if output in OUTPUTS:  # the lifts of Eqs. 28-31
        return lift_reads(base, uvlm=False)
    raise ParameterError("outputs.names", output, "one of " + ", ".join(OUTPUTS))


#: Most representative cases :func:`case_classes` builds (a product of the values of the
#: swept controlling keys); beyond, each swept controlling key is varied alone on the base.
MAX_CLASSES = 512
#: Most cases tried to make one class of cases a valid configuration.
MAX_TRIES = 16


def case_classes(
    base: Config, axes: tuple[Axis, ...] = (), design: Design | None = None
) -> list[Config]:
    """One configuration per class of cases that read the same keys: the base with each
    combination of the values the study gives the controlling keys
    (:data:`dragonwing.params.conditional.CONTROLLERS`; of a random design, one drawn value
    per pattern of its conditions), with the first values of the other axes (or draws of
    the other variables) that make it a valid configuration. A combination no such case
    makes valid is left out (its cases fail by themselves); the base is the one class of
    a study that sweeps no controlling key."""
    from itertools import islice, product

    from ..params.conditional import CONDITIONS, CONTROLLERS

    choices: list[tuple[str, tuple]] = []
    rests: list[dict[str, Any]] = [{}]  # the other keys' values, tried in turn
    if design is None:
        choices = [(a.key, a.values) for a in axes if a.key in CONTROLLERS]
        other = [a for a in axes if a.key not in CONTROLLERS]
        if other:
            rests = [dict(zip([a.key for a in other], vs, strict=True))
                     for vs in islice(product(*(a.values for a in other)), MAX_TRIES)]  # fmt: skip
    elif any(v.key in CONTROLLERS for v in design.variables):  # (drawn only then)
        drawn = design.samples()
        for v in design.variables:
            if v.key not in CONTROLLERS:
                continue
            values = np.asarray(drawn[v.name], float)
            conds = [c for c in CONDITIONS if c.controller == v.key]
            pattern = np.stack(
                [np.isin(values, [x for x in c.values if x is not None]) != c.invert
                 for c in conds] or [np.zeros(values.size, bool)], axis=1,
            )  # fmt: skip
            _, first = np.unique(pattern, axis=0, return_index=True)
            choices.append((v.key, tuple(float(values[i]) for i in sorted(first))))
        other = [v for v in design.variables if v.key not in CONTROLLERS]
        if other:
            n = min(design.n, MAX_TRIES)
            rests = [{v.key: float(drawn[v.name][i]) for v in other} for i in range(n)]
    if not choices:
        return [base]
    if math.prod(len(values) for _, values in choices) <= MAX_CLASSES:
        combos = [dict(zip([k for k, _ in choices], vs, strict=True))
                  for vs in product(*(values for _, values in choices))]  # fmt: skip
    else:
        combos = [{k: v} for k, values in choices for v in values]
    out = []
    for combo in combos:
        for rest in rests:
            data: dict[str, dict[str, Any]] = {}
            for key, value in {**rest, **combo}.items():
                section, name = key.split(".")
                data.setdefault(section, {})[name] = value
            try:
                out.append(Config.from_dict(data, base))
                break
            except ParameterError:
                continue
    return out or [base]


def _read_by(key: str, outputs: tuple[str, ...], classes: list[Config]):
    """(read, condition): whether some output of some class of cases reads ``key``; when
    none does but one would with another value of a controlling key, the first such
    (condition, controller's values in the study)."""
    from ..params.conditional import CONDITIONS, key_value

    section, name = key.split(".")
    blocked = None
    for cfg in classes:
        for o in outputs:
            reads = output_reads(o, cfg)
            if not reads_key(reads, section, name):
                continue
            stop = next(
                (c for c in CONDITIONS if c.key == key and c.applies(reads)
                 and not c.reads_with(key_value(cfg, c.controller))),
                None,
            )  # fmt: skip
            if stop is None:
                return True, None
            blocked = blocked or stop
    if blocked is None:
        return False, None
    seen = tuple(dict.fromkeys(key_value(cfg, blocked.controller) for cfg in classes))
    return False, (blocked, seen)


def check_study_keys(
    base: Config,
    outputs: tuple[str, ...],
    axes: tuple[Axis, ...] = (),
    design: Design | None = None,
) -> None:
    """Refuse a key of the study that none of its cases reads (docs/cli.md, "Keys a
    command reads"; docs/sweep.md): an axis or design variable (every case would hold the
    same values), and a key of the base with a value other than its default that is not
    swept (as ``dragonwing CMD`` refuses a flag it does not read). A key read only for some
    values of another key (:data:`dragonwing.params.conditional.CONDITIONS`) is read by a
    case whose controlling key allows it: an axis over ``pulse.shape`` makes
    ``pulse.frequency`` read by its ``"sine"`` cases.

    Raises
    ------
    ParameterError
        Naming the key, its value, and the outputs (or the controlling key and the values
        with which it is read).
    """
    from ..params.conditional import changed, key_value

    classes = case_classes(base, axes, design)
    swept = [a.key for a in axes] if design is None else [v.key for v in design.variables]
    names = f"outputs.names = {list(outputs)}"
    for key in swept:
        read, blocked = _read_by(key, outputs, classes)
        if read:
            continue
        if blocked is None:
            raise ParameterError(
                "axis key", key, f"a key some study output depends on ({names} do not read it; "
                "docs/cli.md, 'Keys a command reads')",
            )  # fmt: skip
        c, seen = blocked
        raise ParameterError(
            "axis key", key, f"a key some case reads: {names} read {key} only with {c.when} "
            f"(the cases have {c.controller} = {', '.join(repr(v) for v in seen)}; docs/cli.md, "
            "'Keys a command reads')",
        )  # fmt: skip
    for section, cls in SECTIONS.items():
        if getattr(base, section) == cls():
            continue
        for f in fields(cls):
            key = f"{section}.{f.name}"
            if key in swept or not changed(base, key):
                continue
            read, blocked = _read_by(key, outputs, classes)
            if read:
                continue
            value, default = key_value(base, key), key_value(Config(), key)
            if blocked is None:
                raise ParameterError(
                    key, value, f"its default {default!r}, or left out: the study's {names} do "
                    "not read it (docs/cli.md, 'Keys a command reads')",
                )  # fmt: skip
            c, seen = blocked
            raise ParameterError(
                key, value, f"its default {default!r}, or {c.when}: the study's {names} read "
                f"{key} only with {c.when} (here {c.controller} = "
                f"{', '.join(repr(v) for v in seen)}; docs/cli.md, 'Keys a command reads')",
            )  # fmt: skip


def _flapping_key(key: str) -> bool:
    """Whether only `dragonwing flap` (the flapping outputs) reads the key."""
    return key.startswith(("flapping.", "uvlm.")) or key in (
        "air.model", "air.inflow_angle", "air.rotational_rate"
    )  # fmt: skip


def _kind(f) -> type:
    """float, int, bool or str: the type of a configuration field's values."""
    if f.default is not None:
        return type(f.default)
    hint = str(f.type)  # an optional key, e.g. "float | None"
    for kind in (bool, int, float, str):
        if kind.__name__ in hint:
            return kind
    return str


def _plain(value: Any, kind: type, where: str) -> Any:
    """A Python value of the field's type (numpy scalars converted)."""
    if isinstance(value, np.generic):
        value = value.item()
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if kind is int and isinstance(value, float) and value.is_integer():
        return int(value)
    if kind is not type(value):
        raise ParameterError(where, value, f"a {kind.__name__} for this key")
    return value


@dataclass(frozen=True)
class Axis:
    """One grid axis: a configuration key and its values.

    Attributes
    ----------
    name : str
        Dimension name of the result.
    key : str
        Configuration key ``"section.key"``.
    values : tuple
        The values, in the key's type (SI units).
    """

    name: str
    key: str
    values: tuple


@dataclass(frozen=True)
class Variable:
    """One random design variable.

    Attributes
    ----------
    name, key : str
        Variable name in the result and configuration key ``"section.key"``.
    distribution : {"uniform", "normal", "lognormal"}
    parameters : tuple of float
        (low, high), (mean, std) or (mu, sigma) of log(value) (a lognormal given by the
        mean and std of the value is stored as its (mu, sigma)).
    """

    name: str
    key: str
    distribution: str
    parameters: tuple[float, ...]

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """Inverse distribution function at u in (0, 1) [units of the key]."""
        from scipy.stats import norm

        a, b = self.parameters
        if self.distribution == "uniform":
            return a + (b - a) * u
        if self.distribution == "normal":
            return norm.ppf(u, loc=a, scale=b)
        return np.exp(norm.ppf(u, loc=a, scale=b))


@dataclass(frozen=True)
class Design:
    """A random design of ``n`` cases.

    Attributes
    ----------
    kind : {"montecarlo", "lhs", "sobol"}
    n : int
    seed : int
    variables : tuple of Variable
    correlation : tuple of tuple of float, optional
        The correlation matrix of the variables' normal scores (in variable order),
        symmetric positive definite with unit diagonal; None: independent
        (:meth:`unit_samples`).
    """

    kind: str
    n: int
    seed: int
    variables: tuple[Variable, ...]
    correlation: tuple[tuple[float, ...], ...] | None = None

    def unit_samples(self) -> np.ndarray:
        """Points in the unit hypercube, shape (n, n_variables).

        With a :attr:`correlation` matrix R the points are coupled by a Gaussian copula:
        z = Phi^-1(u) (independent standard normal scores), z' = z L^T with R = L L^T,
        u' = Phi(z'). Each variable keeps its distribution; the normal scores have the
        correlation R, so normal variables have correlation R and lognormal ones have it
        between their logarithms.
        """
        from scipy.stats import norm, qmc

        d = len(self.variables)
        if self.kind == "montecarlo":
            u = np.random.default_rng(self.seed).random((self.n, d))
        elif self.kind == "lhs":
            u = qmc.LatinHypercube(d, seed=self.seed).random(self.n)
        else:
            u = qmc.Sobol(d, scramble=True, seed=self.seed).random(self.n)
        tiny = np.finfo(float).eps
        u = np.clip(u, tiny, 1.0 - tiny)  # finite normal quantiles
        if self.correlation is not None:
            L = np.linalg.cholesky(np.asarray(self.correlation, float))
            u = np.clip(norm.cdf(norm.ppf(u) @ L.T), tiny, 1.0 - tiny)
        return u

    def samples(self) -> dict[str, np.ndarray]:
        """Each variable's values, shape (n,), by variable name."""
        u = self.unit_samples()
        return {v.name: v.ppf(u[:, i]) for i, v in enumerate(self.variables)}


@dataclass(frozen=True)
class Study:
    """A parsed study: base configuration, cases, outputs.

    Attributes
    ----------
    base : Config
        The resolved base configuration.
    axes : tuple of Axis
        Grid axes (empty for a random design).
    design : Design or None
        Random design (None for a grid).
    outputs : tuple of str
        Output names (keys of :data:`dragonwing.studies.batch.OUTPUTS`).
    modes : int
        Number of modes kept by the per-mode outputs.
    name : str
    chunk : int
        Cases per stored chunk.
    max_cases : int
        Largest number of cases run without confirmation.
    on_error : {"raise", "nan"}
        A failing case stops the study, or gets NaN outputs and its message in ``error``.
    text : str
        The study file's text (kept in the result).
    files : tuple of str
        The files the study was read from (the study file, its ``base.file``, ``--config``),
        see :attr:`inputs`.
    """

    base: Config
    axes: tuple[Axis, ...] = ()
    design: Design | None = None
    outputs: tuple[str, ...] = ("frequencies",)
    modes: int = 6
    name: str = ""
    chunk: int = DEFAULT_CHUNK
    max_cases: int = MAX_CASES
    on_error: str = "raise"
    text: str = field(default="", compare=False)
    _samples: dict = field(default_factory=dict, compare=False, repr=False)
    files: tuple[str, ...] = field(default=(), compare=False, repr=False)

    @property
    def inputs(self) -> tuple[str, ...]:
        """Every file the study reads: :attr:`files`, and the outline and load files its
        base and its axes name (an output may be none of them)."""
        out = list(self.files)
        for key in PATH_KEYS:
            section, name = key.split(".")
            value = getattr(getattr(self.base, section), name)
            if isinstance(value, str) and value:
                out.append(value)
            for a in self.axes:
                if a.key == key:
                    out += [v for v in a.values if isinstance(v, str) and v]
        return tuple(dict.fromkeys(out))

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the case array: one entry per axis, or (n,) for a design."""
        if self.design is not None:
            return (self.design.n,)
        return tuple(len(a.values) for a in self.axes)

    @property
    def dims(self) -> tuple[str, ...]:
        """Dimension names of the case array."""
        return ("case",) if self.design is not None else tuple(a.name for a in self.axes)

    @property
    def size(self) -> int:
        """Number of cases."""
        return math.prod(self.shape)

    @property
    def keys(self) -> tuple[str, ...]:
        """The configuration keys varied, in axis or variable order."""
        items = self.design.variables if self.design is not None else self.axes
        return tuple(a.key for a in items)

    def samples(self) -> dict[str, np.ndarray]:
        """Random design values by variable name (computed once)."""
        if not self._samples and self.design is not None:
            self._samples.update(self.design.samples())
        return self._samples

    def case_values(self, start: int, stop: int) -> list[dict[str, Any]]:
        """The varied values ``{"section.key": value}`` of cases ``start .. stop - 1``."""
        out = []
        if self.design is not None:
            s = self.samples()
            for i in range(start, stop):
                out.append({v.key: float(s[v.name][i]) for v in self.design.variables})
            return out
        for i in range(start, stop):
            index = np.unravel_index(i, self.shape)
            out.append({a.key: a.values[j] for a, j in zip(self.axes, index, strict=True)})
        return out

    def configs(self, start: int, stop: int) -> list[Config | ParameterError]:
        """Validated configurations of cases ``start .. stop - 1``.

        Raises
        ------
        ParameterError
            Naming the case and the key, if a case's configuration is invalid (with
            ``on_error = "nan"`` the error takes the case's place in the list instead).
        """
        out = []
        for i, values in zip(range(start, stop), self.case_values(start, stop), strict=True):
            data: dict[str, dict[str, Any]] = {}
            for key, value in values.items():
                section, name = key.split(".")
                data.setdefault(section, {})[name] = value
            try:
                out.append(Config.from_dict(data, self.base))
            except ParameterError as exc:
                if self.on_error == "nan":
                    out.append(exc)
                    continue
                raise ParameterError(f"case {i}: {exc.name}", exc.value, exc.allowed) from None
        return out

    def coords(self) -> dict[str, tuple[tuple[str, ...], np.ndarray, dict]]:
        """Coordinates of the result: name -> (dims, values, attrs)."""
        out = {}
        if self.design is not None:
            s = self.samples()
            out["case"] = (("case",), np.arange(self.design.n), {})
            for v in self.design.variables:
                out[v.name] = (("case",), s[v.name], {"key": v.key, **_doc_attrs(v.key)})
            return out
        for a in self.axes:
            out[a.name] = ((a.name,), np.asarray(a.values), {"key": a.key, **_doc_attrs(a.key)})
        return out

    @property
    def digest(self) -> str:
        """SHA-256 of everything that determines the stored results (resume checks it):
        the study, the resolved base, a random design's drawn values and dragonwing's
        source (a code edit between an interruption and a resume invalidates the chunks)."""
        drawn = hashlib.sha256()
        for name, values in sorted(self.samples().items()):
            drawn.update(name.encode() + np.ascontiguousarray(values, dtype="<f8").tobytes())
        spec = {
            "version": __version__,
            "source": _source_digest(),
            "samples": drawn.hexdigest() if self.design is not None else None,
            "base": self.base.to_dict(),
            "axes": [[a.name, a.key, list(a.values)] for a in self.axes],
            "design": None
            if self.design is None
            else {
                "kind": self.design.kind,
                "n": self.design.n,
                "seed": self.design.seed,
                "variables": [
                    [v.name, v.key, v.distribution, list(v.parameters)]
                    for v in self.design.variables
                ],
                "correlation": self.design.correlation,
            },
            "outputs": list(self.outputs),
            "modes": self.modes,
            "chunk": self.chunk,
            "on_error": self.on_error,
        }
        text = json.dumps(spec, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()

    def base_toml(self) -> str:
        """The resolved base configuration as a complete TOML file."""
        return dumps(self.base, header="resolved base configuration of the study")


@lru_cache(maxsize=1)
def _source_digest() -> str:
    """SHA-256 of dragonwing's Python source files (path and content, in path order)."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        h.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


def _doc_attrs(key: str) -> dict[str, str]:
    section, name = key.split(".")
    doc = next(f.metadata.get("doc", "") for f in fields(SECTIONS[section]) if f.name == name)
    attrs = {"long_name": doc}
    if doc.endswith("]") and "[" in doc:
        attrs["units"] = doc[doc.rindex("[") + 1 : -1]
    return attrs


def _table(data: Any, where: str) -> Mapping:
    if not isinstance(data, Mapping):
        raise ParameterError(where, data, "a table")
    return data


def _unknown(data: Mapping, allowed: tuple[str, ...], where: str) -> None:
    for key in data:
        if key not in allowed:
            raise ParameterError(f"{where} key", key, "one of " + ", ".join(allowed))


def _axis(entry: Any, where: str, name: str | None, folder: Path | None = None) -> Axis:
    entry = _table(entry, where)
    _unknown(entry, ("key", "name", *_SPEC_KEYS), where)
    if "key" not in entry:
        raise ParameterError(f"{where}.key", None, 'given: the configuration key "section.key"')
    key = entry["key"]
    _section, _fname, f = _field(key, f"{where}.key")
    kind = _kind(f)
    if kind not in (float, int, bool, str):  # e.g. damping.ratios: not a coordinate
        raise ParameterError(f"{where}.key", key, "a scalar key (set a list-valued key in [base])")
    specs = [k for k in _SPEC_KEYS if k in entry]
    if len(specs) != 1:
        raise ParameterError(where, key, "exactly one of values, linspace, logspace")
    spec = specs[0]
    raw = entry[spec]
    if spec == "values":
        if not isinstance(raw, list):
            raise ParameterError(f"{where}.values", raw, "a list")
        values = raw
    else:
        if not (isinstance(raw, list) and len(raw) == 3):
            raise ParameterError(f"{where}.{spec}", raw, "[start, stop, num]")
        start, stop, num = raw
        for v in (start, stop):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ParameterError(f"{where}.{spec}", raw, "finite start and stop")
        if isinstance(num, bool) or not isinstance(num, int) or num < 0:
            raise ParameterError(f"{where}.{spec}", raw, "an integer num >= 1")
        if spec == "logspace" and (start <= 0 or stop <= 0):
            raise ParameterError(f"{where}.logspace", raw, "start and stop > 0")
        gen = np.linspace if spec == "linspace" else np.geomspace
        values = gen(start, stop, num).tolist() if num else []
        if kind is int:
            if not all(float(v).is_integer() for v in values):
                raise ParameterError(f"{where}.{spec}", raw, f"integer values for {key}")
    if not values:
        raise ParameterError(f"{where}.{spec}", raw, "a non-empty list of values")
    values = tuple(_plain(v, kind, f"{where}.{spec}") for v in values)
    if len(set(values)) != len(values):
        raise ParameterError(f"{where}.{spec}", raw, "distinct values")
    if name is not None and entry.get("name", name) != name:  # two names: which one?
        raise ParameterError(
            f"{where}.name", entry["name"], f"unset in [{where}] (its name is {name!r})"
        )
    if key in _PATH_AXES and folder is not None:  # relative to the study, as in [base]
        values = tuple(_relative(v, folder) for v in values)
    return Axis(entry.get("name", name) or key, key, values)


#: Axis keys whose values are file paths (relative ones are read from the study's folder).
_PATH_AXES = ("plate.outline", "pulse.file")


def _relative(path: str, folder: Path) -> str:
    """A relative path of a study file resolved against the study's folder."""
    return path if Path(path).is_absolute() else os.fspath(folder / path)


def _variable(entry: Any, where: str, name: str) -> Variable:
    entry = _table(entry, where)
    dist = entry.get("distribution")
    if dist not in DISTRIBUTIONS:
        raise ParameterError(f"{where}.distribution", dist, "one of " + ", ".join(DISTRIBUTIONS))
    params = DISTRIBUTIONS[dist]
    other = ALTERNATIVE_PARAMETERS.get(dist, ())
    if other and any(p in entry for p in other):
        if any(p in entry for p in params):
            raise ParameterError(
                f"{where}.{params[0]}", entry.get(params[0], entry.get(params[1])),
                f"unset with {' and '.join(other)} (give one pair: "
                f"{', '.join(params)} or {', '.join(other)})",
            )  # fmt: skip
        params = other
    _unknown(entry, ("key", "distribution", *params, *other), where)
    if "key" not in entry:
        raise ParameterError(f"{where}.key", None, 'given: the configuration key "section.key"')
    key = entry["key"]
    _, _, f = _field(key, f"{where}.key")
    if _kind(f) is not float:
        raise ParameterError(f"{where}.key", key, "a real-valued key (use a grid axis)")
    values = []
    for p in params:
        v = entry.get(p)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ParameterError(
                f"{where}.{p}", v, f"a finite number ({dist}: {', '.join(params)})"
            )
        values.append(float(v))
    a, b = values
    if dist == "uniform" and not a < b:
        raise ParameterError(f"{where}.high", b, f"> low = {a!r}")
    if dist != "uniform" and not b > 0:
        raise ParameterError(f"{where}.{params[1]}", b, "> 0")
    if params == ALTERNATIVE_PARAMETERS.get(dist):  # lognormal by its mean and std
        if not a > 0:
            raise ParameterError(f"{where}.mean", a, "> 0 (a lognormal variable is positive)")
        sigma2 = math.log1p((b / a) ** 2)  # E = exp(mu + s^2 / 2), Var = (e^(s^2) - 1) E^2
        a, b = math.log(a) - 0.5 * sigma2, math.sqrt(sigma2)
    return Variable(name, key, dist, (a, b))


def _correlation(data: Any, names: list[str]) -> tuple[tuple[float, ...], ...]:
    """``design.correlation``: a symmetric positive definite matrix with unit diagonal, one
    row per variable in the order of ``[design.variables]``."""
    n = len(names)
    allowed = (
        f"a symmetric positive definite {n} x {n} matrix with unit diagonal and entries in "
        f"(-1, 1), rows and columns in the order of the variables ({', '.join(names)})"
    )
    if not (isinstance(data, list) and len(data) == n):
        raise ParameterError("design.correlation", data, allowed)
    rows = []
    for row in data:
        if not (isinstance(row, list) and len(row) == n):
            raise ParameterError("design.correlation", data, allowed)
        for v in row:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ParameterError("design.correlation", data, allowed)
        rows.append(tuple(float(v) for v in row))
    R = np.array(rows)
    off = R[~np.eye(n, dtype=bool)]
    if not (np.array_equal(R, R.T) and np.all(np.diag(R) == 1.0) and np.all(np.abs(off) < 1)):
        raise ParameterError("design.correlation", data, allowed)
    if np.linalg.eigvalsh(R)[0] <= 1e-12:
        raise ParameterError(
            "design.correlation", data, allowed + f"; its smallest eigenvalue is "
            f"{np.linalg.eigvalsh(R)[0]:.3g}",
        )  # fmt: skip
    return tuple(rows)


def _design(data: Any) -> Design:
    data = _table(data, "design")
    _unknown(data, ("kind", "n", "seed", "variables", "correlation"), "design")
    kind = data.get("kind")
    if kind not in DESIGN_KINDS:
        raise ParameterError("design.kind", kind, "one of " + ", ".join(DESIGN_KINDS))
    n, seed = data.get("n"), data.get("seed", 0)
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ParameterError("design.n", n, "an integer >= 1")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ParameterError("design.seed", seed, "an integer >= 0")
    variables = _table(data.get("variables", {}), "design.variables")
    if not variables:
        raise ParameterError("design.variables", {}, "at least one [design.variables.NAME] table")
    out = tuple(_variable(v, f"design.variables.{k}", k) for k, v in variables.items())
    _distinct_keys([v.key for v in out], "design.variables")
    correlation = None
    if "correlation" in data:
        correlation = _correlation(data["correlation"], [v.name for v in out])
    return Design(kind, n, seed, out, correlation)


def _distinct_keys(keys: list[str], where: str) -> None:
    seen = set()
    for k in keys:
        if k in seen:
            raise ParameterError(f"{where} key", k, "varied by one axis or variable only")
        seen.add(k)


def _base(data: Any, folder: Path, base: Config | None) -> tuple[Config, str | None]:
    """The base configuration and the path of its ``base.file`` (None without one)."""
    data = dict(_table(data, "base"))
    cfg = base if base is not None else Config()
    path = data.pop("file", None)
    if path is not None:
        if not isinstance(path, str):
            raise ParameterError("base.file", path, "a path string")
        p = Path(path)
        path = os.fspath(p if p.is_absolute() else folder / p)
        cfg = load(path, cfg, name="base.file")
    for section in data:
        if section not in SECTIONS:
            raise ParameterError("base section", section, "file or one of " + ", ".join(SECTIONS))
    plate = data.get("plate")
    if isinstance(plate, Mapping) and isinstance(plate.get("outline"), str):
        # relative to the study's folder, as base.file (and as config.load does)
        data["plate"] = {**plate, "outline": _relative(plate["outline"], folder)}
    cfg = Config.from_dict(data, cfg)
    return cfg, path


def _axis_count(entry: Any) -> tuple[str, int] | None:
    """(spec key, number of values) of an axis entry, read without making any array
    (None for a malformed entry: :func:`_axis` names its error)."""
    if not isinstance(entry, Mapping):
        return None
    specs = [k for k in _SPEC_KEYS if k in entry]
    if len(specs) != 1:
        return None
    raw = entry[specs[0]]
    if specs[0] == "values":
        return ("values", len(raw)) if isinstance(raw, list) else None
    if isinstance(raw, list) and len(raw) == 3:
        num = raw[2]
        if isinstance(num, int) and not isinstance(num, bool) and num > 0:
            return specs[0], num
    return None


def _check_count(entries: list[tuple[str, Any]], max_cases: int, yes: bool) -> None:
    """Refuse a grid of more than ``max_cases`` cases (``HARD_MAX_CASES`` with ``yes``),
    counted from the axes' specifications before any value is made."""
    counts = []
    for where, entry in entries:
        got = _axis_count(entry)
        if got is not None:
            key = entry.get("key")
            counts.append((f"{where}.{got[0]} ({key})" if isinstance(key, str) else where, got[1]))
    total = math.prod(n for _, n in counts)
    limit = HARD_MAX_CASES if yes else max_cases
    if counts and total > limit:
        where, n = max(counts, key=lambda c: c[1])
        raise ParameterError(where, n, _too_many(total, max_cases, yes, "a grid"))


def _too_many(total: int, max_cases: int, yes: bool, what: str) -> str:
    if yes:
        return f"{what} of at most {HARD_MAX_CASES} cases, even with --yes (it has {total})"
    return (
        f"{what} of at most study.max_cases = {max_cases} cases (it has {total}; --yes "
        f"(yes=True) allows up to {HARD_MAX_CASES})"
    )


def loads_study(
    text: str,
    folder: str | os.PathLike = ".",
    base: Config | None = None,
    *,
    yes: bool = False,
    source: str = "TOML",
) -> Study:
    """Parse a study from TOML text.

    ``folder`` is where ``base.file`` is relative to; ``base`` (default: the defaults) is the
    configuration the study's ``[base]`` applies to. The cases are counted from the axes
    (or ``design.n``) before any value is made: more than ``study.max_cases`` are refused
    unless ``yes`` (``--yes``), more than :data:`HARD_MAX_CASES` always. ``source`` (the
    study file's path) names the text in a TOML syntax error.

    Raises
    ------
    ParameterError
        Naming the study key, on any invalid entry.
    """
    from ..config import parse_toml, resolve_paths
    from .batch import OUTPUTS, check_modes

    data = parse_toml(text, "study file", source)  # invalid or too deeply nested TOML: one line
    if isinstance(data.get("base"), dict):  # a relative path in [base]: from the study's folder
        data["base"] = resolve_paths(data["base"], folder)
    _unknown(data, ("study", "base", "axis", "axes", "design", "outputs"), "study file")
    opts = _table(data.get("study", {}), "study")
    _unknown(opts, ("name", "chunk", "max_cases", "on_error"), "study")
    name = opts.get("name", "")
    if not isinstance(name, str):
        raise ParameterError("study.name", name, "a string")
    chunk = opts.get("chunk", DEFAULT_CHUNK)
    if isinstance(chunk, bool) or not isinstance(chunk, int) or not 1 <= chunk <= 1_000_000:
        raise ParameterError("study.chunk", chunk, "an integer from 1 to 1000000")
    max_cases = opts.get("max_cases", MAX_CASES)
    if isinstance(max_cases, bool) or not isinstance(max_cases, int) or max_cases < 1:
        raise ParameterError("study.max_cases", max_cases, "an integer >= 1")
    on_error = opts.get("on_error", "raise")
    if on_error not in ("raise", "nan"):
        raise ParameterError("study.on_error", on_error, "'raise' or 'nan'")
    base, base_file = _base(data.get("base", {}), Path(folder), base)

    entries = data.get("axis", [])
    if not isinstance(entries, list):
        raise ParameterError("axis", entries, "an array of tables [[axis]]")
    if isinstance(data.get("axes"), list):  # [[axes]]: the array is spelt [[axis]]
        raise ParameterError(
            "axes", "[[axes]]", "named tables [axes.NAME] (an array of tables is [[axis]])"
        )
    named = _table(data.get("axes", {}), "axes")
    _check_count(
        [(f"axis[{i}]", e) for i, e in enumerate(entries)]
        + [(f"axes.{k}", e) for k, e in named.items()],
        max_cases,
        yes,
    )  # before any axis's values are made
    axes = [_axis(e, f"axis[{i}]", None, Path(folder)) for i, e in enumerate(entries)]
    axes += [_axis(e, f"axes.{k}", k, Path(folder)) for k, e in named.items()]
    design = _design(data["design"]) if "design" in data else None
    if design is not None and design.n > (HARD_MAX_CASES if yes else max_cases):
        raise ParameterError("design.n", design.n, _too_many(design.n, max_cases, yes, "a design"))
    if design is not None and axes:
        raise ParameterError(
            "design", design.kind, "used without [[axis]] tables (one or the other)"
        )
    if design is None and not axes:
        raise ParameterError("study", "no cases", "at least one [[axis]] or a [design]")
    _distinct_keys([a.key for a in axes], "axis")
    names = [a.name for a in axes] if design is None else [v.name for v in design.variables]
    if len(set(names)) != len(names) or any(n in ("case", "mode") for n in names):
        raise ParameterError("axis name", names, "distinct names other than 'case' and 'mode'")

    out = _table(data.get("outputs", {}), "outputs")
    _unknown(out, ("names", "modes"), "outputs")
    outputs = out.get("names", ["frequencies"])
    if not isinstance(outputs, list) or not outputs:
        raise ParameterError("outputs.names", outputs, "a non-empty list")
    for o in outputs:
        if o not in OUTPUTS:
            raise ParameterError("outputs.names", o, "one of " + ", ".join(OUTPUTS))
    if len(set(outputs)) != len(outputs):
        raise ParameterError("outputs.names", outputs, "distinct names")
    modes = out.get("modes", 6)
    if isinstance(modes, bool) or not isinstance(modes, int):
        raise ParameterError("outputs.modes", modes, "an integer")
    per_mode = [o for o in outputs if OUTPUTS[o][0]]
    if "modes" in out and not per_mode:  # accepted, it would take no effect
        raise ParameterError(
            "outputs.modes", modes, "unset unless outputs.names has a per-mode output ("
            + ", ".join(o for o in OUTPUTS if OUTPUTS[o][0]) + ")",
        )  # fmt: skip
    if per_mode:  # the default 6 is no refusal of a study without per-mode outputs
        check_modes(base, modes)
    from .batch import FLAP_OUTPUTS

    swept = [a.key for a in axes] if design is None else [v.key for v in design.variables]
    for key in swept:  # a flapping key takes effect on the flapping outputs only
        if _flapping_key(key) and not any(o in FLAP_OUTPUTS for o in outputs):
            raise ParameterError(
                "axis key", key, "a key some study output depends on (a flapping key: add a "
                "flapping output, " + ", ".join(FLAP_OUTPUTS) + ", to outputs.names)"
            )  # fmt: skip
    # the vortex lattice acts on the flapping outputs only (the study's lifts are Eq. 31's)
    if base.air.model == "uvlm" and any(o not in FLAP_OUTPUTS for o in outputs):
        raise ParameterError(
            "base air.model", "uvlm", "'quasi-steady' or 'none', or only flapping outputs ("
            + ", ".join(FLAP_OUTPUTS) + "): the study's lifts are Eq. 31's"
        )  # fmt: skip
    for key in swept:  # a [uvlm] key acts only when flap's air model is the lattice
        if key.startswith("uvlm.") and base.air.model != "uvlm" and "air.model" not in swept:
            raise ParameterError(
                "axis key", key, "a key some study output depends on (a [uvlm] key: with "
                "base air.model = 'uvlm' and flapping outputs)"
            )  # fmt: skip
    check_study_keys(base, tuple(outputs), tuple(axes), design)
    study = Study(
        base, tuple(axes), design, tuple(outputs), modes, name, chunk, max_cases, on_error, text,
        files=(base_file,) if base_file is not None else (),
    )  # fmt: skip
    if design is None:  # validate each axis value on the base (a random draw is checked per case)
        for a in axes:
            section, key = a.key.split(".")
            for v in a.values:
                try:
                    Config.from_dict({section: {key: v}}, base)
                except ParameterError as exc:
                    if exc.name == a.key:  # relations between keys are checked per case
                        raise ParameterError(f"axis {a.name}: {exc.name}", v, exc.allowed) from None
    return study


def load_study(path: str | os.PathLike, base: Config | None = None, *, yes: bool = False) -> Study:
    """Read a study file (``base.file`` is relative to its folder), bounded before it is
    read (:data:`dragonwing.files.MAX_CONFIG_BYTES`); ``yes`` as :func:`loads_study`."""
    from dataclasses import replace

    text = read_input_text("study file", path, limit=MAX_CONFIG_BYTES, what="TOML study file")
    study = loads_study(text, Path(path).parent, base, yes=yes, source=os.fspath(path))
    return replace(study, files=(os.fspath(path), *study.files))
