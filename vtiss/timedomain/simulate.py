"""``simulate``: a run of the coupled vehicle-track model in time.

:func:`simulate` builds the pieces and hands them to the driver (:mod:`vtiss.timedomain.driver`):
the system (free vehicle + track operator + generated contact rows, from a factory), a solver
(:mod:`vtiss.timedomain.solvers`), a contact law (:mod:`vtiss.timedomain.contact`), the wheel
inputs (the irregularity sampled at the wheels' true positions), the cyclic window and a recorder
for the outputs. Each step: place the wheels, build the contact rows there, let the solver step,
let the law update its contact state (separation, re-contact) and re-solve if it changed, record,
and shift the track window by one cell once the vehicle has advanced one cell.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vtiss.dofs import WHEELSETS
from vtiss.errors import ParameterError
from vtiss.params import Parameters
from vtiss.timedomain.contact import ConstraintContact, make_contact_law
from vtiss.timedomain.driver import Recorder, Window, integrate, one_blas_thread
from vtiss.timedomain.solvers import make_integrator
from vtiss.timedomain.start import moving_start, static_state
from vtiss.timedomain.system import CoupledSystem
from vtiss.timedomain.timestep import check_accuracy, check_stability
from vtiss.wri import check_speed

#: Output DOFs recorded (displacement, velocity and acceleration of each).
RECORDED_DOFS = tuple(f"{b}_{m}" for b in ("car", "bogie1", "bogie2") for m in ("x", "y", "z", "roll", "pitch", "yaw")) + tuple(
    f"{w}_{m}" for w in WHEELSETS for m in ("x", "y", "z", "roll", "yaw")
)


@dataclass
class SimulationResult:
    """Recorded time histories (SI) and run metadata.

    Attributes
    ----------
    time : (n,) s
    position : (n,) m, true position of wheelset 1 along the line
    dof_names : tuple; displacement, velocity, acceleration : (n, n_dof)
    wheel_force_vertical : (n, 4, 2) N, force of each wheel on its rail (+ down), exact (constraint force)
    wheel_force_vertical_dalembert : (n, 4, 2) N, the seed's D'Alembert estimate (eqs 39-40, our reading)
    wheel_force_lateral : (n, 4, 2) N, force of each wheel on its rail (+ right)
    rail_vertical, rail_lateral : (n, 4, 2) m, rail displacement under each wheel
    in_contact : (n, 4, 2) bool
    contact_losses : list of dict (wheel, start_s, duration_s)
    metadata : dict
    contact : dict
        A contact law's own per-wheel records, name -> (n, 4, 2) array (e.g. the nonlinear law's
        normal force, creepages, creep forces, semi-axes, creep coefficients); ``contact_units``:
        name -> (unit, long name).
    """

    time: np.ndarray
    position: np.ndarray
    dof_names: tuple
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    wheel_force_vertical: np.ndarray
    wheel_force_vertical_dalembert: np.ndarray
    wheel_force_lateral: np.ndarray
    rail_vertical: np.ndarray
    rail_lateral: np.ndarray
    in_contact: np.ndarray
    contact_losses: list
    metadata: dict = field(default_factory=dict)
    contact: dict = field(default_factory=dict)
    contact_units: dict = field(default_factory=dict)

    def final_vehicle_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, qd, qdd) of the vehicle at the last record, for ``simulate(initial_vehicle_state=...)``."""
        return self.displacement[-1].copy(), self.velocity[-1].copy(), self.acceleration[-1].copy()

    def signal(self, name: str) -> np.ndarray:
        """A named signal: ``car_z`` (displacement), ``car_vz`` / ``car_az`` (velocity / acceleration
        of a translation; ``car_v_roll`` etc. for rotations), ``ws1_Q_left``, ``ws1_Y_left``,
        ``ws1_Q_left_dalembert``, ``rail_left_w_ws1``, ``rail_left_v_ws1``."""
        body, _, rest = name.partition("_")
        if name in self.dof_names:
            return self.displacement[:, self.dof_names.index(name)]
        for prefix, arr in (("v", self.velocity), ("a", self.acceleration)):
            if rest.startswith(prefix) and f"{body}_{rest[1:].lstrip('_')}" in self.dof_names:
                return arr[:, self.dof_names.index(f"{body}_{rest[1:].lstrip('_')}")]
        if body.startswith("ws") and ("_Q_" in name or "_Y_" in name):
            k = int(body[2:]) - 1
            side = 0 if "_left" in name else 1
            if name.endswith("_dalembert"):
                return self.wheel_force_vertical_dalembert[:, k, side]
            return (self.wheel_force_vertical if "_Q_" in name else self.wheel_force_lateral)[:, k, side]
        if name.startswith("rail_"):
            _, side, comp, ws = name.split("_")
            arr = self.rail_vertical if comp == "w" else self.rail_lateral
            return arr[:, int(ws[2:]) - 1, 0 if side == "left" else 1]
        raise ParameterError(f"unknown signal {name!r}; e.g. car_az, car_ay, ws1_Q_left, ws1_Y_left, rail_left_w_ws1, or a DOF name")


