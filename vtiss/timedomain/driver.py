"""The time-stepping driver: one step with its contact iterations, the cyclic window, the recorder.

A step (:func:`advance`): the contact law puts the constrained wheels onto the rails (slaving),
the solver steps with the law's rows (a Newton loop re-linearises a nonlinear law), the law
updates its active set (separation, re-contact) and the step is solved again if it changed. The
driver touches only the public :class:`~vtiss.timedomain.solvers.base.Motion` of a solver's state.
"""

from __future__ import annotations

import functools
import math
import time as _time

import numpy as np
from threadpoolctl import ThreadpoolController

from vtiss.dofs import WHEELSETS
from vtiss.errors import SimulationError
from vtiss.timedomain.contact import CHANGED, FINAL, SETTLED
from vtiss.timedomain.fast_step import make_fused_path
from vtiss.timedomain.solvers.base import StepInputs

#: Contact iterations per step before the run is stopped.
MAX_CONTACT_ITERATIONS = 12
#: Newton iterations per contact iteration for a nonlinear contact law.
MAX_NEWTON_ITERATIONS = 20


def advance(system, solver, law, state, rows_prev, rows, dt: float, inputs: StepInputs, previous_inputs):
    """One step from ``state`` with the rows ``rows`` of the new time; returns the new state.

    With ``system.convective`` the wheels' history is theirs at time n (``rows_prev``, with the V
    terms); the seed's elimination instead re-reads the old rail state under the new position.
    ``previous_inputs``: (r, r', r'') at time n.
    """
    slave_rows = rows_prev if system.convective else rows
    law.begin_step()
    for _attempt in range(MAX_CONTACT_ITERATIONS):
        new = _solve(system, solver, law, law.slave(state, slave_rows, *previous_inputs), rows, dt, inputs)
        status = law.update(new, rows, inputs)
        if status == SETTLED:
            return new
        if status == FINAL:
            return _solve(system, solver, law, law.slave(state, slave_rows, *previous_inputs), rows, dt, inputs)
        assert status == CHANGED
    raise SimulationError(f"t = {state.t + dt:.6f} s: the contact state did not settle in {MAX_CONTACT_ITERATIONS} iterations")


def _solve(system, solver, law, state, rows, dt, inputs):
    """The solver's step; for a nonlinear law, Newton on the law's tangent and residual."""
    if not law.nonlinear:
        return solver.step(system, state, dt, inputs, law.row_set(rows))
    guess = None
    for _ in range(MAX_NEWTON_ITERATIONS):
        new = solver.step(system, state, dt, inputs, law.row_set(rows, guess, inputs.r))
        if guess is not None and law.converged(new, guess, rows, inputs.r):
            return new
        guess = new
    raise SimulationError(f"t = {state.t + dt:.6f} s: the contact law's Newton iterations did not converge in {MAX_NEWTON_ITERATIONS}")


class Window:
    """The cyclic track window: where wheelset 1 is, and when the window moves one cell on.

    Parameters
    ----------
    system : CoupledSystem
    margin : float
        Track before wheelset 4 at the start, m.
    cyclic : bool
    """

    def __init__(self, system, margin: float, cyclic: bool):
        self.system, self.cyclic = system, bool(cyclic)
        self.cell = system.track.cell_length
        self.start = system.track.rails.x_first + margin + system.wheelbase
        self.origin = self.start  # position at t = 0 (after the warm-up), set by the driver
        self.shifts = 0

    def position(self, t: float) -> float:
        return self.origin + self.system.speed * t - self.shifts * self.cell

    def shift_due(self, position: float) -> bool:
        return self.cyclic and position > self.start + self.cell


