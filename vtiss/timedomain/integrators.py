"""Time integrators as solver objects with ``init`` and ``step`` (diffrax style).

``Newmark`` (average acceleration, default), ``HHT`` (Hilber-Hughes-Taylor alpha) and ``Zhai``
(Zhai's explicit two-step method, IJNME 39 (1996) 4199) all step the same
:class:`~vtiss.timedomain.system.CoupledSystem`. The driver (:func:`vtiss.timedomain.simulate`)
owns the contact logic, the moving window and the outputs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vtiss.errors import ParameterError


@dataclass
class State:
    """Integrator state at time ``t``: vehicle (q) and track (s) displacement, velocity, acceleration.

    ``forces`` holds the physical row forces of the step (constraint forces on active constraint
    rows, damper and spring forces on theirs), ``total_force`` the internal + contact force vector
    (HHT needs it), ``previous_acceleration`` the accelerations of step n-1 (Zhai needs them).
    """

    t: float
    q: np.ndarray
    s: np.ndarray
    qd: np.ndarray
    sd: np.ndarray
    qdd: np.ndarray
    sdd: np.ndarray
    forces: np.ndarray
    extra: dict = field(default_factory=dict)


@dataclass(frozen=True)
class StepInputs:
    """Irregularity r, r', r'' (16 each) at the new time and the wheel position of wheelset 1."""

    r: np.ndarray
    rd: np.ndarray
    rdd: np.ndarray
    front: float


class Newmark:
    """Newmark-beta (default: average acceleration, beta = 1/4, gamma = 1/2; unconditionally stable).

    Parameters
    ----------
    beta, gamma : float
    """

    name = "newmark"
    explicit = False

    def __init__(self, beta: float = 0.25, gamma: float = 0.5):
        if not (0 < beta <= 0.5 and 0.5 <= gamma <= 1.0):
            raise ParameterError(f"Newmark beta = {beta}, gamma = {gamma}: need 0 < beta <= 1/2 and 1/2 <= gamma <= 1")
        if 2 * beta < gamma:
            raise ParameterError(f"Newmark beta = {beta}, gamma = {gamma}: 2 beta >= gamma is needed for unconditional stability")
        self.beta, self.gamma, self.alpha = float(beta), float(gamma), 0.0

    def check_step(self, dt: float, omega_max: float) -> None:
        """Unconditionally stable for 2 beta >= gamma >= 1/2: nothing to refuse."""

    def coefficients(self, dt: float) -> tuple[float, float, float]:
        p = 1.0 + self.alpha
        return p, 1.0 / (self.beta * dt * dt), p * self.gamma / (self.beta * dt)

    def init(self, system, state: State, dt: float) -> State:
        system.configure(*self.coefficients(dt))
        return state

    def step(self, system, state: State, dt: float, inputs: StepInputs, contact, rows) -> State:
        """Advance by ``dt`` with the contact rows ``rows`` (at the new time) and the active sets in ``contact``."""
        beta, gamma, alpha = self.beta, self.gamma, self.alpha
        p = 1.0 + alpha
        op = system.op
        a_coef = gamma / (beta * dt)
        u_q = state.q + dt * state.qd + dt * dt * (0.5 - beta) * state.qdd
        u_s = state.s + dt * state.sd + dt * dt * (0.5 - beta) * state.sdd
        v_q = state.qd + dt * (1 - gamma) * state.qdd
        v_s = state.sd + dt * (1 - gamma) * state.sdd
        w_q, w_s = v_q - a_coef * u_q, v_s - a_coef * u_s  # v_new = a_coef u_new + w
        cM = 1.0 / (beta * dt * dt)
        b_q = p * system.Fv + cM * (system.Mv @ u_q) - p * (system.Cv @ w_q)
        if alpha != 0.0:
            # HHT's alpha f_n with the track's internal force f_n = C v_n + K x_n + (contact)_n
            # folded into the one sparse product M a + C b + K c.
            b_q = b_q - alpha * (system.Fv - state.extra["f_q"])
            b_s = op.combine(cM * u_s, alpha * state.sd - p * w_s, alpha * state.s) + alpha * state.extra["track_contact"]
        else:
            b_s = op.combine(cM * u_s, -p * w_s, np.zeros_like(u_s))
        cons, creep, grav, active = system.active_rows(*contact)
        w = system.row_weights
        inv_w = np.concatenate([np.zeros(cons.size), 1.0 / (p * w[creep] * a_coef), 1.0 / (p * w[grav])])
        known_r = rows.known @ inputs.r
        known_rd = rows.known @ inputs.rd
        cM = 1.0 / (beta * dt * dt)
        # Track parts of the rows: at u_s (displacement level) with the convective acceleration
        # terms of the moving contact point (taken at the predicted state), and at w_s.
        tu, _, conv = rows.kinematics(u_s, v_s, np.zeros_like(u_s), system.speed, contact_convective(system))
        w_rows = rows.vehicle[creep] @ w_q + rows.track_values(w_s)[creep] if creep.size else np.zeros(0)
        # Contact constraints at the acceleration level, a_{n+1} = cM (u_{n+1} - u_tilde): the wheels
        # in contact accelerate with the rail surface under them (plus the convective terms of the
        # moving contact point, taken at the predicted state). Imposing the wheel heights directly
        # (displacement level, index 3) makes the trapezoidal rule's contact force chatter at the
        # Nyquist frequency; the heights themselves are re-imposed before every step (slaving).
        target = rows.known[cons] @ inputs.rdd + conv[cons]
        c_cons = (rows.vehicle[cons] @ u_q + tu[cons]) - target / cM
        c = np.concatenate([c_cons, -(w_rows + known_rd[creep]) / a_coef, -known_r[grav]])
        q, s, z = system.solve(b_q, b_s, rows, active, inv_w, c)
        qd, sd = a_coef * q + w_q, a_coef * s + w_s
        qdd, sdd = cM * (q - u_q), cM * (s - u_s)
        forces = np.zeros(system.n_rows)
        forces[active] = z / p
        new = State(state.t + dt, q, s, qd, sd, qdd, sdd, forces)
        if alpha != 0.0:
            new.extra["f_q"], new.extra["track_contact"] = self._internal_force(system, new, rows, active, forces)
        return new

    def _internal_force(self, system, state, rows, active, forces):
        """For HHT at a converged state: the vehicle's internal plus contact force vector, and the
        contact force vector on the track (its internal part C v + K x is formed in the next step)."""
        f_q = system.Cv @ state.qd + system.Kv @ state.q + rows.vehicle[active].T @ forces[active]
        return f_q, rows.basis.transpose(rows.combination[active].T @ forces[active])