def decay_length(params: Parameters) -> float:
    """Distance over which the rail's static deflection envelope e^(-beta x) drops below 1 %, m."""
    t = params.track
    k = t.fastener_stiffness_vertical / t.fastener_spacing
    beta = (k / (4 * t.rail_youngs_modulus * t.rail_inertia_vertical)) ** 0.25
    return 4.6 / beta


#: ``track_model`` names and the track operators behind them (vtiss.timedomain.track_operator).
TRACK_MODELS = {"exact": "sparse", "reduced": "reduced", "rigid": "rigid"}


def simulate(params: Parameters, speed: float, duration: float, *, dt: float = 1e-4, integrator: str = "hht", irregularity=None,
             n_slabs: int | None = None, margin: float | None = None, elements_per_span: int = 1, slab_mesh=(4, 2), reduction: str = "sparse",
             cutoff_hz: float | None = None, cyclic: bool = True, record_every: int = 1, start_position: float = 0.0, track=None,
             system: CoupledSystem | None = None, progress=None, integrator_options: dict | None = None, convective: bool = True,
             warmup: float = 0.02, wheel_signals=None, track_model: str | None = None, contact_law="constraint",
             contact_judgement: str = "force-sign", contact_options: dict | None = None, allow_coarse_dt: bool = False,
             initial_vehicle_state=None) -> SimulationResult:
    """Run the coupled vehicle-track model in time.

    Parameters
    ----------
    params : Parameters
    speed, duration : float
        m/s (> 0); simulated time, s (> 0).
    dt : float
        Time step, s. A step with fewer than 10 steps per period of the highest frequency the run
        reports (P2 resonance, fastener passing; vtiss.timedomain.timestep) is refused unless
        ``allow_coarse_dt``; explicit methods also refuse a step beyond their stability limit.
    integrator : {"hht", "newmark", "zhai", "generalized-alpha"}
        Default HHT-alpha with alpha = -0.1: the moving contact excites the rail's unresolved
        high modes (3-5 kHz with one element per span), which average acceleration (``newmark``)
        leaves undamped; HHT removes them and leaves the resolved range (< ~1 kHz) unchanged.
        ``generalized-alpha`` takes ``integrator_options={"spectral_radius": rho_inf}``.
    irregularity : SignalSource or None
        Track irregularity along the line (vtiss.irregularity); None = smooth track. Or
        ``wheel_signals``: (R, Rd, Rdd), arrays (n_steps + 1, 16) already at the wheels (m, m/s,
        m/s^2; columns as :func:`vtiss.irregularity.wheel_inputs`).
    n_slabs, margin, elements_per_span, slab_mesh
        The track window (default: vehicle + 2 * margin + one cell; margin the larger of 6 m and
        the 1 % decay length; plate elements per slab (4, 2)); or give ``track`` or ``system``.
    track_model : {"exact", "reduced", "rigid"}, optional
        Track operator: the exact sparse one, the reduced one (modes up to ``cutoff_hz``, default
        550 Hz, with full modal damping plus the static residual flexibility at the rail DOFs), or
        rigid (rails fixed: vtiss.timedomain.rigid_track);
        overrides ``reduction`` ({"sparse", "sparse-numpy", "modal", "reduced"}: exact with compiled
        kernels, exact on the NumPy path, modes up to ``cutoff_hz`` (default 2000 Hz) with diagonal
        modal damping, reduced).
    cyclic, record_every, start_position, progress
        Moving window (if False the window must hold the whole run); keep every n-th step; true
        position of wheelset 1 at t = 0 along the irregularity, m; callable(fraction) or None.
    warmup : float
        Seconds run before t = 0 with the irregularity frozen at its start value, so that the
        run starts from the periodic steady state over the discrete supports (default 0.02 s).
    convective : bool
        Keep the terms of the wheel's vertical motion that come from the contact point moving
        along the deflected rail (V N' W, V^2 N'' W); default True. False reproduces the seed's
        elimination with matrices merely updated per step (see docs/timedomain.md).
    contact_law : {"constraint", "linear-hertz", "nonlinear"} or a law instance
        The contact law (vtiss.timedomain.contact); ``contact_options`` go to its constructor
        (e.g. ``{"stiffness": k_H}`` for linear-hertz; without it k_H is ``contact.contact_stiffness`` or, if
        that is 0, the linearised Hertz spring at the static wheel load, vtiss/contact_spring.py;
        ``{"friction": 0.3, "kinematic": False}`` for nonlinear, see
        :class:`~vtiss.timedomain.contact.nonlinear.NonlinearContact`).
    contact_judgement : {"force-sign", "seed"}
        Re-contact criterion of the constraint law: the gap's sign, or the seed's eq 4.
    allow_coarse_dt : bool
        Run a dt the accuracy guard refuses (for studies of the integrator itself).
    initial_vehicle_state : (q, qd, qdd) or None
        Vehicle displacements, velocities and accelerations (each (n_vehicle,), in the order of
        ``dof_names``) that replace the moving start's, e.g. the last state of an earlier run
        (:meth:`SimulationResult.final_vehicle_state`) to continue a limit cycle at another speed
        (vtiss.stability_nonlinear). The track keeps the moving start's state; the contact law is
        re-evaluated at the new state before the first step.
    """
    n_steps = _check_run(duration, dt, record_every)
    if contact_law == "linear-hertz" and (contact_options or {}).get("stiffness") is None:
        # The linearised Hertz spring at the static wheel load (vtiss/contact_spring.py) by default.
        from vtiss.contact_spring import contact_stiffness

        contact_options = dict(contact_options or {}, stiffness=contact_stiffness(params))
    # The accuracy guard first: it needs only the parameters, so a refused dt costs nothing.
    dt_limit = check_accuracy(params, check_speed(speed), dt, (contact_options or {}).get("stiffness"), allow_coarse_dt)
    margin = max(6.0, decay_length(params)) if margin is None else float(margin)
    if system is None:
        track = track if track is not None else build_track(params, speed, duration, n_slabs, margin, elements_per_span, slab_mesh, cyclic)
        system = CoupledSystem(params, track, speed, _operator(track_model, reduction), cutoff_hz)
    system.convective = bool(convective)
    solver = make_integrator(integrator, **(integrator_options or {}))
    law = _contact_law(system, contact_law, contact_judgement, contact_options)
    check_stability(system, solver, dt, margin)
    with one_blas_thread():  # small products: a second BLAS thread only waits (driver.one_blas_thread)
        R, Rd, Rdd = _wheel_signals(system, irregularity, wheel_signals, start_position, n_steps, dt)
    window = Window(system, margin, cyclic)
    start, rows = moving_start(system, window.start, R[0], law)
    if initial_vehicle_state is not None:
        start = _replace_vehicle_state(start, initial_vehicle_state)
        law.row_set(rows, start, R[0])  # the law's point (contact geometry, kinematic terms) at the new state
    state = solver.init(system, start, dt)
    recorder = Recorder(system, law, n_steps, record_every)
    n_warm = int(round(warmup / dt))
    wall = integrate(system, solver, law, window, recorder, state, rows, R, Rd, Rdd, dt, n_steps, n_warm, progress)
    op, track = system.op, system.track
    metadata = {  # the previous keys, then the engine's
        "integrator": solver.name, "dt_s": dt, "duration_s": n_steps * dt, "speed_m_s": system.speed, "formulation": params.formulation,
        "preset": params.name, "track_reduction": op.kind, "track_modes": int(getattr(op, "n", 0)) if op.kind == "modal" else 0,
        "cutoff_hz": float(getattr(op, "cutoff_hz", 0.0)), "n_slabs": int(track.n_cells), "track_dofs": int(track.n_dof),
        "elements_per_span": int(track.layout.elements_per_span), "cyclic_window": bool(cyclic), "window_shifts": window.shifts,
        "record_every": int(record_every), "wall_time_s": wall, "start_position_m": start_position, "convective": bool(convective),
        "warmup_s": n_warm * dt, "track_model": track_model or ("exact" if op.kind == "sparse" else op.kind), "contact_law": law.name,
        "contact_judgement": getattr(law, "judgement", ""), "dt_limit_s": dt_limit, "allow_coarse_dt": bool(allow_coarse_dt),
        **recorder.statistics,
    }
    if hasattr(law, "flange_contacts"):  # a law that knows the contact geometry reports flange contact
        metadata["flange_contacts"] = law.flange_contacts()
    times = (np.arange(n_steps + 1) * dt)[::record_every]
    return SimulationResult(time=times, position=start_position + system.speed * times, dof_names=tuple(system.vehicle.coordinates.names),
                            contact_losses=recorder.contact_losses(), metadata=metadata, contact=recorder.extra,
                            contact_units=dict(getattr(law, "record_units", {})), **recorder.arrays)


