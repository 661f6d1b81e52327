"""Print the model's errors against the analytic / published beam results of DESIGN section 4.

    python benchmarks/verification_report.py

The same cases are asserted (with their tolerances) in tests/test_beam_verification.py,
tests/test_rotating_base.py and tests/test_frequency.py; this script prints the numbers.
"""

import numpy as np
from scipy.optimize import brentq

from golf_env.club.catalog import list_clubs
from golf_env.dynamics.drive import drive_coefficients
from golf_env.dynamics.verification import beam, build, mode_families, rotating_frequencies, tip_body
from golf_env.frequency import shaft_frequency


def tip(mass=0.0, J=0.0):
    """A tip body with an isotropic inertia J (kg m^2)."""
    return tip_body(mass=mass, inertia=np.eye(3) * J)


def rot_freqs(m, W):
    """Frequencies (rad/s) about a steady spin W (rad/s) about z_C."""
    return rotating_frequencies(m, drive_coefficients(np.zeros(3), np.zeros(3), np.array([0.0, 0.0, W])))


def main():
    print("uniform cantilever, beta_n L (exact 1.8751, 4.6941, 7.8548):")
    b, _ = mode_families(build(beam(), tip()))
    lam = np.sqrt(b[::2][:3])
    print("   model", np.round(lam, 5), " rel. error", np.round(lam / [1.8751, 4.6941, 7.8548] - 1, 6))
    print("tip mass mu and rotary inertia j, lambda_1..3 (model vs frequency-equation table):")
    table = {(1.0, 0.0): [1.2479, 4.0311, 7.1341], (5.0, 0.0): [0.8700, 3.9500, 7.0825],
             (1.0, 0.1): [1.1957, 2.5051, 4.9751]}
    for (mu, j), ref in table.items():
        b, _ = mode_families(build(beam(GJ=1e3), tip(mass=mu, J=max(j, 1e-12)), n_bend=10))
        lam = np.sqrt(b[::2][:3])
        print(f"   mu={mu:g} j={j:g}: {np.round(lam, 4)}  max rel. error {np.max(np.abs(lam / ref - 1)):.2e}")
    roots = [brentq(lambda x: x * np.tan(x) - 1.0, a, c) for a, c in [(0.1, 1.5), (3.2, 4.6), (6.3, 7.8)]]
    _, t = mode_families(build(beam(GJ=2.0, rhoJ=0.5, EI=1e4), tip(mass=1e-9, J=0.5), n_bend=3, n_torsion=6))
    x = t[:3] * np.sqrt(0.5 / 2.0)
    print(f"torsion with tip inertia (x tan x = 1): {np.round(x, 5)} vs {np.round(roots, 5)}, "
          f"max rel. error {np.max(np.abs(x / roots - 1)):.2e}")
    print("rotating cantilever, first flapwise (Hamza-Cherif & Houmat):")
    flap = {2: 4.1373, 4: 5.5850, 6: 7.3603, 8: 9.2568, 10: 11.2023, 50: 51.0805}
    m = build(beam(), tip(), n_torsion=1)
    for W, ref in flap.items():
        w = rot_freqs(m, W)
        got = w[np.argmin(np.abs(w - ref))]
        print(f"   mu={W:3d}: {got:9.4f} vs {ref:9.4f}  rel. error {got / ref - 1:+.2e}")
    chord = {2: 3.6195, 4: 3.888, 6: 4.2393, 10: 4.97}
    print("rotating cantilever, first chordwise (table includes axial Coriolis coupling, not modelled):")
    for W, ref in chord.items():
        got = rot_freqs(m, W)[0]
        print(f"   mu={W:3d}: {got:9.4f} vs {ref:9.4f}  rel. error {got / ref - 1:+.2e}")
    print("virtual frequency test, catalogue (5 in clamp, 205 g):")
    for c in list_clubs():
        print(f"   {c.name}: {shaft_frequency(c.shaft).cpm:.1f} cpm")


if __name__ == "__main__":
    main()
