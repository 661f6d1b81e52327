"""The reduced model's head treatments on the catalogue drivers' default swing, at impact:
first order in the deflections and exact (``ModelOptions.exact_head``: the head on its exact tip pose and the shaft's exact potential, the
one that agrees with the beam elements on every validation case; ``golf-env validate --inertia exact``).

    python examples/head_models.py
"""

import time

from golf_env.club.catalog import get_club
from golf_env.dynamics.model import HEAD_MODELS, ClubModel, ModelOptions
from golf_env.impact import find_impact
from golf_env.simulate import simulate

KEYS = ("club_speed_mps", "face_angle_deg", "club_path_deg", "loft_change_deg", "droop_deg", "lead_deflection_m")
print(f"{'club':<10}{'head':<14}" + "".join(f"{k.rsplit('_', 1)[0]:>16}" for k in KEYS) + "   ms/swing")
for name in ("driver-L", "driver-R", "driver-S", "driver-X"):
    for label, options in HEAD_MODELS.items():
        model = ClubModel.build(get_club(name), ModelOptions(**options))
        r = find_impact(simulate(model=model, motion="default"))
        t = time.perf_counter()
        for _ in range(5):
            simulate(model=model, motion="default")
        ms = (time.perf_counter() - t) / 5 * 1e3
        cells = [f"{r[k] * 1e3:13.2f} mm" if k.endswith("_m") else f"{r[k]:16.3f}" for k in KEYS]
        print(f"{name:<10}{label:<14}" + "".join(cells) + f"   {ms:8.2f}")
print("impact metrics of each head treatment (m/s, deg, mm)")