def _replace_vehicle_state(start, vehicle_state):
    """``start`` with its vehicle displacement, velocity and acceleration replaced (checked shapes)."""
    arrays = [np.asarray(a, dtype=float) for a in vehicle_state]
    if len(arrays) != 3 or any(a.shape != start.q.shape or not np.all(np.isfinite(a)) for a in arrays):
        raise ParameterError(f"initial_vehicle_state: need (q, qd, qdd), each finite of shape {start.q.shape}")
    start.q, start.qd, start.qdd = (a.copy() for a in arrays)
    return start


def _check_run(duration, dt, record_every) -> int:
    """Validated number of steps."""
    for name, value, unit in (("duration", duration, "s"), ("dt", dt, "s")):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ParameterError(f"{name} = {value!r} {unit}: must be > 0")
    if dt > duration:
        raise ParameterError(f"dt = {dt} s is longer than duration = {duration} s")
    if int(record_every) != record_every or record_every < 1:
        raise ParameterError(f"record_every = {record_every!r}: a whole number >= 1")
    return int(round(duration / dt))


def _contact_law(system, name, judgement: str, options: dict | None):
    """The contact law; the judgement is an option of the constraint law only."""
    if name != "constraint" and judgement != "force-sign":
        raise ParameterError(f"contact_judgement = {judgement!r} is an option of the constraint law, not of {name!r}")
    return make_contact_law(system, name, **dict(options or {}, **({"judgement": judgement} if name == "constraint" else {})))