class HHT(Newmark):
    """HHT-alpha: alpha in [-1/3, 0], beta = (1 - alpha)^2/4, gamma = 1/2 - alpha (numerical damping of high modes)."""

    name = "hht"

    def __init__(self, alpha: float = -0.1):
        if not -1.0 / 3.0 <= alpha <= 0.0:
            raise ParameterError(f"HHT alpha = {alpha}: allowed range [-1/3, 0]")
        super().__init__(beta=(1 - alpha) ** 2 / 4, gamma=0.5 - alpha)
        self.alpha = float(alpha)

    def init(self, system, state: State, dt: float) -> State:
        state = super().init(system, state, dt)
        if "f_q" not in state.extra:
            raise ParameterError("HHT needs the initial internal force; start from vtiss.timedomain.simulate")
        return state


class Zhai:
    """Zhai's explicit two-step method (psi = phi = 1/2 by default; first step psi = phi = 0).

    Stable for omega_max dt < 2 without damping, less with damping (REFERENCE.md 5.1); a step
    beyond ``stability_margin * 2 / omega_max`` is refused up front.
    """

    name = "zhai"
    explicit = True

    def __init__(self, psi: float = 0.5, phi: float = 0.5, stability_margin: float = 0.9):
        if not (0.5 <= psi <= 0.7 and 0.5 <= phi <= 0.7):
            raise ParameterError(f"Zhai psi = {psi}, phi = {phi}: allowed [0.5, 0.7] (below 1/2 it is unstable for undamped oscillators)")
        self.psi, self.phi, self.margin = float(psi), float(phi), float(stability_margin)

    def check_step(self, dt: float, omega_max: float, damping_rate: float = 0.0) -> None:
        """Refuse dt beyond omega_max dt < 2 (undamped limit) or dt c/m < 1 (the creep dampers act
        explicitly; for a pure damper the velocity update is Adams-Bashforth-2, stable for
        dt c/m < 1; ``damping_rate`` is the largest c/m they see, 1/s)."""
        if damping_rate > 0 and dt * damping_rate > self.margin:
            raise ParameterError(
                f"dt = {dt:g} s is unstable for Zhai's explicit method: the creep dampers give c/m up to "
                f"{damping_rate:.3g} 1/s, so dt c/m = {dt * damping_rate:.2f} exceeds {self.margin:.2f}; "
                f"use dt <= {self.margin / damping_rate:.3g} s or --integrator hht"
            )
        limit = self.margin * 2.0 / omega_max
        if dt > limit:
            raise ParameterError(
                f"dt = {dt:g} s is unstable for Zhai's explicit method: the highest natural frequency is "
                f"{omega_max / (2 * np.pi):.0f} Hz, so omega_max dt = {omega_max * dt:.2f} exceeds {2 * self.margin:.2f}; "
                f"use dt <= {limit:.3g} s, a lower track cutoff, or --integrator newmark"
            )

    def init(self, system, state: State, dt: float) -> State:
        system.configure(0.0, 1.0, 0.0)
        state.extra.setdefault("first", True)
        return state

    def step(self, system, state: State, dt: float, inputs: StepInputs, contact, rows) -> State:
        first = state.extra.get("first", False)
        psi, phi = (0.0, 0.0) if first else (self.psi, self.phi)
        qdd_prev = state.extra.get("qdd_prev", state.qdd)
        sdd_prev = state.extra.get("sdd_prev", state.sdd)
        q = state.q + dt * state.qd + dt * dt * ((0.5 + psi) * state.qdd - psi * qdd_prev)
        s = state.s + dt * state.sd + dt * dt * ((0.5 + psi) * state.sdd - psi * sdd_prev)
        qd = state.qd + dt * ((1 + phi) * state.qdd - phi * qdd_prev)
        sd = state.sd + dt * ((1 + phi) * state.sdd - phi * sdd_prev)
        op = system.op
        cons, creep, grav, _ = system.active_rows(*contact)
        w = system.row_weights
        values_u = rows.values(q, s, inputs.r)
        values_v = rows.vehicle @ qd + rows.track_values(sd) + rows.known @ inputs.rd
        forces = np.zeros(system.n_rows)
        forces[creep] = w[creep] * values_v[creep]
        forces[grav] = w[grav] * values_u[grav]
        springs = np.concatenate([creep, grav])
        b_q = system.Fv - system.Cv @ qd - system.Kv @ q - rows.vehicle[springs].T @ forces[springs]
        b_s = -op.combine(np.zeros_like(s), sd, s) - rows.basis.transpose(rows.combination[springs].T @ forces[springs])
        # Constraint accelerations: the contact wheels accelerate with the rails under them,
        # R a + R_k r'' + (convective terms of the moving contact point) = 0.
        c = -(rows.known[cons] @ inputs.rdd)
        if contact_convective(system):
            c = c - rows.kinematics(s, sd, np.zeros_like(s), system.speed)[2][cons]
        qdd, sdd, z = system.solve(b_q, b_s, rows, cons, np.zeros(cons.size), c)
        forces[cons] = z
        new = State(state.t + dt, q, s, qd, sd, qdd, sdd, forces)
        new.extra.update(qdd_prev=state.qdd, sdd_prev=state.sdd, first=False)
        return new


def contact_convective(system) -> bool:
    return getattr(system, "convective", True)


INTEGRATORS = {"newmark": Newmark, "hht": HHT, "zhai": Zhai}


def make_integrator(name: str, **options):
    try:
        return INTEGRATORS[name](**options)
    except KeyError:
        raise ParameterError(f"integrator = {name!r}: allowed values are {', '.join(INTEGRATORS)}") from None


__all__ = ["HHT", "INTEGRATORS", "Newmark", "State", "StepInputs", "Zhai", "make_integrator"]
