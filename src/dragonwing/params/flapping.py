"""The ``[flapping]`` section: the prescribed wing kinematics of ``dragonwing flap``
(:class:`Flapping`, docs/flight.md)."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from ..errors import ParameterError
from .checks import _real, boolean, bounded, integer, optional, text
from .defaults import KeyDefault, _f, _plain_field_default, _Section

__all__ = ["MAX_FLAP_FREQUENCY", "Flapping"]

#: Largest flapping frequency [Hz].
MAX_FLAP_FREQUENCY = 1e4


def _flap_frequency(name: str, value: Any) -> float:
    value = _real(name, value)
    if not 0.0 < value <= MAX_FLAP_FREQUENCY:
        raise ParameterError(name, value, f"> 0 and <= {MAX_FLAP_FREQUENCY:g} Hz")
    return value


@dataclass(frozen=True)
class Flapping(_Section):
    """Prescribed wing kinematics of ``dragonwing flap`` (angles in degrees).

    Attributes
    ----------
    frequency : float
        Flapping frequency f [Hz], > 0.
    stroke_amplitude, stroke_phase : float
        phi(t) = amplitude sin(2 pi f t + phase) about the stroke plane's normal [deg].
    deviation_amplitude, deviation_phase : float
        Deviation out of the stroke plane, amplitude sin(4 pi f t + phase) [deg].
    pitch_mean, pitch_amplitude, pitch_phase : float
        pitch(t) = mean + amplitude sin(2 pi f t + phase) [deg]: from the direction of
        increasing stroke to the chord's trailing-to-leading-edge direction, toward the
        stroke plane's upper normal (90 = face-on, leading edge up).
    pitch_axis : float
        Pitch axis, a fraction of the local chord from the leading edge [-], in [0, 1]
        (on a trapezoid a straight line at an angle to the span; docs/flight.md).
    stroke_plane_angle : float
        Tilt of the stroke plane about Y, its normal turning forward [deg] (0: horizontal).
    root_offset : float
        Stroke axis to wing root [m].
    rigid : bool
        The same kinematics without elasticity.
    rigid_reference : bool
        With the elastic wing (``rigid = false``) and air, also the rigid wing in the same
        air beside it (``mean_lift_rigid``, ``lift_rigid``, ...); false: the elastic wing
        alone, its numbers unchanged, the rigid ones None (with the vortex lattice this
        halves the run: the rigid wing is a second march). Read only where a rigid wing is
        run beside the elastic one (``air.model`` quasi-steady or uvlm, or the strip
        added mass), refused elsewhere.
    rotating_frame_terms : bool
        Centrifugal softening and spin stiffening on the deflection.
    forward_flight : bool
        A free stream of ``air.inflow_speed`` at ``air.inflow_angle``; false: hovering.
    harmonics : int
        Harmonics of f in the periodic solution.
    file : str or None
        CSV of one measured cycle (t or phase, stroke, deviation, pitch [deg]); replaces
        the sinusoidal angles.
    file_harmonics : int
        Harmonics of the Fourier series fitted to ``file``.
    strips : int
        Blade-element strips (Gauss points along the span).
    tolerance : float
        Relative change of the modal coordinates that ends the coupled iteration.
    preset : str or None
        Kinematics preset (``dragonwing.flight.presets``, ``dragonwing flap --list``): it
        fills the kinematic keys not given. As for a plate preset, a key given explicitly
        is a plain ``float`` and overrides the preset even at its default value; a key not
        given is a :class:`~dragonwing.params.defaults.KeyDefault` (its default or the preset's).
    """

    section = "flapping"
    frequency: float = _f(KeyDefault(40.0), _flap_frequency, "flapping frequency f [Hz]")
    stroke_amplitude: float = _f(
        KeyDefault(60.0), bounded(0.0, 180.0, " deg"), "stroke amplitude [deg]"
    )
    stroke_phase: float = _f(KeyDefault(0.0), bounded(-360.0, 360.0, " deg"), "stroke phase [deg]")
    deviation_amplitude: float = _f(
        KeyDefault(0.0), bounded(0.0, 180.0, " deg"), "deviation amplitude, at 2 f [deg]"
    )
    deviation_phase: float = _f(
        KeyDefault(0.0), bounded(-360.0, 360.0, " deg"), "deviation phase [deg]"
    )
    pitch_mean: float = _f(KeyDefault(90.0), bounded(-180.0, 180.0, " deg"), "mean pitch [deg]")
    pitch_amplitude: float = _f(
        KeyDefault(45.0), bounded(0.0, 180.0, " deg"), "pitch amplitude [deg]"
    )
    pitch_phase: float = _f(KeyDefault(-90.0), bounded(-360.0, 360.0, " deg"), "pitch phase [deg]")
    pitch_axis: float = _f(
        KeyDefault(0.25), bounded(0.0, 1.0), "pitch axis, fraction of the local chord"
    )
    stroke_plane_angle: float = _f(
        KeyDefault(0.0), bounded(-90.0, 90.0, " deg"), "stroke plane tilt about Y [deg]"
    )
    root_offset: float = _f(
        KeyDefault(0.0), bounded(0.0, 100.0, " m"), "stroke axis to wing root [m]"
    )
    rigid: bool = _f(False, boolean, "rigid wing (no elasticity)")
    rigid_reference: bool = _f(
        True, boolean, "also the rigid wing beside the elastic one (false: skip it)"
    )
    rotating_frame_terms: bool = _f(True, boolean, "centrifugal softening and spin stiffening")
    forward_flight: bool = _f(False, boolean, "free stream air.inflow_speed (false: hovering)")
    harmonics: int = _f(16, integer(1, 256), "harmonics of the periodic solution")
    file: str | None = _f(None, optional(text), "CSV of one measured cycle (deg)")
    file_harmonics: int = _f(8, integer(1, 64), "harmonics fitted to the file")
    strips: int = _f(32, integer(2, 512), "blade-element strips along the span")
    tolerance: float = _f(1e-10, bounded(1e-14, 1e-2), "coupled iteration tolerance")
    preset: str | None = _f(None, optional(text), "kinematics preset (dragonwing flap --list)")


for _f_ in fields(Flapping):  # fields() shows plain defaults (studies read types from them)
    if type(_f_.default) is KeyDefault:
        _plain_field_default(Flapping, _f_.name)
del _f_