def _operator(track_model, reduction: str) -> str:
    if track_model is None:
        return reduction
    if track_model not in TRACK_MODELS:
        raise ParameterError(f"track_model = {track_model!r}: allowed values are {', '.join(TRACK_MODELS)}")
    return TRACK_MODELS[track_model]


def build_track(params: Parameters, speed: float, duration: float, n_slabs, margin: float, elements_per_span: int, slab_mesh, cyclic: bool):
    """The slab-track window a run needs: the vehicle, ``margin`` beyond each outer axle, and one
    cell of travel (cyclic) or the whole run (fixed)."""
    from vtiss.track import build_track as track_of_type

    cell = params.track.fasteners_per_slab * params.track.fastener_spacing
    wheelbase = 2 * (params.vehicle.half_bogie_spacing + params.vehicle.half_wheelbase)
    travel = cell if cyclic else speed * duration
    needed = int(math.ceil((wheelbase + 2 * margin + travel) / cell))
    n_slabs = needed if n_slabs is None else int(n_slabs)
    if n_slabs < needed:
        raise ParameterError(
            f"n_slabs = {n_slabs}: the window ({n_slabs * cell:.2f} m) must hold the vehicle ({wheelbase:.2f} m), "
            f"{margin:.2f} m of track beyond each outer axle (decay length) and {travel:.2f} m of travel: at least {needed} slabs"
        )
    return track_of_type(params.track, n_slabs=n_slabs, elements_per_span=elements_per_span, slab_mesh=slab_mesh)


def _wheel_signals(system, irregularity, wheel_signals, start_position: float, n_steps: int, dt: float):
    """(R, Rd, Rdd), each (n_steps + 1, 16): the irregularity at the wheels' true positions."""
    shape = (n_steps + 1, 4 * len(WHEELSETS))
    if wheel_signals is not None:
        if irregularity is not None:
            raise ParameterError("give irregularity or wheel_signals, not both")
        arrays = tuple(np.asarray(a, dtype=float) for a in wheel_signals)
        for label, arr in zip(("R", "Rd", "Rdd"), arrays):
            if arr.shape != shape or not np.all(np.isfinite(arr)):
                raise ParameterError(f"wheel_signals {label}: need finite values of shape {shape}, got {arr.shape}")
        return arrays
    if irregularity is None:
        zeros = np.zeros(shape)
        return zeros, zeros, zeros
    from vtiss.irregularity import wheel_inputs

    inputs = wheel_inputs(irregularity, system.speed, start_position + system.offsets, np.arange(n_steps + 1) * dt)
    return inputs.displacement, inputs.velocity, inputs.acceleration


# Names kept for callers of the previous module layout (vtiss.cli.static, the benchmark, tests).
def _static_state(system, leading_position, r0):
    return static_state(system, leading_position, r0)


def _moving_start(system, leading_position, r0):
    return moving_start(system, leading_position, r0)


def _wheel_forces(system, state, rows, inputs=None):
    """(Q exact, Y, rail vertical, rail lateral) each (4, 2), by the linear WRI law."""
    return ConstraintContact(system).forces(state, rows)
