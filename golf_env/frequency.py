"""Virtual shaft-frequency test: butt clamp, tip weight, first bending frequency in cpm.

A frequency analyser clamps the butt over ``clamp_length`` (5 in is common; there is no standard),
hangs a tip weight (196-205 g for drivers) and counts the cycles per minute of the plucked shaft
(``shared/reference/golf-numbers.md`` section 1.5). Here the same Ritz model as the swing is built
with the analyser's clamp and a point-mass tip weight, without gravity, and its lowest bending
frequency in each principal plane is reported.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from golf_env.club.head import HeadSpec
from golf_env.club.shaft import ShaftSpec
from golf_env.club.spec import ClubSpec
from golf_env.constants import INCH
from golf_env.dynamics.model import ClubModel, ModelOptions
from golf_env.errors import ConfigError

__all__ = ["FrequencyResult", "shaft_frequency", "bending_frequencies_hz", "INCH", "CPM_RANGE"]

#: the frequencies (cpm) a golf shaft shows on an analyser, from soft ladies' drivers to stiff wedges,
#: with a wide margin; a result outside them is an error in the club, not a number to print
CPM_RANGE = (100.0, 800.0)


@dataclass(frozen=True)
class FrequencyResult:
    """cpm of the softest and stiffest principal planes (equal unless the shaft has a spine)."""

    cpm: float
    cpm_stiff_plane: float
    clamp_length: float
    tip_mass: float

    @property
    def hz(self) -> float:
        return self.cpm / 60.0


def bending_frequencies_hz(shaft: ShaftSpec, clamp_length: float = 5 * INCH, tip_mass: float = 0.205,
                           n_bend: int = 8) -> np.ndarray:
    """Natural frequencies (Hz, ascending, both planes) of the bending modes of the shaft in a frequency
    analyser: clamped over ``clamp_length`` (m), a point ``tip_mass`` (kg) at the tip, no gravity."""
    test_shaft = replace(shaft, clamp=clamp_length, damping_ratio=0.0)
    # the whole span the analyser bends, from its clamp (which may sit above the club's own) to the tip,
    # against the physical ranges of golf shafts
    test_shaft.validate(f"<frequency test, {clamp_length / INCH:g} in clamp>", "shaft", plausible=True)
    weight = HeadSpec(mass=tip_mass, cg=np.zeros(3), inertia=np.zeros((3, 3)), face_center=np.zeros(3),
                      loft_deg=0.0, lie_deg=45.0)
    model = ClubModel.build(ClubSpec("frequency-test", test_shaft, weight),
                            ModelOptions(n_bend=n_bend, n_torsion=2, n_modes=None, gravity=0.0))
    # bending modes: those with no torsion participation
    Phi = model.Phi
    bend = np.sum(Phi[: 2 * n_bend] ** 2, axis=0) > 1e3 * np.sum(Phi[2 * n_bend:] ** 2, axis=0)
    return model.natural_frequencies_hz[bend]


def shaft_frequency(shaft: ShaftSpec, clamp_length: float = 5 * INCH, tip_mass: float = 0.205,
                    n_bend: int = 8) -> FrequencyResult:
    """Cycles per minute of the shaft in a frequency analyser (butt clamp, point tip weight)."""
    f = bending_frequencies_hz(shaft, clamp_length, tip_mass, n_bend)
    lo, hi = CPM_RANGE
    if not (np.all(np.isfinite(f[:2])) and lo <= 60 * f[0] and 60 * f[1] <= hi):
        raise ConfigError(f"the frequency test gives {60 * f[0]:.4g} / {60 * f[1]:.4g} cpm, outside the {lo:g}-{hi:g} cpm "
                          "of golf shafts: check EI along the shaft", "<frequency test>", "shaft.EI")
    return FrequencyResult(cpm=60 * f[0], cpm_stiff_plane=60 * f[1], clamp_length=clamp_length, tip_mass=tip_mass)
