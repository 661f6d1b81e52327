"""Virtual shaft-frequency test (butt clamp, tip weight) and the catalogue's flexes."""

import numpy as np
import pytest
from scipy.optimize import brentq

from golf_env.club.catalog import FLEX_CPM_TARGET, get_club, list_clubs
from golf_env.dynamics.verification import beam
from golf_env.frequency import INCH, shaft_frequency


def tip_mass_lambda1(mu):
    f = lambda x: 1 + np.cos(x) * np.cosh(x) + mu * x * (np.cos(x) * np.sinh(x) - np.sin(x) * np.cosh(x))  # noqa
    return brentq(f, 0.3, 1.8)


def test_virtual_frequency_test_matches_tip_mass_frequency_equation():
    """Uniform 45 in shaft, 60 g, EI 52 N m^2, 5 in clamp, 205 g tip weight (reference numbers 1.5)."""
    length, mass, EI, tip = 45 * INCH, 0.060, 52.0, 0.205
    mu_l = mass / length
    free = length - 5 * INCH
    lam = tip_mass_lambda1(tip / (mu_l * free))
    cpm_exact = 60 / (2 * np.pi) * lam**2 * np.sqrt(EI / (mu_l * free**4))
    sh = beam(length=length, EI=EI, mu=mu_l, GJ=20.0, rhoJ=1e-6)
    res = shaft_frequency(sh, clamp_length=5 * INCH, tip_mass=tip)
    assert res.cpm == pytest.approx(cpm_exact, rel=5e-3)
    # the published inversion table gives 250 cpm for this shaft (an estimate, so 2 %)
    assert res.cpm == pytest.approx(250.0, rel=0.02)


def test_longer_clamp_raises_the_frequency():
    """Reference numbers 1.5: at EI = 60 a 4 / 5 / 7 in clamp gives 258 / 268 / 290 cpm."""
    sh = beam(length=45 * INCH, EI=60.0, mu=0.060 / (45 * INCH), GJ=20.0, rhoJ=1e-6)
    cpm = [shaft_frequency(sh, clamp_length=c * INCH).cpm for c in (4, 5, 7)]
    assert np.allclose(cpm, [258, 268, 290], rtol=0.02)


# Published frequencies: L 217, R 245, X 272 cpm (Betzler), ~10 cpm between flexes; S between R and X.
BANDS = {"L": (207, 227), "R": (238, 252), "S": (252, 265), "X": (265, 282)}


@pytest.mark.parametrize("club", list_clubs(), ids=lambda c: c.name)
def test_catalogue_flex_lands_in_published_cpm_band(club):
    lo, hi = BANDS[club.flex]
    cpm = shaft_frequency(club.shaft).cpm
    assert lo <= cpm <= hi
    assert abs(cpm - FLEX_CPM_TARGET[club.flex]) < 4.0  # a good fit is within 4 cpm


def test_catalogue_flexes_are_ordered_and_profiles_realistic():
    cpms = [shaft_frequency(get_club(f"driver-{f}").shaft).cpm for f in "LRSX"]
    assert np.all(np.diff(cpms) > 8)  # ~10 cycles between flexes
    for c in list_clubs():
        sh = c.shaft
        ei_butt, ei_tip = float(sh.EI_y(sh.clamp)), float(sh.EI_y(sh.length))
        assert 2.5 < ei_butt / ei_tip < 5.5  # "3-4 times higher at the butt"
        assert 0.055 < sh.mass() < 0.075  # 55-70 g driver shafts
        # torque rating: twist under 1 ft lbf over a 43 in beam, 2-6 deg for modern graphite
        s = np.linspace(sh.length - 43 * INCH, sh.length, 400)
        twist = np.degrees(1.3558 * np.trapezoid(1.0 / sh.GJ(s), s))
        assert 2.0 < twist < 6.0


def test_spined_shaft_has_two_plane_frequencies():
    from dataclasses import replace

    from golf_env.club import Property

    sh = beam(length=45 * INCH, EI=52.0, mu=0.060 / (45 * INCH), GJ=20.0, rhoJ=1e-6)
    spined = replace(sh, EI_y=Property.constant(52.0 * 1.05), spine_angle_deg=30.0)
    res = shaft_frequency(spined)
    # f ~ sqrt(EI): the planes differ by ~2.5 %, whatever the spine angle
    assert res.cpm_stiff_plane / res.cpm == pytest.approx(np.sqrt(1.05), rel=2e-3)


def test_the_frequency_test_checks_the_whole_span_it_clamps():
    """A club whose EI is absurd only between the analyser's 5 in clamp and the club's own clamp
    (0.18 m, where the swing never bends it) is refused, naming the field, instead of printing a
    number (it printed 0.0 cpm)."""
    from dataclasses import replace

    from golf_env.club.properties import Property
    from golf_env.errors import ConfigError

    sh = get_club("driver-S").shaft
    s = np.linspace(0.0, sh.length, 40)
    ei = np.where((s > 0.13) & (s < 0.175), 1e-4, sh.EI_y(s))
    odd = replace(sh, EI_y=Property.table(np.column_stack([s, ei])), EI_z=Property.table(np.column_stack([s, ei])))
    odd.validate("<club>", plausible=True)  # the club's own span is fine
    with pytest.raises(ConfigError, match=r"shaft\.EI"):
        shaft_frequency(odd)
