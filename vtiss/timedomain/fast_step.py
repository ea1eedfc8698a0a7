"""The fused fast path: many whole steps in one compiled call, the generic path for everything else.

For the common case — the linear constraint contact law with the force-sign judgement
(consistent formulation), a generalized-alpha family solver (HHT, Newmark, generalized-alpha), the
exact track with compiled kernels or the reduced track, the plain recorder — :class:`FusedPath`
packs the system, the solver state and the recorder's arrays once and lets
:func:`vtiss.timedomain.fused_kernels.run_steps` take every step while all wheels are in contact,
writing the recorder's arrays directly. The loop stops before a step it does not take (the window
shift, a tensile constraint force, a wheel off the window, a non-finite or drifting state); the
driver takes that step on the generic path (:func:`vtiss.timedomain.driver.advance`), which stays
the oracle, and comes back here once every wheel is on the rail again.

The nonlinear contact law (Hertz + Kalker/SHE) has a loop of its own on the same packing
(:mod:`vtiss.timedomain.fast_step_nonlinear`, :mod:`vtiss.timedomain.fused_nonlinear`). Anything
else (Zhai, the seed's eq-4 judgement, the linear-hertz law, the nonlinear law with FASTSIM or
kinematic creep, the seed formulation, the modal or NumPy track operators, ``VTISS_NUMBA=0``,
``VTISS_FUSED=0``, a recorder with extra outputs) runs on the generic path throughout.
:func:`set_enabled` switches the fused paths off for tests.
"""

from __future__ import annotations

import os

import numpy as np

_state = {"enabled": os.environ.get("VTISS_FUSED", "1") != "0"}


def enabled() -> bool:
    """True when the driver may use the fused path."""
    return _state["enabled"]


def set_enabled(flag: bool) -> bool:
    """Allow (True) or forbid (False) the fused path; returns the previous setting."""
    previous = _state["enabled"]
    _state["enabled"] = bool(flag)
    return previous


def make_fused_path(system, solver, law, recorder, R, Rd, Rdd, dt: float, window, reference: np.ndarray):
    """A :class:`FusedPath` for this run, or None when the run is not one the fused loop supports."""
    if not _state["enabled"]:
        return None
    from vtiss.timedomain import fast_step_nonlinear, kernels
    from vtiss.timedomain.contact.linear import ConstraintContact
    from vtiss.timedomain.driver import Recorder
    from vtiss.timedomain.solvers.generalized_alpha import GeneralizedAlpha

    # the nonlinear law (Hertz + Kalker/SHE) has its own loop (vtiss.timedomain.fast_step_nonlinear)
    nonlinear = fast_step_nonlinear.supports(law)
    supported = (kernels.compiled() and (nonlinear or (type(law) is ConstraintContact and law.judgement == "force-sign")) and law.consistent
                 and isinstance(solver, GeneralizedAlpha) and type(recorder) is Recorder
                 # the loop always gives the creep rows the moving contact's V R' s (with convective terms)
                 and (system.convective_creep or not system.convective) and system.op.kind in ("sparse", "reduced")
                 and hasattr(system.op, "fused_arrays") and system.op.fused_arrays() is not None
                 and system.active_blocks(system.active_rows(*law.masks())[3]) is not None)
    if not supported:
        return None
    path = fast_step_nonlinear.NonlinearFusedPath if nonlinear else FusedPath
    return path(system, solver, law, recorder, R, Rd, Rdd, dt, window, reference)


