"""Compiled whole steps (numba) of the nonlinear contact law: Hertz normal springs, Kalker/SHE creep dampers.

The loop is the generic path's arithmetic (:func:`vtiss.timedomain.driver.advance` with
:class:`~vtiss.timedomain.contact.nonlinear.NonlinearContact`, a
:class:`~vtiss.timedomain.solvers.generalized_alpha.GeneralizedAlpha` solver and the exact or the
reduced track), operation by operation. Everything on the track's side of a step is the linear
law's loop's, through the step helpers of :mod:`vtiss.timedomain.fused_kernels` that both loops call
(contact rows by Horner's rule, the operator's blocks over the rows' rail DOFs, the right-hand
sides and predictors, the track solve, the stored contact force, the carried values, the recorder);
the corrector and the Schur solve's arithmetic are the generic path's (:mod:`vtiss.timedomain.kernels`).
On the exact track the loop forms M a + C a + K a in the generic path's CSR order (see
:func:`~vtiss.timedomain.fused_kernels.step_right_hand_sides`). Per step, with every wheel in
contact (no constraint rows, no slaving):

* the rows: eight normal springs with the tangent k_t = 1.5 K_H g^(1/2) and the residual offset
  Q(g) / k_t - g of the linearisation point, the four gravitational springs k_g, sixteen creep
  dampers with the saturated secant eps f / V (:meth:`NonlinearContact.row_set`);
* one Schur solve over those 28 rows gives the row forces z; the gaps, lateral displacements and
  slip velocities of the new state are read from them (force / weight - offset), as the law reads
  them from ``state.forces``; with ``iteration="newton"`` the law is re-evaluated there and the
  Schur solve repeated until the gaps change by less than ``gap_tolerance`` and the creep forces by
  less than ``force_tolerance`` (the driver's Newton loop; the right-hand sides, the row
  compliance block and the predictor do not change between iterates, so an iterate costs one
  28 x 28 solve, and the track solve is done once, with the converged forces);
* the law at the new state (:func:`evaluate`: the contact tables interpolated linearly in y,
  Hertz, Kalker's linear coefficients, Shen-Hedrick-Elkins) is the next step's linearisation point
  and the recorded per-wheel quantities.

The loop stops *before* a step it does not take, with a code (:data:`STOP_NAMES`): the window
shift; a gap not positive at the new state (the active set changes: contact loss); a wheelset
beyond the contact tables or at a conformal point (the generic path raises); a flange-contact flag
that changes (the law logs the interval); Newton not converged in the driver's iteration limit (the
generic path raises); a non-finite or drifting state; a wheel off the rail window.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from vtiss.timedomain.fused_kernels import (REDUCED, _record, _unique_values, carried_values, contact_rows, diverged, moved_blocks,
                                            predicted_rows, rail_rows, row_blocks, step_position, step_right_hand_sides,
                                            store_contact_force, track_solve)
from vtiss.timedomain.kernels import _correct, scaled_solve
from vtiss.timedomain.row_combination import combination_gram, combination_vector
from vtiss.timedomain.track_kernels import rows_dot, rows_gram

#: Stop codes of :func:`run_nonlinear_steps` (the first five as in fused_kernels).
DONE, SHIFT, RELEASE, DIVERGED, OFF_RAIL, OFF_TABLE, FLANGE, NEWTON = 0, 1, 2, 3, 4, 5, 6, 7
STOP_NAMES = ("done", "shift", "release", "diverged", "off_rail", "off_table", "flange", "newton")
#: Saturation codes (the law's ``saturation``; FASTSIM stays on the generic path).
SHE, LINEAR = 0, 1
#: Rows of a point (:func:`evaluate`), each per wheel (8,): the law's records in this order, then K_H.
POINT_ROWS = ("contact_gap", "normal_force", "creepage_longitudinal", "creepage_lateral", "creepage_spin", "creep_force_longitudinal",
              "creep_force_lateral", "semi_axis_rolling", "semi_axis_lateral", "creep_coefficient_longitudinal",
              "creep_coefficient_lateral", "saturation", "lateral_displacement", "contact_angle", "rolling_radius", "flange_contact",
              "hertz_constant")
GAP, NORMAL, FLANGE_ROW, HERTZ = 0, 1, 15, 16
#: Float records written by the loop (all rows but the flag and K_H); the flag goes to a bool array.
FLOAT_RECORDS = POINT_ROWS[:FLANGE_ROW]


@njit(cache=True)
def evaluate(gap, lateral, slip, yaw_rate, grid, values, centred, constants, saturation, point, weights):
    """The law at one state (NonlinearContact._evaluate_at without kinematic creepage).

    Parameters
    ----------
    gap : (8,) m; lateral : (4,) m; slip : (16,) m/s (the creep rows' slip velocities); yaw_rate : (4,) rad/s.
    grid, values : the contact tables' y (n,) and columns (n, 2, n_columns); centred : the table at y = 0 only.
    constants : (V m/s, G Pa, mu, creep floor N).
    point : (len(POINT_ROWS), 8) out; weights : (16,) out, the creep dampers' secant eps f / V, N s/m.

    Returns
    -------
    False when a wheelset lies beyond the tables or at a conformal point (NaN columns).
    """
    V, G, mu, floor = constants[0], constants[1], constants[2], constants[3]
    n_y = grid.size
    for k in range(lateral.size):
        y = lateral[k]
        if centred:
            i, t = 1, 0.0
        else:
            if not abs(y) <= grid[n_y - 1]:
                return False
            position = (y - grid[0]) / (grid[1] - grid[0])
            i = min(int(position), n_y - 2)
            t = position - i
        for side in range(2):
            wheel = 2 * k + side
            c = np.empty(values.shape[2])
            for j in range(c.size):
                c[j] = (1.0 - t) * values[i, side, j] + t * values[i + 1, side, j]
                if math.isnan(c[j]):
                    return False
            hertz = c[0]
            pressed = max(gap[wheel], 0.0)
            Q = hertz * pressed**1.5
            scale = np.cbrt(Q)
            a, b = c[1] * scale, c[2] * scale
            f11, f22 = G * a * b * c[3], G * a * b * c[4]
            angle, radius = c[6], c[7]
            xi_x, xi_y = (slip[4 * k + side] + 0.0) / V, (slip[4 * k + 2 + side] + 0.0) / V
            fx, fy = -f11 * xi_x, -f22 * xi_y
            eps = 1.0
            if Q <= 0.0:
                eps = 0.0
            elif saturation == SHE:
                # Shen-Hedrick-Elkins on the resultant, x = |F| / (mu Q) (the law's inline formula)
                limit = mu * Q
                x = math.hypot(fx, fy) / limit if limit > 0.0 else 0.0
                eps = 1.0 - x / 3.0 + x * x / 27.0 if x <= 3.0 else 1.0 / max(x, 3.0)
            sign = 1.0 if side == 0 else -1.0
            linear = math.hypot(fx, fy)
            point[0, wheel], point[1, wheel] = gap[wheel], Q
            point[2, wheel], point[3, wheel] = xi_x, xi_y
            point[4, wheel] = yaw_rate[k] * math.cos(angle) / V + sign * math.sin(angle) / radius
            point[5, wheel], point[6, wheel] = eps * fx, eps * fy
            point[7, wheel], point[8, wheel], point[9, wheel], point[10, wheel] = a, b, f11, f22
            point[11, wheel] = math.hypot(eps * fx, eps * fy) / linear if linear > 0.0 else eps
            point[12, wheel], point[13, wheel], point[14, wheel] = y, angle, radius
            point[15, wheel] = 1.0 if c[8] > 0.5 else 0.0
            point[16, wheel] = hertz
            weights[4 * k + side] = max(eps * f11, floor) / V
            weights[4 * k + 2 + side] = max(eps * f22, floor) / V
    return True


@njit(cache=True)
def _linearise(point, creep_weights, base_weights, normal, springs, creep, tangent_floor, p, a_coef, inv_w, weights, offset):
    """Row weights, inverse weights D and spring offsets of the rows at ``point`` (NonlinearContact.row_set)."""
    weights[:] = base_weights
    offset[:] = 0.0
    for i in range(normal.size):
        gap, hertz = point[GAP, i], point[HERTZ, i]
        pressed = max(gap, 0.0)
        # tangent 1.5 K_H g^(1/2) with the law's floor; Q(g_k) - k_t g_k stays exact at g_k
        tangent = max(1.5 * hertz * np.sqrt(pressed), tangent_floor)
        weights[normal[i]] = tangent
        offset[i] = hertz * pressed**1.5 / tangent - gap
    for i in range(creep.size):
        weights[creep[i]] = creep_weights[i]
    n_d = creep.size
    for i in range(n_d):
        inv_w[i] = 1.0 / (p * weights[creep[i]] * a_coef)
    for i in range(springs.size):
        inv_w[n_d + i] = 1.0 / (p * weights[springs[i]])


@njit(cache=True)
def _read_rows(z, p, weights, offset, normal, grav, creep, n_d, gap, lateral, slip, forces):
    """Row forces z / p (``forces`` over active rows: creep, normal, gravitational) and the values
    the law reads from them: gap and lateral displacement (force / weight - offset), slip velocity."""
    for i in range(z.size):
        forces[i] = z[i] / p
    n_n = normal.size
    for i in range(n_n):
        gap[i] = forces[n_d + i] / weights[normal[i]] - offset[i]
    for i in range(grav.size):
        lateral[i] = forces[n_d + n_n + i] / weights[grav[i]] - 0.0
    for i in range(n_d):
        w = weights[creep[i]]
        slip[i] = (forces[i] / w if w > 0 else 0.0) - 0.0


@njit(cache=True)
def run_nonlinear_steps(kind, exact, reduced, geometry, vehicle, rows_n, coefficients, inputs, state, law, record, control):
    """Steps ``control[0]`` up to ``control[1]`` (exclusive) with every wheel in contact.

    Parameters (tuples; :class:`vtiss.timedomain.fast_step_nonlinear.NonlinearFusedPath` packs them)
    ----------
    kind, exact, reduced, geometry, vehicle, coefficients, inputs : as :func:`vtiss.timedomain.fused_kernels.run_steps`.
    rows_n : (comb, Rv_creep, known, creep, normal, grav, springs, active, output, comb_a, Rv_a, Y, H_a,
        known_springs, creep_group, gravitational_group, base_weights, comb and comb_a as CSR
        (:func:`vtiss.timedomain.row_combination.combination_csr`))
    state : (q, qd, qdd, s, sd, sdd, forces, vehicle_force, track_contact, t), updated in place.
    law : (grid, values, centred, constants (V, G, mu, creep floor), saturation, tangent floor, newton,
        gap_tolerance, force_tolerance, max_iterations, yaw (4,), point (17, 8), creep weights (16,)),
        the point and weights updated in place to the last committed state's.
    record : (every, displacement, velocity, acceleration, Q, Q_dalembert, Y, rail_vertical, rail_lateral,
        in_contact, float records (UniTuple of FLOAT_RECORDS arrays (n, 4, 2)), flange (n, 4, 2) bool).

    Returns
    -------
    (first step not taken, stop code, leading position of the last step taken, solves taken)
    """
    offsets, x_first, length, dof_table, leading, speed, dt = (geometry[0], geometry[1], geometry[2], geometry[3], geometry[4],
                                                               geometry[5], geometry[6])
    warm, convective, poly = geometry[12], geometry[13], geometry[14]
    Cv, Kv, Av_inv, reference, dal_static, dal_linear = vehicle[1], vehicle[2], vehicle[4], vehicle[5], vehicle[6], vehicle[7]
    comb, Rv_creep, known, creep, normal, grav, springs, active = (rows_n[0], rows_n[1], rows_n[2], rows_n[3], rows_n[4], rows_n[5],
                                                                   rows_n[6], rows_n[7])
    output, comb_a, Rv_a, Y, H_a, known_springs = rows_n[8], rows_n[9], rows_n[10], rows_n[11], rows_n[12], rows_n[13]
    creep_group, grav_group, base_weights, comb_csr, comb_a_csr = rows_n[14], rows_n[15], rows_n[16], rows_n[17], rows_n[18]
    grid, values, centred, constants, saturation, tangent_floor = law[0], law[1], law[2], law[3], law[4], law[5]
    newton, gap_tol, force_tol, max_iterations, yaw, point, creep_weights = law[6], law[7], law[8], law[9], law[10], law[11], law[12]
    beta, gamma, alpha_f = coefficients[0], coefficients[1], coefficients[3]
    R, Rd = inputs[0], inputs[1]
    q, qd, qdd, s, sd, sdd, forces, vehicle_force, track_contact, clock = state
    every = record[0]
    n_rows, n_b = comb.shape[0], dof_table.shape[1] * offsets.size
    n_d, n_a = creep.size, active.size
    p = 1.0 - alpha_f
    a_coef = gamma / (beta * dt)
    cM = 1.0 / (beta * dt * dt)
    elements_prev = np.empty(offsets.size, dtype=np.int64)
    elements_new = np.empty(offsets.size, dtype=np.int64)
    dofs_n = np.empty((n_b, 4), dtype=np.int64)
    w0n, w1n, w2n = np.empty((n_b, 4)), np.empty((n_b, 4)), np.empty((n_b, 4))
    if not contact_rows(leading, offsets, x_first, length, dof_table, poly, elements_prev, dofs_n, w0n, w1n, w2n):
        return control[0], OFF_RAIL, leading, 0
    blk_p = row_blocks(kind, dofs_n, exact, reduced)
    zeros_s = np.zeros(s.size)
    carried = _unique_values(reduced, blk_p, s, sd, sdd) if kind == REDUCED else np.zeros((1, 3))
    weights, offset, inv_w = np.empty(n_rows), np.empty(normal.size), np.empty(n_a)
    f_a = np.empty(n_a)
    gap, lateral, slip = np.empty(normal.size), np.empty(grav.size), np.empty(n_d)
    trial, trial_weights = np.empty_like(point), np.empty(n_d)
    flange_start = point[FLANGE_ROW].copy()
    solves = 0
    for step in range(control[0], control[1]):
        position, shift_due = step_position(geometry, step)
        if shift_due:
            return step, SHIFT, leading, solves
        i_new = 0 if warm else step + 1
        if not contact_rows(position, offsets, x_first, length, dof_table, poly, elements_new, dofs_n, w0n, w1n, w2n):
            return step, OFF_RAIL, leading, solves
        blk_n, carried_n = moved_blocks(kind, exact, reduced, elements_prev, elements_new, dofs_n, blk_p, carried, s, sd, sdd)
        r_new, rd_new = R[i_new], Rd[i_new]
        # The solver's step (GeneralizedAlpha.step); no slaving: the wheels ride on their springs.
        u_q, w_q, u_s, v_s, w_s, b_q, b_s, h = step_right_hand_sides(kind, exact, reduced, blk_n, vehicle, coefficients, dt, q, qd, qdd,
                                                                      s, sd, sdd, vehicle_force, track_contact, zeros_s, False,
                                                                      np.zeros(0))
        predicted, _tu, _conv, rate_u, w_track = predicted_rows(kind, carried_n, blk_n, dofs_n, w0n, w1n, w2n, comb_csr, u_s, v_s, w_s,
                                                                zeros_s, dt, beta, gamma, speed, convective)
        w_rows = np.dot(Rv_creep, w_q)
        for i in range(n_d):
            w_rows[i] += w_track[creep[i]]
            if convective:
                # slip relative to the rail surface under the moving wheel: + V R' s at u~
                w_rows[i] += rate_u[creep[i]]
        known_rd = np.dot(known, rd_new)
        known_r = np.dot(known_springs, r_new)
        # Constant over the Newton iterates: R A^-1 b_s at the rows and the rows' compliance block.
        slot = blk_n[0]
        c_track = combination_vector(comb_a_csr, rows_dot(slot, w0n, h))
        S0 = combination_gram(comb_a_csr, H_a, rows_gram(slot, w0n, blk_n[6]))
        q0 = Av_inv @ b_q
        Rv_q0 = Rv_a @ q0
        c = np.empty(n_a)
        for i in range(n_d):
            c[i] = -(w_rows[i] + known_rd[creep[i]]) / a_coef
        # Newton's iterates (one pass with iteration="once"), linearised at ``point`` first.
        lin_point, lin_weights = point, creep_weights
        converged = False
        for iteration in range(max_iterations):
            _linearise(lin_point, lin_weights, base_weights, normal, springs, creep, tangent_floor, p, a_coef, inv_w, weights, offset)
            for i in range(springs.size):
                c[n_d + i] = -(known_r[i] + (offset[i] if i < normal.size else 0.0))
            z = scaled_solve(S0, inv_w, Rv_q0, c - c_track)
            solves += 1
            previous_gap, previous_creep = gap.copy(), f_a[:n_d].copy()
            _read_rows(z, p, weights, offset, normal, grav, creep, n_d, gap, lateral, slip, f_a)
            if iteration > 0 or not newton:
                # converged: gaps against the iterate linearised at, creep forces against the last
                change_gap, change_force = 0.0, 0.0
                for i in range(gap.size):
                    change_gap = max(change_gap, abs(gap[i] - previous_gap[i]))
                for i in range(n_d):
                    change_force = max(change_force, abs(f_a[i] - previous_creep[i]))
                if not newton or (change_gap <= gap_tol and change_force <= force_tol):
                    converged = True
                    break
            # re-linearise at this iterate (the law's row_set(rows, guess))
            if not evaluate(gap, lateral, slip, np.zeros(yaw.size), grid, values, centred, constants, saturation, trial, trial_weights):
                return step, OFF_TABLE, leading, solves
            lin_point, lin_weights = trial, trial_weights
        if not converged:
            return step, NEWTON, leading, solves
        # The law's update: a wheel whose gap is not positive leaves the rail (the active set changes).
        for i in range(gap.size):
            if not gap[i] > 0.0:
                return step, RELEASE, leading, solves
        q_new = q0 - Y @ z
        s_new, per_unique, load_new = track_solve(kind, exact, reduced, blk_n, dofs_n, w0n, np.dot(comb_a.T, z), b_s)
        qd_new, qdd_new = _correct(q_new, u_q, w_q, a_coef, cM)
        sd_new, sdd_new = _correct(s_new, u_s, w_s, a_coef, cM)
        rate = np.empty(yaw.size)
        for k in range(yaw.size):
            rate[k] = qd_new[yaw[k]]
        if not evaluate(gap, lateral, slip, rate, grid, values, centred, constants, saturation, trial, trial_weights):
            return step, OFF_TABLE, leading, solves
        for i in range(gap.size):
            if trial[FLANGE_ROW, i] != flange_start[i]:
                return step, FLANGE, leading, solves
        if diverged(q_new, reference, qd_new, qdd_new, s_new):
            return step, DIVERGED, leading, solves
        f_new = np.zeros(n_rows)
        for i in range(n_a):
            f_new[active[i]] = f_a[i]
        if alpha_f != 0.0:
            vehicle_force[:] = np.dot(Cv, qd_new) + np.dot(Kv, q_new) + np.dot(Rv_a.T, f_a)
            store_contact_force(kind, reduced, blk_n, load_new, per_unique, p, track_contact, True)
        if kind == REDUCED:
            carried = carried_values(blk_n, h, per_unique, predicted, a_coef, cM)
        q[:], qd[:], qdd[:], s[:], sd[:], sdd[:], forces[:] = q_new, qd_new, qdd_new, s_new, sd_new, sdd_new, f_new
        point[:], creep_weights[:] = trial, trial_weights
        clock[0] += dt
        leading = position
        if every > 0 and (step + 1) % every == 0:
            # the recorded Q is Hertz's at the new gap (NonlinearContact.forces), through the normal rows
            shown = f_new.copy()
            for i in range(normal.size):
                shown[normal[i]] = point[NORMAL, i]
            j = (step + 1) // every
            _record(record, j, q, qd, qdd, shown, normal, creep_group, grav_group, output,
                    combination_vector(comb_csr, rail_rows(kind, carried, blk_n, dofs_n, w0n, s)), dal_static, dal_linear)
            _record_point(record[10], record[11], j, point)
        elements_prev[:] = elements_new
        blk_p = blk_n
    return control[1], DONE, leading, solves


@njit(cache=True)
def _record_point(floats, flange, j, point):
    """The law's per-wheel records (NonlinearContact.extra_records, every wheel in contact)."""
    for r in range(len(floats)):
        out = floats[r]
        for wheel in range(point.shape[1]):
            out[j, wheel // 2, wheel % 2] = point[r, wheel]
    for wheel in range(point.shape[1]):
        flange[j, wheel // 2, wheel % 2] = point[FLANGE_ROW, wheel] > 0.5
