"""3-1-3 (z-x-z) Euler angles of the file formats: R_WC = Rz(psi) Rx(theta) Rz(phi).

Used only at the file edges; inside, rotations are matrices or scipy Rotations.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def from_euler313(psi, theta, phi) -> np.ndarray:
    """Rotation matrices (n, 3, 3) from 3-1-3 angles (rad)."""
    ang = np.stack(np.broadcast_arrays(psi, theta, phi), axis=-1)
    return Rotation.from_euler("ZXZ", ang).as_matrix()  # intrinsic Z-X-Z == Rz(psi) Rx(theta) Rz(phi)


def to_euler313(R) -> np.ndarray:
    """3-1-3 angles (n, 3) = (psi, theta, phi) of rotation matrices, unwrapped along n."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # gimbal-lock warning at theta = 0, pi; the angles stay valid
        ang = Rotation.from_matrix(R).as_euler("ZXZ")
    return np.unwrap(ang, axis=0) if ang.ndim == 2 else ang