class FusedPath:
    """Packed arrays of one run for :func:`~vtiss.timedomain.fused_kernels.run_steps`, and its counters.

    Attributes
    ----------
    fused_steps, generic_steps : int
        Steps taken in the compiled loop and on the generic path (``count_generic``).
    stops : dict
        How often the loop stopped for each reason (``shift``, ``release``, ...).
    """

    def __init__(self, system, solver, law, recorder, R, Rd, Rdd, dt, window, reference):
        from vtiss.timedomain import fused_kernels as fk
        from vtiss.timedomain.contact.dalembert import dalembert_map
        from vtiss.timedomain.row_combination import combination_csr

        self._fk, self.system, self.solver, self.law, self.recorder, self.window = fk, system, solver, law, recorder, window
        self.dt = float(dt)
        self.fused_steps, self.generic_steps, self.stops = 0, 0, {name: 0 for name in fk.STOP_NAMES}
        op = system.op
        self.kind = fk.EXACT if op.kind == "sparse" else fk.REDUCED
        arrays = op.fused_arrays()
        dummy_exact, dummy_reduced = _dummies()
        self.exact, self.reduced = (arrays, dummy_reduced) if self.kind == fk.EXACT else (dummy_exact, arrays)
        cons, creep, springs, active = system.active_rows(*law.masks())
        g = system.groups
        comb_a, Rv_a, Y, H_a = system.active_blocks(active)
        Rv_cons, P, known_cons = system.slave_projector(cons)
        p = 1.0 - solver.alpha_f
        a_coef = solver.gamma / (solver.beta * self.dt)
        w = system.row_weights
        inverse_weights = np.concatenate([np.zeros(cons.size), 1.0 / (p * w[creep] * a_coef), 1.0 / (p * w[springs])])
        index = lambda sl: np.arange(sl.start, sl.stop, dtype=np.int64)  # noqa: E731
        as64 = lambda a: np.ascontiguousarray(a, dtype=np.int64)  # noqa: E731
        c = np.ascontiguousarray
        self.rows = (c(system.combination), c(system.interaction.vehicle_rows), c(system.interaction.known_rows), as64(cons), as64(creep),
                     as64(springs), as64(active), index(g["output"]), c(comb_a), c(Rv_a), c(Y), c(H_a), c(P), c(Rv_cons), c(known_cons),
                     inverse_weights, index(g["creep"]), index(g["gravitational"]), combination_csr(system.combination),
                     combination_csr(comb_a))
        static, linear = dalembert_map(system.params, system.vehicle.coordinates.names)
        self.vehicle = (c(system.Mv), c(system.Cv), c(system.Kv), c(system.Fv, dtype=float), c(system.vehicle_inverse),
                        np.array(reference, dtype=float), static.ravel().copy(), c(linear.reshape(-1, linear.shape[-1])))
        self.coefficients = tuple(float(x) for x in solver.scheme())
        rails = system.track.rails
        self._geometry = (c(system.offsets, dtype=float), float(rails.x_first), float(rails.element_length), system.interaction.dof_table())
        self._polynomials = system.interaction.weight_polynomials()
        self.inputs = (c(R), c(Rd), c(Rdd))
        zeros = np.zeros((1, R.shape[1]))
        self.warm_inputs = (c(R[:1]), zeros, zeros)
        a = recorder.arrays
        self.record = (int(recorder.every), a["displacement"], a["velocity"], a["acceleration"], a["wheel_force_vertical"],
                       a["wheel_force_vertical_dalembert"], a["wheel_force_lateral"], a["rail_vertical"], a["rail_lateral"], a["in_contact"])
        self.no_record = (0,) + self.record[1:]

    #: After the driver shifts the window, the loop takes the step in the shifted window (the step's
    #: arithmetic does not depend on the shift; the generic step cost ~1.3 ms on the reduced track,
    #: 19 per simulated second on the reference case). The nonlinear loop leaves it to the generic path.
    takes_shift_step = True

    def ready(self) -> bool:
        """Every wheel in contact: the state the loop steps."""
        return bool(self.law.in_contact.all())

    def count_generic(self) -> None:
        self.generic_steps += 1

    def run(self, state, rows, first: int, end: int, warm: bool):
        """Steps ``first`` .. ``end - 1`` (or fewer) in the compiled loop from ``state`` with the rows
        ``rows`` of its time; returns (state, rows, first step not taken, stop name, leading position
        of the last step taken, m)."""
        packed, geometry = self._pack(state, rows, warm)
        done, code, leading = self._fk.run_steps(self.kind, self.exact, self.reduced, geometry, self.vehicle, self.rows, self.coefficients,
                                                 self.warm_inputs if warm else self.inputs, packed,
                                                 self.no_record if warm else self.record, np.array([first, end], dtype=np.int64))
        return self._finish(state, rows, packed, first, done, self._fk.STOP_NAMES[int(code)], leading)

    def _pack(self, state, rows, warm: bool):
        """(the loop's state tuple: copies of the motion, the solver's own arrays and the clock;
        the geometry tuple) for a run from ``state`` with the rows ``rows`` of its time."""
        system, window = self.system, self.window
        extras = self.solver.pack(state, system)
        arrays = [np.array(x, dtype=float) for x in (state.q, state.qd, state.qdd, state.s, state.sd, state.sdd, state.forces)]
        leading = float(rows.positions[0] - system.offsets[0])
        geometry = self._geometry + (leading, float(system.speed), self.dt, float(window.origin), float(window.shifts), float(window.cell),
                                     float(window.start), bool(window.cyclic), bool(warm), bool(system.convective), self._polynomials)
        return (*arrays, *extras, np.array([state.t])), geometry

    def _finish(self, state, rows, packed, first: int, done: int, stop: str, leading: float):
        """Count the run and unpack the state it reached: (state, rows, first step not taken, stop name, leading)."""
        from vtiss.timedomain.solvers.base import Motion

        self.fused_steps += int(done) - first
        self.stops[stop] += 1
        if done == first:
            return state, rows, first, stop, leading
        q, qd, qdd, s, sd, sdd, forces = packed[:7]
        state = self.solver.unpack(Motion(float(packed[9][0]), q, s, qd, sd, qdd, sdd, forces), packed[7:9])
        return state, self.system.rows(leading, derivatives=True), int(done), stop, leading

    def statistics(self) -> dict:
        """Counters for the run's metadata."""
        return {"fused_steps": self.fused_steps, "generic_steps": self.generic_steps,
                **{f"fused_stops_{name}": count for name, count in self.stops.items()}}


def _dummies():
    """Operator tuples of the right types for the branch a run does not take."""
    i1, f1, f2 = np.zeros(1, dtype=np.int64), np.zeros(1), np.zeros((1, 1))
    exact = (i1, i1, np.zeros((3, 1)), i1, i1, f1, f1, i1, i1, f2, f2, i1, np.zeros((1, 3)))
    reduced = (0, f1, f2, f2, 1.0, f2, f2, f2, f2, i1, i1, 1, 1.0, 1.0)
    return exact, reduced
