"""Fixed-step RK4 integration of a batch of modal club states (numba kernels).

The modal system of ``ClubModel`` is

    q'' = F(d) - (D + G(omega)) q' - (Omega^2 + K(d)) q,

with drive coefficients ``d(t)`` (15 numbers: see ``golf_env.dynamics.model``) sampled at every RK4
stage time: a control interval of ``k`` steps needs ``2k + 1`` drive samples (step starts,
midpoints and ends). ``ClubStepper.advance`` is the one stepping interface: ``simulate`` calls it
once over a whole swing; Gymnasium environments call it once per control step.
"""

from __future__ import annotations

import numpy as np

from golf_env.errors import SimulationError

try:  # numba is a core dependency; the fallback keeps the package importable without it
    import numba

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False

#: Any modal coordinate beyond this (sqrt(kg) m; a metre of tip deflection is ~0.5) is divergence.
DIVERGENCE_LIMIT = 1.0e3


def _assemble(d, damp, K, F, G, Aw, fw, Gw):
    """System at one drive sample: Aw = sum d_k K_k, fw = sum d_k F_k, Gw = diag(damp) + sum w_k G_k."""
    m = fw.shape[0]
    for i in range(m):
        acc = 0.0
        for k in range(12):
            acc += d[k] * F[k, i]
        fw[i] = acc
        for j in range(m):
            Aw[i, j] = 0.0
            Gw[i, j] = 0.0
        Gw[i, i] = damp[i]
    for k in range(12):
        dk = d[k]
        if dk != 0.0:
            for i in range(m):
                for j in range(m):
                    Aw[i, j] += dk * K[k, i, j]
    for k in range(3):
        wk = d[12 + k]
        if wk != 0.0:
            for i in range(m):
                for j in range(m):
                    Gw[i, j] += wk * G[k, i, j]


def _accel(q, v, w2, Aw, fw, Gw, out):
    """out = fw - Omega^2 q - Aw q - Gw v (modal accelerations)."""
    m = q.shape[0]
    for i in range(m):
        acc = fw[i] - w2[i] * q[i]
        for j in range(m):
            acc -= Aw[i, j] * q[j] + Gw[i, j] * v[j]
        out[i] = acc


def _integrate(y0, D, h, w2, damp, K, F, G, Y, Ydd, status):
    """RK4 for each batch member b: y0 (B, 2m), D (B, 2N+1, 15) -> Y (B, N+1, 2m), Ydd (B, N+1, m).

    The system matrices are assembled once per distinct drive sample (step midpoint and end), so a
    step costs two assemblies and four matrix-vector evaluations. ``Ydd`` holds the modal
    accelerations at the step nodes. status[b] = -1 on success, else the step that diverged.
    """
    B = y0.shape[0]
    m = w2.shape[0]
    N = (D.shape[1] - 1) // 2
    for b in numba.prange(B):
        q = np.empty(m)
        v = np.empty(m)
        qt = np.empty(m)
        vt = np.empty(m)
        v2 = np.empty(m)
        v3 = np.empty(m)
        a1 = np.empty(m)
        a2 = np.empty(m)
        a3 = np.empty(m)
        a4 = np.empty(m)
        Aw = np.empty((m, m))
        Gw = np.empty((m, m))
        fw = np.empty(m)
        for i in range(m):
            q[i] = y0[b, i]
            v[i] = y0[b, m + i]
            Y[b, 0, i] = q[i]
            Y[b, 0, m + i] = v[i]
        _assemble(D[b, 0], damp, K, F, G, Aw, fw, Gw)
        _accel(q, v, w2, Aw, fw, Gw, a1)
        for i in range(m):
            Ydd[b, 0, i] = a1[i]
        status[b] = -1
        for n in range(N):
            _assemble(D[b, 2 * n + 1], damp, K, F, G, Aw, fw, Gw)
            for i in range(m):
                v2[i] = v[i] + 0.5 * h * a1[i]
                qt[i] = q[i] + 0.5 * h * v[i]
            _accel(qt, v2, w2, Aw, fw, Gw, a2)
            for i in range(m):
                v3[i] = v[i] + 0.5 * h * a2[i]
                qt[i] = q[i] + 0.5 * h * v2[i]
            _accel(qt, v3, w2, Aw, fw, Gw, a3)
            _assemble(D[b, 2 * n + 2], damp, K, F, G, Aw, fw, Gw)
            for i in range(m):
                vt[i] = v[i] + h * a3[i]
                qt[i] = q[i] + h * v3[i]
            _accel(qt, vt, w2, Aw, fw, Gw, a4)
            bad = False
            for i in range(m):
                q[i] += h / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + vt[i])
                v[i] += h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])
                if not (abs(q[i]) < DIVERGENCE_LIMIT and abs(v[i]) < 1.0e3 * DIVERGENCE_LIMIT):
                    bad = True
                Y[b, n + 1, i] = q[i]
                Y[b, n + 1, m + i] = v[i]
            if bad:
                status[b] = n
                break
            _accel(q, v, w2, Aw, fw, Gw, a1)
            for i in range(m):
                Ydd[b, n + 1, i] = a1[i]