class Recorder:
    """Outputs every ``record_every`` steps, and the contact losses."""

    def __init__(self, system, law, n_steps: int, record_every: int):
        self.system, self.law, self.every = system, law, int(record_every)
        n = n_steps // self.every + 1
        n_v = len(system.vehicle.coordinates.names)
        self.arrays = {k: np.zeros((n,) + shape) for k, shape in (
            ("displacement", (n_v,)), ("velocity", (n_v,)), ("acceleration", (n_v,)), ("wheel_force_vertical", (4, 2)),
            ("wheel_force_vertical_dalembert", (4, 2)), ("wheel_force_lateral", (4, 2)), ("rail_vertical", (4, 2)), ("rail_lateral", (4, 2)))}
        self.arrays["in_contact"] = np.ones((n, 4, 2), dtype=bool)
        self.losses, self._open = [], {}
        # a law's own per-wheel quantities (optional ``extra_records``), allocated at the first record
        self.extra, self._extra, self._n = {}, getattr(law, "extra_records", None), n
        #: Step counters of the run (fused loop / generic path), set by :func:`integrate`.
        self.statistics = {}

    def record(self, step: int, state, rows) -> None:
        if step % self.every:
            return
        j, a = step // self.every, self.arrays
        Q, Y, rv, rl = self.law.forces(state, rows)
        a["displacement"][j], a["velocity"][j], a["acceleration"][j] = state.q, state.qd, state.qdd
        a["wheel_force_vertical"][j], a["wheel_force_lateral"][j], a["rail_vertical"][j], a["rail_lateral"][j] = Q, Y, rv, rl
        a["wheel_force_vertical_dalembert"][j] = self.law.dalembert(state.qdd)
        a["in_contact"][j] = self.law.in_contact
        if self._extra is not None:
            for name, values in self._extra(state, rows).items():
                if name not in self.extra:
                    self.extra[name] = np.zeros((self._n,) + np.shape(values), dtype=np.asarray(values).dtype)
                self.extra[name][j] = values

    def contacts(self, t: float) -> None:
        """Open and close contact losses at time ``t``."""
        wheels = self.law.in_contact
        for k in range(len(WHEELSETS)):
            for side in range(2):
                key = (k, side)
                if not wheels[k, side] and key not in self._open:
                    self._open[key] = t
                elif wheels[k, side] and key in self._open:
                    start = self._open.pop(key)
                    self.losses.append({"wheel": f"ws{k + 1}_{('left', 'right')[side]}", "start_s": start, "duration_s": t - start})

    def contact_losses(self) -> list:
        still_open = [{"wheel": f"ws{k + 1}_{('left', 'right')[side]}", "start_s": start, "duration_s": None}
                      for (k, side), start in self._open.items()]
        return self.losses + still_open


def integrate(system, solver, law, window: Window, recorder: Recorder, state, rows, R, Rd, Rdd, dt: float, n_steps: int,
              n_warm: int, progress=None):
    """Warm-up on the frozen initial irregularity, then ``n_steps`` steps; returns the wall time, s.

    The steps run with one BLAS thread (threadpoolctl): a step is serial, its BLAS calls (numba's
    ``np.dot`` of the Schur solve, the small dense products) are too small to gain from threads,
    and OpenBLAS's idle threads spin on the core the loop needs (measured on 2 cores, reduced
    track: 1.38 against 0.97 s per simulated second; docs/performance.md).
    """
    with one_blas_thread():
        return _integrate(system, solver, law, window, recorder, state, rows, R, Rd, Rdd, dt, n_steps, n_warm, progress)


@functools.cache
def _blas_controller() -> ThreadpoolController:
    return ThreadpoolController()


def one_blas_thread():
    """Context manager limiting BLAS to one thread (threadpoolctl), for the step loop and for the
    wheel inputs of :func:`vtiss.timedomain.simulate` (whose small dgemm calls took 0.82 s instead of
    0.05 s per simulated second with OpenBLAS's two threads on the loaded 2-core machine, reduced
    reference case; docs/performance.md). The controller is made once per process, at the first
    call: ``threadpool_limits`` scans the loaded libraries on every call (12 ms)."""
    return _blas_controller().limit(limits=1, user_api="blas")


