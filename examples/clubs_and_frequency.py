"""The built-in club catalogue, a custom club from YAML, and the virtual shaft-frequency test.

    python examples/clubs_and_frequency.py
"""

from pathlib import Path

from golf_env.club import load_club
from golf_env.club.catalog import list_clubs
from golf_env.frequency import INCH, shaft_frequency

for club in list_clubs():
    f = shaft_frequency(club.shaft)  # 5 in butt clamp, 205 g tip weight
    print(f"{club.name}: {f.cpm:.1f} cpm, shaft {club.shaft.mass() * 1e3:.0f} g, head {club.head.mass * 1e3:.0f} g")

custom = load_club(Path(__file__).parent / "data" / "driver-spined.yaml")
for clamp in (4, 5, 7):
    f = shaft_frequency(custom.shaft, clamp_length=clamp * INCH)
    print(f"{custom.name}, {clamp} in clamp: {f.cpm:.1f} cpm (stiff plane {f.cpm_stiff_plane:.1f} cpm)")
