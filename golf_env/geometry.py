"""Small rotation and vector helpers shared by every layer (numpy; arrays of shape (..., 3)).

Conventions: right-handed frames, rotation matrices act on column vectors (``R_AB`` maps B
coordinates to A), ``skew(a) @ b == a x b``.
"""

from __future__ import annotations

import numpy as np

#: reflection in the world XZ-plane (a left-handed golfer is the mirror image of a right-handed one)
MIRROR = np.array([1.0, -1.0, 1.0])
UP = np.array([0.0, 0.0, 1.0])


def skew(v) -> np.ndarray:
    """Cross-product matrix: skew(a) @ b == a x b (works on (..., 3))."""
    v = np.asarray(v, dtype=float)
    out = np.zeros(v.shape + (3,))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def cross3(a, b) -> np.ndarray:
    """a x b over the last axis (size 3), with broadcasting; cheaper than np.cross for small arrays."""
    a, b = np.asarray(a), np.asarray(b)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def mirror_matrix(M):
    """A matrix (..., 3, 3) (rotation or inertia) seen in the XZ-plane mirror: S M S, S = diag(MIRROR)."""
    return MIRROR[:, None] * M * MIRROR[None, :]


def rotation_about(axis, angle) -> np.ndarray:
    """Rotation matrix (3, 3) by ``angle`` (rad) about the unit vector ``axis`` (Rodrigues)."""
    K = skew(axis)
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def rx(a) -> np.ndarray:
    """Rotation(s) about x by angle(s) ``a`` (rad): (3, 3) for a scalar, (n, 3, 3) for an array."""
    a = np.asarray(a, dtype=float)
    c, s = np.cos(a), np.sin(a)
    out = np.zeros(a.shape + (3, 3))
    out[..., 0, 0] = 1.0
    out[..., 1, 1], out[..., 1, 2], out[..., 2, 1], out[..., 2, 2] = c, -s, s, c
    return out


def rz(a) -> np.ndarray:
    """Rotation(s) about z by angle(s) ``a`` (rad): (3, 3) for a scalar, (n, 3, 3) for an array."""
    a = np.asarray(a, dtype=float)
    c, s = np.cos(a), np.sin(a)
    out = np.zeros(a.shape + (3, 3))
    out[..., 2, 2] = 1.0
    out[..., 0, 0], out[..., 0, 1], out[..., 1, 0], out[..., 1, 1] = c, -s, s, c
    return out


def face_frame(normal):
    """Toe and up directions (each (..., 3)) of a face with unit normal ``normal`` (..., 3) in W, as the
    impact metrics define them: ``up`` is Z projected onto the face plane, ``toe = n x up``."""
    n = np.asarray(normal, dtype=float)
    up = UP - n[..., 2:3] * n
    up = up / np.linalg.norm(up, axis=-1, keepdims=True)
    return cross3(n, up), up