def _integrate(system, solver, law, window: Window, recorder: Recorder, state, rows, R, Rd, Rdd, dt: float, n_steps: int,
               n_warm: int, progress=None):
    """The body of :func:`integrate`.

    The quasi-static moving start is not quite the periodic steady state over discrete supports
    (the track's inertia lags the deflection basin by ~1-2 % of the wheel load at 350 km/h); a few
    fastener periods with the irregularity frozen at its start value let that settle first.
    Steps run in the fused compiled loop where it applies (:mod:`vtiss.timedomain.fast_step`; its
    counters go to ``recorder.statistics``), the others one by one here.
    """
    started = _time.perf_counter()
    reference = state.q.copy()
    names = system.vehicle.coordinates.names
    fused = make_fused_path(system, solver, law, recorder, R, Rd, Rdd, dt, window, reference)
    still = (R[0], np.zeros_like(R[0]), np.zeros_like(R[0]))
    position, n = window.start, 0
    while n < n_warm:
        if fused is not None and fused.ready():
            state, rows, n, stop, position = fused.run(state, rows, n, n_warm, warm=True)
            if stop == "done":
                continue
        position = window.start + system.speed * dt * (n + 1)
        new_rows = system.rows(position, derivatives=True)
        state = advance(system, solver, law, state, rows, new_rows, dt, StepInputs(R[0], still[1], still[2], position), still)
        _check_finite(state, (n + 1 - n_warm) * dt, names, reference)
        rows, n = new_rows, n + 1
        _count(fused)
    state.t = 0.0
    window.origin = position
    recorder.record(0, state, rows)
    n = 0
    while n < n_steps:
        if fused is not None and fused.ready():
            # With a progress callback, back to Python every 200 steps to report.
            end = n_steps if progress is None else min(n_steps, (n // 200 + 1) * 200)
            state, rows, n_done, stop, _ = fused.run(state, rows, n, end, warm=False)
            if progress is not None and n_done > n:
                progress(n_done / n_steps)
            n = n_done
            if stop == "done":
                continue
        t_new = (n + 1) * dt
        position = window.position(t_new)
        if window.shift_due(position):
            state = solver.shift(state, system.op)
            window.shifts += 1
            position -= window.cell
            rows = system.rows(position - system.speed * dt, derivatives=True)
            if fused is not None and fused.takes_shift_step and fused.ready():
                continue  # the compiled loop takes the step in the shifted window
        new_rows = system.rows(position, derivatives=True)
        inputs = StepInputs(R[n + 1], Rd[n + 1], Rdd[n + 1], position)
        state = advance(system, solver, law, state, rows, new_rows, dt, inputs, (R[n], Rd[n], Rdd[n]))
        _check_finite(state, t_new, names, reference)
        rows = new_rows
        recorder.contacts(t_new)
        recorder.record(n + 1, state, rows)
        _count(fused)
        if progress is not None and (n % 200 == 0 or n == n_steps - 1):
            progress((n + 1) / n_steps)
        n += 1
    recorder.statistics = fused.statistics() if fused is not None else {"fused_steps": 0, "generic_steps": n_warm + n_steps}
    return _time.perf_counter() - started


def _count(fused) -> None:
    if fused is not None:
        fused.count_generic()


def _check_finite(state, t: float, names, reference) -> None:
    # Fast path: one reduction each; a NaN fails both comparisons and falls through to the report.
    if float(np.abs(state.q - reference).max()) <= 1.0 and math.isfinite(float(state.qd @ state.qd + state.qdd @ state.qdd + state.s @ state.s)):
        return
    for label, arr in (("displacement", state.q), ("velocity", state.qd), ("acceleration", state.qdd)):
        bad = ~np.isfinite(arr)
        if np.any(bad):
            raise SimulationError(f"the run diverged at t = {t:.6f} s: {label} of {names[int(np.argmax(bad))]} is {arr[bad][0]}")
    drift = np.abs(state.q - reference)
    if drift.max() > 1.0:
        i = int(np.argmax(drift))
        raise SimulationError(f"the run diverged at t = {t:.6f} s: {names[i]} moved {drift[i]:.3g} (m or rad) from its static position")
    if not np.all(np.isfinite(state.s)):
        raise SimulationError(f"the run diverged at t = {t:.6f} s: the track state is not finite")
