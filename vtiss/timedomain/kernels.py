"""Compiled per-step dense work of the time domain (numba), with the NumPy path kept beside it.

Three pieces of every step are small dense operations whose cost in NumPy is call overhead:
the Newmark-family predictor and corrector (vehicle and track vectors), the Schur system over the
active contact rows with its vehicle back-substitution, and the slaving of the contact wheels
(three levels at once). Each has a ``numba.njit(cache=True)`` kernel here and the NumPy code it
replaces; :func:`set_compiled` (or the environment variable ``VTISS_NUMBA=0``) selects the NumPy
path, which the tests use as the oracle (tests/timedomain/test_engine_kernels.py). The track's own
kernels (banded solve, [M C K] product, gather) are the track operator's
(vtiss/timedomain/track_operator.py).
"""

from __future__ import annotations

import os

import numpy as np

try:
    from numba import njit
except ImportError:  # pragma: no cover - numba is a dependency; the NumPy path still works without it
    njit = None

_state = {"compiled": njit is not None and os.environ.get("VTISS_NUMBA", "1") != "0"}


def compiled() -> bool:
    """True when the numba kernels are used."""
    return _state["compiled"]


def set_compiled(flag: bool) -> bool:
    """Use the numba kernels (True) or the NumPy path (False); returns the previous setting."""
    previous = _state["compiled"]
    _state["compiled"] = bool(flag) and njit is not None
    return previous


# -- NumPy path --------------------------------------------------------------------------------
def predict_numpy(x, xd, xdd, dt, beta, gamma):
    """Newmark predictor: (u~, v~, w) with u~ = x + dt v + dt^2 (1/2 - beta) a, v~ = v + dt (1 - gamma) a,
    w = v~ - gamma / (beta dt) u~ (so that v_new = gamma / (beta dt) u_new + w)."""
    u = x + dt * xd + dt * dt * (0.5 - beta) * xdd
    v = xd + dt * (1 - gamma) * xdd
    return u, v, v - gamma / (beta * dt) * u


def correct_numpy(x, u, w, a_coef, c_mass):
    """Velocity and acceleration of the new displacement x: a_coef x + w and c_mass (x - u~)."""
    return a_coef * x + w, c_mass * (x - u)


def schur_numpy(H, comb, gram_basis, inverse_weights, vehicle_inverse, b_v, Rv, Y, c_rows):
    """Row multipliers z and vehicle coordinates q of (R_v A_v^-1 R_v^T + G + D) z = R_v A_v^-1 b_v - c',
    q = A_v^-1 b_v - Y z, with the symmetric diagonal scaling that makes the system well conditioned."""
    S = H + comb @ gram_basis @ comb.T
    S.flat[:: H.shape[0] + 1] += inverse_weights
    q0 = vehicle_inverse @ b_v
    rhs = Rv @ q0 - c_rows
    d = 1.0 / np.sqrt(np.abs(np.diag(S)))
    z = d * np.linalg.solve(S * d[:, None] * d[None, :], rhs * d)
    return q0 - Y @ z, z


def slave_numpy(levels, P, Rv, known, track_levels, inputs):
    """Each level x - P (R_v x + t + R_k r) (displacement, rate, acceleration), stacked (3, n)."""
    out = np.empty_like(levels)
    for i in range(3):
        out[i] = levels[i] - P @ (Rv @ levels[i] + track_levels[i] + known @ inputs[i])
    return out


# -- numba path --------------------------------------------------------------------------------
if njit is not None:

    @njit(cache=True)
    def _predict(x, xd, xdd, dt, beta, gamma):
        n = x.size
        u, v, w = np.empty(n), np.empty(n), np.empty(n)
        c2, c1, a_coef = dt * dt * (0.5 - beta), dt * (1 - gamma), gamma / (beta * dt)
        for i in range(n):
            u[i] = x[i] + dt * xd[i] + c2 * xdd[i]
            v[i] = xd[i] + c1 * xdd[i]
            w[i] = v[i] - a_coef * u[i]
        return u, v, w

    @njit(cache=True)
    def _correct(x, u, w, a_coef, c_mass):
        n = x.size
        xd, xdd = np.empty(n), np.empty(n)
        for i in range(n):
            xd[i] = a_coef * x[i] + w[i]
            xdd[i] = c_mass * (x[i] - u[i])
        return xd, xdd

    @njit(cache=True)
    def scaled_solve(S0, inverse_weights, Rv_q0, c_rows):
        """Row multipliers z of (S0 + diag(inverse_weights)) z = R_v A_v^-1 b_v - c' with the symmetric
        diagonal scaling: the part of :func:`_schur` after its constant matrix S0 = H + comb G comb^T
        and R_v A_v^-1 b_v (the fused loops form those themselves; the nonlinear loop keeps them over
        its Newton iterates)."""
        S = S0.copy()
        m = S.shape[0]
        for i in range(m):
            S[i, i] += inverse_weights[i]
        rhs = Rv_q0 - c_rows
        d = 1.0 / np.sqrt(np.abs(np.diag(S)))
        for i in range(m):
            rhs[i] *= d[i]
            for j in range(m):
                S[i, j] *= d[i] * d[j]
        return d * np.linalg.solve(S, rhs)

    @njit(cache=True)
    def _schur(H, comb, gram_basis, inverse_weights, vehicle_inverse, b_v, Rv, Y, c_rows):
        q0 = vehicle_inverse @ b_v
        z = scaled_solve(H + comb @ gram_basis @ comb.T, inverse_weights, Rv @ q0, c_rows)
        return q0 - Y @ z, z

    @njit(cache=True)
    def _slave(levels, P, Rv, known, track_levels, inputs):
        out = np.empty_like(levels)
        for i in range(3):
            out[i] = levels[i] - P @ (Rv @ levels[i] + track_levels[i] + known @ inputs[i])
        return out


def predict(x, xd, xdd, dt, beta, gamma):
    return _predict(x, xd, xdd, dt, beta, gamma) if _state["compiled"] else predict_numpy(x, xd, xdd, dt, beta, gamma)


def correct(x, u, w, a_coef, c_mass):
    return _correct(x, u, w, a_coef, c_mass) if _state["compiled"] else correct_numpy(x, u, w, a_coef, c_mass)


def schur(H, comb, gram_basis, inverse_weights, vehicle_inverse, b_v, Rv, Y, c_rows):
    kernel = _schur if _state["compiled"] else schur_numpy
    return kernel(H, comb, gram_basis, inverse_weights, vehicle_inverse, b_v, Rv, Y, c_rows)


def slave(levels, P, Rv, known, track_levels, inputs):
    return (_slave if _state["compiled"] else slave_numpy)(levels, P, Rv, known, track_levels, inputs)