if _HAVE_NUMBA:
    _assemble = numba.njit(cache=True)(_assemble)
    _accel = numba.njit(cache=True)(_accel)
    _integrate_serial = numba.njit(cache=True)(_integrate)
    _integrate_parallel = numba.njit(cache=True, parallel=True)(_integrate)
else:  # pragma: no cover
    class _np_shim:
        prange = range

    numba = _np_shim()  # type: ignore
    _integrate_serial = _integrate_parallel = _integrate


class ClubStepper:
    """Advances a batch of modal club states with fixed-step RK4.

    Parameters
    ----------
    model : ClubModel
        The assembled club model.
    dt : float
        Integration step (s).

    State layout: ``(B, 2 m)`` arrays ``[q, q']`` of modal coordinates.
    """

    def __init__(self, model, dt: float):
        self.model = model
        self.dt = float(dt)
        self._args = (np.ascontiguousarray(model.omega2), np.ascontiguousarray(model.damping),
                      model.K, model.F, model.G)

    @property
    def n_state(self) -> int:
        return 2 * self.model.n_modes

    def initial_state(self, drive0: np.ndarray) -> np.ndarray:
        """Quasi-static state at rest relative to C for drive coefficients (B, 15) or (15,)."""
        d = np.atleast_2d(drive0)
        y = np.zeros((d.shape[0], self.n_state))
        y[:, : self.model.n_modes] = self.model.quasi_static(d)
        return y

    def advance(self, y0: np.ndarray, drive: np.ndarray, t0: float = 0.0, parallel: bool | None = None):
        """Integrate ``k`` steps: y0 (B, 2m), drive (B, 2k+1, 15) or (2k+1, 15) shared by the batch.

        Returns ``(Y, Ydd)``: states (B, k+1, 2m) at the step nodes (Y[:, 0] = y0) and modal
        accelerations (B, k+1, m). Raises SimulationError if any member diverges.
        """
        y0 = np.ascontiguousarray(np.atleast_2d(y0), dtype=float)
        B = y0.shape[0]
        drive = np.asarray(drive, dtype=float)
        if drive.ndim == 2:
            drive = np.broadcast_to(drive, (B,) + drive.shape)
        drive = np.ascontiguousarray(drive)
        k = (drive.shape[1] - 1) // 2
        m = self.model.n_modes
        Y = np.empty((B, k + 1, 2 * m))
        Ydd = np.empty((B, k + 1, m))
        status = np.empty(B, dtype=np.int64)
        if not np.all(np.isfinite(drive)) or not np.all(np.isfinite(y0)):
            raise SimulationError("non-finite grip motion or initial state", t0, float("nan"))
        fn = _integrate_parallel if (parallel if parallel is not None else B > 1) else _integrate_serial
        fn(y0, drive, self.dt, *self._args, Y, Ydd, status)
        if np.any(status >= 0):
            b = int(np.argmax(status >= 0))
            n = int(status[b])
            raise SimulationError(f"integration diverged in batch member {b} (step {self.dt:g} s; "
                                  "reduce dt or n_modes)", t0 + (n + 1) * self.dt,
                                  float(np.linalg.norm(Y[b, n + 1])))
        return Y, Ydd
