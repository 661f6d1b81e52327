"""Built-in clubs: 45-inch graphite drivers in L, R, S and X flex on one realistic 460 cc head.

Sources (``shared/reference/golf-numbers.md``):

* EI profile shape: butt 3-4x stiffer than the tip (Tutelman), tip 12-25, mid 30-50, butt 60-90 N m^2
  (section 1.1, consistent with the hollow-circle check of section 1.4). Each flex scales one
  profile shape so that the virtual frequency test (5 in butt clamp, 205 g tip weight) lands on the
  published frequencies L = 217, R = 245, X = 272 cpm (Betzler) with S between R and X
  ("10 cycles between flexes").
* GJ: 45 N m^2 at the butt to 12 at the tip (section 1.4 hollow sections), a 3-4 deg torque rating
  (section 1.2).
* Mass 62 g/m at the butt to 48 g/m at the tip (about 63 g of shaft, section 1.3); EA from
  E = 70 GPa on the section areas (section 1.4); rotary inertia rho*I = EI * rho / E with
  rho = 1550 kg/m^3, E = 70 GPa.
* Head: 200 g, 460 cc, loft 10.5 deg, lie 58 deg; CG 40 mm behind the face and 33 mm off the shaft
  axis (section 2 typical modern driver); inertia tensor from the measured Waterloo/PING tensor
  (MDPI Proceedings 2020, 49, 47, Table 1: 2843, 5679, 4085 g cm^2 with products -733, 530.2, 0.5),
  its axes assigned so the largest moment (5679) is about the vertical Z, the front-back axis (the
  paper's x, CG behind the face) is X and the heel-toe axis is Y.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from golf_env.club.head import HeadSpec
from golf_env.club.properties import Property
from golf_env.club.shaft import ShaftSpec
from golf_env.club.spec import ClubSpec, load_club_yaml
from golf_env.errors import ConfigError

LENGTH = 1.143  # 45 in
CLAMP = 0.18  # hands hold ~7 in of the grip
_S = [0.0, 0.15, 0.30, 0.50, 0.70, 0.90, 1.00, LENGTH]
_EI_SHAPE = [1.00, 0.97, 0.86, 0.64, 0.45, 0.31, 0.25, 0.21]  # EI / EI_butt
_GJ = [45.0, 42.0, 36.0, 28.0, 21.0, 16.0, 14.0, 12.0]
_MASS = [0.062, 0.060, 0.058, 0.055, 0.052, 0.050, 0.049, 0.048]
_EA = [2.7e6, 2.65e6, 2.6e6, 2.5e6, 2.4e6, 2.3e6, 2.25e6, 2.2e6]
_RHO_OVER_E = 1550.0 / 70e9

#: butt EI (N m^2) of each flex, set so the virtual frequency test gives the target cpm.
FLEX_EI_BUTT = {"L": 55.3, "R": 70.5, "S": 78.2, "X": 86.9}
FLEX_CPM_TARGET = {"L": 217.0, "R": 245.0, "S": 258.0, "X": 272.0}

G_CM2 = 1e-7  # g cm^2 -> kg m^2
HEAD_460 = HeadSpec(
    mass=0.200,
    cg=np.array([-0.025, -0.030, -0.008]),
    inertia=np.array([[2843.0, 530.2, -733.0], [530.2, 4085.0, 0.5], [-733.0, 0.5, 5679.0]]) * G_CM2,
    face_center=np.array([0.015, -0.035, -0.005]),
    loft_deg=10.5, lie_deg=58.0, face_angle_deg=0.0)


def shaft_for_flex(flex: str, ei_butt: float | None = None) -> ShaftSpec:
    """The catalogue's 45 in graphite driver shaft in a flex (L, R, S, X)."""
    ei_butt = FLEX_EI_BUTT[flex] if ei_butt is None else ei_butt
    ei = [ei_butt * f for f in _EI_SHAPE]
    return ShaftSpec(
        length=LENGTH, clamp=CLAMP, EI_y=Property.table(zip(_S, ei)), EI_z=Property.table(zip(_S, ei)),
        GJ=Property.table(zip(_S, _GJ)), EA=Property.table(zip(_S, _EA)),
        mass_per_length=Property.table(zip(_S, _MASS)),
        rotary_inertia=Property.table(zip(_S, [e * _RHO_OVER_E for e in ei])),
        polar_inertia=Property.table(zip(_S, [2 * e * _RHO_OVER_E for e in ei])),
        damping_ratio=0.01)


def _driver(flex: str) -> ClubSpec:
    return ClubSpec(name=f"driver-{flex}", shaft=shaft_for_flex(flex), head=HEAD_460, flex=flex,
                    description=f"45 in graphite driver, {flex} flex (~{FLEX_CPM_TARGET[flex]:.0f} cpm), "
                                "200 g 460 cc head, 10.5 deg loft")


CATALOG = {f"driver-{f}": f for f in ("L", "R", "S", "X")}
DEFAULT_CLUB = "driver-S"


def get_club(name: str = DEFAULT_CLUB) -> ClubSpec:
    """A catalogue club by name (see ``CATALOG``)."""
    if name not in CATALOG:
        raise ConfigError(f"unknown club '{name}'; catalogue clubs: {', '.join(sorted(CATALOG))}", "catalog", "club")
    return _driver(CATALOG[name])


def list_clubs() -> list[ClubSpec]:
    return [get_club(n) for n in CATALOG]


def load_club(name_or_path) -> ClubSpec:
    """A club by catalogue name, by YAML path, or a ClubSpec passed through."""
    if isinstance(name_or_path, ClubSpec):
        return name_or_path
    key = str(name_or_path)
    if key in CATALOG:
        return get_club(key)
    p = Path(key)
    if p.suffix.lower() in (".yaml", ".yml") or p.exists():
        return load_club_yaml(p)
    raise ConfigError(f"unknown club '{key}': not a catalogue name ({', '.join(sorted(CATALOG))}) "
                      "and not a YAML file", "club")
