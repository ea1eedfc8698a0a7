"""The fused fast path of the nonlinear contact law: its steps in one compiled call, the generic path for the rest.

:class:`NonlinearFusedPath` packs the run like the linear law's :class:`~vtiss.timedomain.fast_step.FusedPath`
(the same vehicle, geometry, operator and recorder arrays) plus the law's rows (eight Hertz normal
springs, four gravitational springs, sixteen creep dampers, no constraints), its contact tables and
its linearisation point, and lets :func:`vtiss.timedomain.fused_nonlinear.run_nonlinear_steps` take
every step while all wheels press on the rails. The law hands over and takes back its state through
public methods (``fused_constants``, ``linearisation_point``, ``begin_fused``, ``adopt``); the loop
stops before a step it does not take (window shift, contact loss, a wheelset beyond the contact
tables, a flange-contact change, Newton not converged, a drifting state) and the driver takes that
step on the generic path, which stays the oracle.

Supported: :class:`~vtiss.timedomain.contact.nonlinear.NonlinearContact` with ``saturation`` "she"
or "linear", ``kinematic=False``, ``iteration`` "once" or "newton", geometry "lateral" or
"centred", and everything the linear fused path needs of the solver, track and recorder. FASTSIM,
the kinematic creepage, a subclass of the law and the other cases of
:func:`vtiss.timedomain.fast_step.make_fused_path` run on the generic path throughout.
"""

from __future__ import annotations

import numpy as np

from vtiss.timedomain.fast_step import FusedPath

#: The law's saturation -> the loop's code (fused_nonlinear.SHE, LINEAR).
_SATURATIONS = {"she": 0, "linear": 1}


def supports(law) -> bool:
    """True for a nonlinear law the compiled loop takes."""
    from vtiss.timedomain.contact.nonlinear import NonlinearContact

    return type(law) is NonlinearContact and law.fusable


class NonlinearFusedPath(FusedPath):
    """Packed arrays of one run with the nonlinear law for ``run_nonlinear_steps``, and its counters.

    Attributes (besides :class:`~vtiss.timedomain.fast_step.FusedPath`'s)
    ----------
    solves : int
        Schur solves over the contact rows in the compiled loop (Newton iterates included).
    """

    takes_shift_step = False  # the window-shift step stays on the generic path (as before)

    def __init__(self, system, solver, law, recorder, R, Rd, Rdd, dt, window, reference):
        from vtiss.timedomain import fused_nonlinear as fn
        from vtiss.timedomain.driver import MAX_NEWTON_ITERATIONS
        from vtiss.timedomain.row_combination import combination_csr

        super().__init__(system, solver, law, recorder, R, Rd, Rdd, dt, window, reference)
        self._fn = fn
        self.stops = {name: 0 for name in fn.STOP_NAMES}
        self.solves = 0
        g = system.groups
        index = lambda sl: np.arange(sl.start, sl.stop, dtype=np.int64)  # noqa: E731
        normal, creep, grav = index(g["constraint"]), index(g["creep"]), index(g["gravitational"])
        springs = np.concatenate([normal, grav])
        active = np.concatenate([creep, springs])  # the order of the law's RowSet
        comb_a, Rv_a, Y, H_a = system.active_blocks(active)
        c = np.ascontiguousarray
        inter = system.interaction
        self.rows = (c(system.combination), c(inter.vehicle_rows[creep]), c(inter.known_rows), creep, normal, grav, springs, active,
                     index(g["output"]), c(comb_a), c(Rv_a), c(Y), c(H_a), c(inter.known_rows[springs]), creep, grav,
                     c(system.row_weights, dtype=float), combination_csr(system.combination), combination_csr(comb_a))
        k = law.fused_constants()
        self._law_constants = (k["grid"], k["values"], bool(k["centred"]),
                               np.array([k["speed"], k["shear_modulus"], k["friction"], k["creep_floor"]]), _SATURATIONS[law.saturation],
                               float(k["tangent_floor"]), bool(k["newton"]), float(k["gap_tolerance"]), float(k["force_tolerance"]),
                               MAX_NEWTON_ITERATIONS if k["newton"] else 1, k["yaw"])
        self._n_normal = normal.size

    def _record_tuple(self, warm: bool):
        """The recorder's arrays, with the law's per-wheel records (allocated at the recorder's first record)."""
        fn, extra = self._fn, self.recorder.extra
        if warm or not all(name in extra for name in fn.POINT_ROWS[: fn.FLANGE_ROW + 1]):
            shape = (1, 4, 2)
            floats = tuple(np.zeros(shape) for _ in fn.FLOAT_RECORDS)
            return self.no_record + (floats, np.zeros(shape, dtype=bool))
        return self.record + (tuple(extra[name] for name in fn.FLOAT_RECORDS), extra["flange_contact"])

    def _point_arrays(self):
        """(point (17, 8), creep weights (16,)) of the law's linearisation point."""
        fn, point = self._fn, self.law.linearisation_point()
        out = np.zeros((len(fn.POINT_ROWS), self._n_normal))
        for r, name in enumerate(fn.POINT_ROWS):
            if name == "contact_gap":
                out[r] = point["gap"]
            elif name == "hertz_constant":
                out[r] = point["hertz"]
            elif name == "lateral_displacement":
                out[r] = np.repeat(point["lateral"], 2)
            else:
                out[r] = point[name]
        return out, np.array(point["creep_weights"], dtype=float)

    def _point_dict(self, point, creep_weights) -> dict:
        """The law's point (NonlinearContact._evaluate_at's keys) from the loop's arrays."""
        fn = self._fn
        out = {name: point[r].copy() for r, name in enumerate(fn.POINT_ROWS)}
        out["gap"], out["hertz"] = out.pop("contact_gap"), out.pop("hertz_constant")
        out["lateral"] = out.pop("lateral_displacement")[::2].copy()
        out["flange_contact"] = out["flange_contact"] > 0.5
        out["creep_weights"], out["creep_offset"] = creep_weights.copy(), np.zeros(creep_weights.size)
        return out

    def run(self, state, rows, first: int, end: int, warm: bool):
        """As :meth:`FusedPath.run`, with the nonlinear law's steps."""
        fn, law = self._fn, self.law
        law.begin_fused()
        packed, geometry = self._pack(state, rows, warm)
        point, creep_weights = self._point_arrays()
        done, code, leading, solves = fn.run_nonlinear_steps(
            self.kind, self.exact, self.reduced, geometry, self.vehicle, self.rows, self.coefficients,
            self.warm_inputs if warm else self.inputs, packed, self._law_constants + (point, creep_weights),
            self._record_tuple(warm), np.array([first, end], dtype=np.int64))
        self.solves += int(solves)
        out = self._finish(state, rows, packed, first, done, fn.STOP_NAMES[int(code)], leading)
        if done > first:
            law.adopt(out[0], self._point_dict(point, creep_weights))
        return out

    def statistics(self) -> dict:
        stats = super().statistics()
        stats["fused_solves"] = self.solves
        return stats
