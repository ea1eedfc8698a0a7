"""Compiled whole steps (numba): the contact rows, the slaving, the generalized-alpha step, the
active-set check and the recording of many steps in one ``@njit(cache=True)`` loop.

The loop is the same arithmetic as the generic path (:func:`vtiss.timedomain.driver.advance` with
:class:`~vtiss.timedomain.contact.linear.ConstraintContact`, a
:class:`~vtiss.timedomain.solvers.generalized_alpha.GeneralizedAlpha` solver and the exact or the
reduced track operator), operation by operation, through the same compiled kernels
(:mod:`vtiss.timedomain.kernels`, :mod:`vtiss.timedomain.track_kernels`); only the Python around
them is gone. The contact-row weights at each position are the generated rail interpolation
(``rail_interpolation``, or ``rail_interpolation_timoshenko`` on Timoshenko rails) as the cubics in
zeta / l that the generic path evaluates too (:meth:`~vtiss.timedomain.interaction.Interaction.weight_polynomials`),
here by Horner's rule; the constant parts of the rows (``wri_contact_rows``) arrive as the system's
row matrices.

The loop runs while every wheel is in contact and stops *before* a step that it does not take
itself, returning a code: the window shift is due (``SHIFT``), a constraint force turned tensile
(``RELEASE``: the active set changes), the state is not finite or drifted (``DIVERGED``), a wheel
left the rail window (``OFF_RAIL``). The caller then takes that step on the generic path
(:mod:`vtiss.timedomain.fast_step`).

The track's side of a step (:func:`step_right_hand_sides`, :func:`predicted_rows`,
:func:`track_solve`, :func:`store_contact_force`, :func:`carried_values`, :func:`rail_rows`, ...) is
in helpers that the nonlinear law's loop (:mod:`vtiss.timedomain.fused_nonlinear`) calls too.
numba's cache does not see a change to a helper from a caller in another module (numba 0.68: the
cached ``run_nonlinear_steps`` kept the old helper even after its own file was touched): after
editing a helper, delete ``vtiss/timedomain/__pycache__/fused_nonlinear.*``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from vtiss.timedomain.kernels import _correct, _predict, _slave, scaled_solve
from vtiss.timedomain.row_combination import combination_dot, combination_gram, combination_vector
from vtiss.timedomain.track_kernels import (combine_csr, combine_interleaved, expand_slots, rows_apply, rows_dot, rows_gather3, rows_gram,
                                            rows_transpose, selected_rows_dot, selected_rows_transpose_add, skyline_solve)

#: Track kinds.
EXACT, REDUCED = 0, 1
#: Stop codes of :func:`run_steps`.
DONE, SHIFT, RELEASE, DIVERGED, OFF_RAIL = 0, 1, 2, 3, 4
STOP_NAMES = ("done", "shift", "release", "diverged", "off_rail")


@njit(cache=True)
def contact_rows(leading, offsets, x_first, length, dof_table, poly, elements, dofs, w0, w1, w2):
    """Fill the rows' DOFs (32, 4), weights and zeta-derivative weights for wheelset 1 at
    ``leading`` (m from the window start), and each wheelset's rail element; False when a wheel is
    off the rails (the generic path then refuses or clips). ``poly`` (3, 4, 32): the generated
    interpolations as cubics in zeta / l (:meth:`vtiss.timedomain.interaction.Interaction.weight_polynomials`),
    evaluated here by Horner's rule."""
    n_ws = offsets.size
    n_el = dof_table.shape[0]
    zeta = np.empty(n_ws)
    for k in range(n_ws):
        u = (leading + offsets[k] - x_first) / length
        if not np.isfinite(u):
            return False
        e = int(np.floor(u))
        if e < 0 or e >= n_el:
            return False
        elements[k] = e
        zeta[k] = (u - e) * length
    n_i, n_k = dof_table.shape[1], dof_table.shape[2]
    for k in range(n_ws):
        x = zeta[k] / length
        for i in range(n_i):
            for j in range(n_k):
                row = n_i * k + i
                m = n_k * i + j
                dofs[row, j] = dof_table[elements[k], i, j]
                w0[row, j] = ((poly[0, 3, m] * x + poly[0, 2, m]) * x + poly[0, 1, m]) * x + poly[0, 0, m]
                w1[row, j] = ((poly[1, 3, m] * x + poly[1, 2, m]) * x + poly[1, 1, m]) * x + poly[1, 0, m]
                w2[row, j] = ((poly[2, 3, m] * x + poly[2, 2, m]) * x + poly[2, 1, m]) * x + poly[2, 0, m]
    return True


@njit(cache=True)
def _unique_slots(dofs, rail_pos):
    """Distinct rail positions of the rows' DOFs (sorted) and each slot's index into them."""
    n_b, n_k = dofs.shape
    pos = np.empty((n_b, n_k), dtype=np.int64)
    for b in range(n_b):
        for k in range(n_k):
            pos[b, k] = rail_pos[dofs[b, k]]
    unique = np.unique(pos.ravel())
    lookup = np.full(rail_pos.size, -1, dtype=np.int64)
    for i in range(unique.size):
        lookup[unique[i]] = i
    slot = np.empty((n_b, n_k), dtype=np.int64)
    for b in range(n_b):
        for k in range(n_k):
            slot[b, k] = lookup[pos[b, k]]
    return unique, slot


@njit(cache=True)
def row_blocks(kind, dofs, exact, reduced):
    """The operator's blocks over the rows' distinct rail DOFs (what its ``prepare`` builds), without
    copying rows of the large matrices (a copy per rail element cost ~10 us per step):
    (slot, unique, near, unique_state, G_un, S_u, S_u^T). Exact track: ``near``, ``G_un`` unused; the rows
    of F^T are read in place at ``unique``. Reduced track: ``near`` the residual coordinates within
    ``reach`` rail nodes, ``G_un`` = G[unique][:, near], ``unique_state`` the residual coordinates
    of the rows' DOFs; the rows of Phi_r and Phi_r D^-1 are read in place at ``unique``."""
    if kind == EXACT:
        S, rail_pos = exact[10], exact[11]
        unique, slot = _unique_slots(dofs, rail_pos)
        S_u = _gather_block(S, unique, unique)
        return slot, unique, unique, unique, np.zeros((1, 1)), S_u, np.ascontiguousarray(S_u.T)
    m, G, S_rail, rail_pos, node, reach = reduced[0], reduced[7], reduced[8], reduced[9], reduced[10], reduced[11]
    unique, slot = _unique_slots(dofs, rail_pos)
    n_nodes = node.max() + 1
    marked = np.zeros(n_nodes, dtype=np.bool_)
    for i in range(unique.size):
        centre = node[unique[i]]
        for d in range(-reach, reach + 1):
            if 0 <= centre + d < n_nodes:
                marked[centre + d] = True
    count = 0
    for i in range(node.size):
        if marked[node[i]]:
            count += 1
    near = np.empty(count, dtype=np.int64)
    count = 0
    for i in range(node.size):
        if marked[node[i]]:
            near[count] = i
            count += 1
    S_u = _gather_block(S_rail, unique, unique)
    return slot, unique, near, m + unique, _gather_block(G, unique, near), S_u, np.ascontiguousarray(S_u.T)


@njit(cache=True)
def _gather_block(matrix, rows, columns):
    """matrix[rows][:, columns] without the intermediate copy of whole rows: ``S_rail[unique][:, unique]``
    and ``G[unique][:, near]`` cost 48 us per rail-element change (the first copies 96 rows of 768
    columns), these gathers 18 us (docs/performance.md)."""
    out = np.empty((rows.size, columns.size))
    for i in range(rows.size):
        row = matrix[rows[i]]
        for j in range(columns.size):
            out[i, j] = row[columns[j]]
    return out


@njit(cache=True, fastmath={"reassoc", "contract"})
def _reduced_values(reduced, blk, X):
    """Reduced track: the physical values at the rows' distinct DOFs of k state-space vectors
    X (k, n), Phi_u x_modes + G_un x_residual(near): (u, k). Each row of Phi_r and of G_un is read
    once for the k vectors; the sums are reassociated (no other fast-math assumption) so that they
    vectorise instead of waiting on one accumulator."""
    m, phi_rail = reduced[0], reduced[5]
    unique, near, G_un = blk[1], blk[2], blk[4]
    k = X.shape[0]
    residual = np.empty((k, near.size))
    for j in range(k):
        for c in range(near.size):
            residual[j, c] = X[j, m + near[c]]
    out = np.empty((unique.size, k))
    for i in range(unique.size):
        row = phi_rail[unique[i]]
        g = G_un[i]
        for j in range(k):
            x = X[j]
            r = residual[j]
            acc = 0.0
            for c in range(m):
                acc += row[c] * x[c]
            for c in range(near.size):
                acc += g[c] * r[c]
            out[i, j] = acc
    return out


@njit(cache=True)
def _reduced_particular(reduced, u_s, w_s, s, sd, sdd, track_contact, c_inertia, alpha_m, alpha_f, inverse_load):
    """Reduced track: A^-1 (M a_M + C a_C + K a_K + load) without the modal damping product, with the
    generalized-alpha step's a_M = c_inertia u~ - alpha_m s'', a_C = alpha s' - p w, a_K = alpha s and
    load = alpha f_n (alpha = -alpha_f, p = 1 - alpha_f) formed entry by entry in the same pass (the
    arithmetic of the array expressions they replace, without their five temporaries of the state's
    size). With D = c_K Omega^2 + c_M I + c_C C_m, C_m a = (D a - (c_K Omega^2 + c_M) a) / c_C, so the
    modal block is D^-1 (a_M + Omega^2 a_K - (c_K Omega^2 + c_M) a_C / c_C + load) + a_C / c_C: one
    product with D^-1 instead of one with C_m and one with D^-1. Residual block: (a_K + load) / c_K.
    ``inverse_load`` (m,), when given (the linear loop; empty otherwise): D^-1 times the modal block of
    the stored contact force, so that the modal load enters as alpha D^-1 f_n after the product
    (see :func:`run_steps`)."""
    m, omega2, Dinv, c_K, c_M, c_C = reduced[0], reduced[1], reduced[3], reduced[4], reduced[12], reduced[13]
    p, alpha = 1.0 - alpha_f, -alpha_f
    folded = inverse_load.size > 0
    e = np.empty(m)
    rate = np.empty(m)
    out = np.empty(u_s.size)
    for i in range(u_s.size):
        if alpha_f != 0.0:
            a_C, a_K, load = alpha * sd[i] - p * w_s[i], alpha * s[i], alpha * track_contact[i]
        else:
            a_C, a_K, load = -p * w_s[i], 0.0, 0.0
        if i < m:
            a_M = c_inertia * u_s[i]
            if alpha_m != 0.0:
                a_M = a_M - alpha_m * sdd[i]
            rate[i] = a_C / c_C
            e[i] = a_M + omega2[i] * a_K - (c_K * omega2[i] + c_M) * rate[i] + (0.0 if folded else load)
        else:
            out[i] = (a_K + load) / c_K
    out[:m] = selected_rows_dot(Dinv, np.arange(m), e)  # in-loop, not BLAS: no thread start-up per step
    if folded:
        for i in range(m):
            out[i] += alpha * inverse_load[i]
    for i in range(m):
        out[i] += rate[i]
    return out


@njit(cache=True)
def _kinematics(X, w0, w1, w2, comb, speed, convective):
    """Track parts of every row at three levels with the moving point's convective terms
    (:meth:`vtiss.timedomain.system.Rows.kinematics`) from the gathered values ``X`` (n_b, n_k, 3),
    and the convective rate V R' s alone (:meth:`vtiss.timedomain.system.Rows.convective_rate`;
    zeros without ``convective``). ``comb``: the combination as CSR (:mod:`vtiss.timedomain.row_combination`)."""
    t = combination_dot(comb, rows_apply(w0, X))
    t0, t1, t2 = t[:, 0].copy(), t[:, 1].copy(), t[:, 2].copy()
    rate = np.zeros(t0.size)
    if convective:
        d1 = combination_dot(comb, rows_apply(w1, X[:, :, :2]))
        d2 = combination_vector(comb, rows_apply(w2, X[:, :, :1])[:, 0].copy())
        rate = speed * d1[:, 0]
        t1 = t1 + rate
        t2 = t2 + 2 * speed * d1[:, 1] + speed * speed * d2
    return t0, t1, t2, rate


@njit(cache=True)
def _unique_values(reduced, blk, s0, s1, s2):
    """Reduced track: values of three state vectors at the rows' distinct rail DOFs, (u, 3)."""
    stacked = np.empty((3, s0.size))
    stacked[0], stacked[1], stacked[2] = s0, s1, s2
    return _reduced_values(reduced, blk, stacked)


@njit(cache=True)
def _gathered(kind, dofs, blk, carried, s0, s1, s2):
    """(n_b, n_k, 3) entries of three track vectors under the rows: a gather (exact) or the
    carried values at the distinct DOFs (reduced)."""
    if kind == EXACT:
        return rows_gather3(dofs, s0, s1, s2)
    return expand_slots(carried, blk[0])


@njit(cache=True)
def step_position(geometry, step):
    """Leading position (m) of the rows after ``step`` + 1 steps, and whether the window shift is
    due before it (the generic path takes that step). Warm-up: from ``start``, never a shift."""
    speed, dt, origin, shifts, cell, start, cyclic, warm = (geometry[5], geometry[6], geometry[7], geometry[8], geometry[9],
                                                             geometry[10], geometry[11], geometry[12])
    if warm:
        return start + speed * dt * (step + 1), False
    position = origin + speed * ((step + 1) * dt) - shifts * cell
    return position, cyclic and position > start + cell


@njit(cache=True)
def moved_blocks(kind, exact, reduced, elements_prev, elements_new, dofs, blk, carried, s, sd, sdd):
    """The operator's blocks and (reduced track) the carried values at the new rows: the previous
    ones unless a wheelset moved to another rail element."""
    same = True
    for k in range(elements_new.size):
        same = same and elements_new[k] == elements_prev[k]
    if same:
        return blk, carried
    blk_n = row_blocks(kind, dofs, exact, reduced)
    return blk_n, carried if kind == EXACT else _unique_values(reduced, blk_n, s, sd, sdd)


@njit(cache=True)
def step_right_hand_sides(kind, exact, reduced, blk, vehicle, coefficients, dt, q0, qd0, qdd0, s, sd, sdd, vehicle_force,
                          track_contact, zeros_s, interleaved, inverse_load):
    """The solver's step up to the solves (GeneralizedAlpha.step): the predictors (u, v, w) of the
    vehicle (from q0, qd0, qdd0) and of the track, the vehicle's right-hand side b_q, and the
    track's b = M a_s + C a_C + K a_K (+ alpha f_n) as the solve needs it (exact track: b; reduced
    track: already A^-1 b) with its values h = R A^-1 b at the rows' distinct DOFs (for the Schur solve).
    ``interleaved`` (exact track): M a_M + C a_C + K a_K by the interleaved pass (faster; the linear
    loop) or in the generic path's CSR order (the nonlinear loop: its Hertz springs amplify the other
    summation order's round-off on the 5 mm dip case from 3.6e-12 to 2.4e-11 of the peak displacement).
    ``inverse_load``: see :func:`_reduced_particular` (empty: the load enters before the product).

    Returns (u_q, w_q, u_s, v_s, w_s, b_q, b_s, h)."""
    Mv, Cv, Fv = vehicle[0], vehicle[1], vehicle[3]
    beta, gamma, alpha_m, alpha_f = coefficients
    p = 1.0 - alpha_f
    cM = 1.0 / (beta * dt * dt)
    c_inertia = (1.0 - alpha_m) * cM if alpha_m != 0.0 else cM
    u_q, v_q, w_q = _predict(q0, qd0, qdd0, dt, beta, gamma)
    u_s, v_s, w_s = _predict(s, sd, sdd, dt, beta, gamma)
    b_q = p * Fv + c_inertia * np.dot(Mv, u_q) - p * np.dot(Cv, w_q)
    if alpha_m != 0.0:
        b_q = b_q - alpha_m * np.dot(Mv, qdd0)
    if alpha_f != 0.0:
        b_q = b_q - (-alpha_f) * (Fv - vehicle_force)
    if kind == EXACT:
        a_s = c_inertia * u_s
        if alpha_m != 0.0:
            a_s = a_s - alpha_m * sdd
        if alpha_f != 0.0:
            alpha = -alpha_f
            a_C, a_K, load = alpha * sd - p * w_s, alpha * s, alpha * track_contact
        else:
            a_C, a_K, load = -p * w_s, zeros_s, zeros_s
        if interleaved:
            b_s = combine_interleaved(exact[0], exact[1], exact[12], a_s, a_C, a_K)
        else:
            b_s = combine_csr(exact[0], exact[1], exact[2], a_s, a_C, a_K)
        if alpha_f != 0.0:
            b_s += load
        h = selected_rows_dot(exact[9], blk[1], b_s)  # rows of F^T = (A^-1 P)^T: r . A^-1 b
    else:
        b_s = _reduced_particular(reduced, u_s, w_s, s, sd, sdd, track_contact, c_inertia, alpha_m, alpha_f, inverse_load)  # A^-1 b
        h = _reduced_values(reduced, blk, b_s.reshape(1, b_s.size))[:, 0].copy()
    return u_q, w_q, u_s, v_s, w_s, b_q, b_s, h


@njit(cache=True)
def predicted_rows(kind, carried, blk, dofs, w0, w1, w2, comb, u_s, v_s, w_s, zeros_s, dt, beta, gamma, speed, convective):
    """The track's predictors under the rows: (u~, v~, w) at the distinct DOFs (reduced track, from
    the carried values; zeros on the exact track), the rows' track parts at u~ with the convective
    terms (tu, conv, rate_u as :func:`_kinematics`) and the rows' w values (comb R w).

    Returns (predicted, tu, conv, rate_u, w_track)."""
    a_coef = gamma / (beta * dt)
    c2, c1 = dt * dt * (0.5 - beta), dt * (1 - gamma)
    predicted = np.zeros((carried.shape[0], 3))
    if kind == REDUCED:
        for i in range(carried.shape[0]):
            x0, x1, x2 = carried[i, 0], carried[i, 1], carried[i, 2]
            predicted[i, 0] = x0 + dt * x1 + c2 * x2
            predicted[i, 1] = x1 + c1 * x2
            predicted[i, 2] = predicted[i, 1] - a_coef * predicted[i, 0]
        X_u = expand_slots(predicted, blk[0])
        X_u[:, :, 2] = 0.0
        w_values = rows_apply(w0, expand_slots(predicted[:, 2:], blk[0]))[:, 0].copy()  # contiguous for BLAS
    else:
        X_u = rows_gather3(dofs, u_s, v_s, zeros_s)
        w_values = rows_dot(dofs, w0, w_s)
    tu, _unused, conv, rate_u = _kinematics(X_u, w0, w1, w2, comb, speed, convective)
    return predicted, tu, conv, rate_u, combination_vector(comb, w_values)


@njit(cache=True)
def track_solve(kind, exact, reduced, blk, dofs, w0, y, b_s):
    """The new track state A^-1 (b - R^T y) from the row multipliers' combination y, with R^T y on
    the rows' distinct DOFs (``per_unique``) and, exact track, R^T y itself (``load``, (n,)); reduced
    track, ``load`` is the modal block of A^-1 R^T y, D^-1 Phi_u^T R^T y (m,). Returns (s_new, per_unique, load)."""
    per_unique = rows_transpose(blk[0], w0, y, blk[1].size)
    if kind == EXACT:
        load = rows_transpose(dofs, w0, y, b_s.size)
        return skyline_solve(exact[3], exact[4], exact[5], exact[6], exact[7], exact[8], b_s - load), per_unique, load
    m, Ft_rail, c_K = reduced[0], reduced[6], reduced[4]
    state_u = blk[3]
    modal = np.zeros(m)
    selected_rows_transpose_add(Ft_rail, blk[1], per_unique, modal)  # D^-1 Phi_u^T = (Phi_u D^-1)^T
    s_new = b_s.copy()
    for i in range(m):
        s_new[i] -= modal[i]
    for i in range(state_u.size):
        s_new[state_u[i]] -= per_unique[i] / c_K
    return s_new, per_unique, modal


@njit(cache=True)
def store_contact_force(kind, reduced, blk, load, per_unique, p, track_contact, modal):
    """The stored contact force R^T f = R^T y / p into ``track_contact``, from the load the track
    solve already formed (:func:`track_solve`). Reduced track: its modal block Phi_u^T R^T y / p only
    with ``modal`` (the linear loop forms it once, when it stops: :func:`run_steps`)."""
    if kind == EXACT:
        track_contact[:] = load / p
        return
    m, phi_rail, state_u = reduced[0], reduced[5], blk[3]
    if modal:
        track_contact[:m] = 0.0
        selected_rows_transpose_add(phi_rail, blk[1], per_unique / p, track_contact[:m])
    track_contact[m:] = 0.0
    for i in range(state_u.size):
        track_contact[state_u[i]] = per_unique[i] / p


@njit(cache=True)
def carried_values(blk, h, per_unique, predicted, a_coef, cM):
    """Reduced track: the new (s, s', s'') at the rows' distinct DOFs from the Schur solve,
    R s_new = r . A^-1 b - (R A^-1 R^T) y, and the corrector."""
    s_values = h - selected_rows_dot(blk[5], np.arange(per_unique.size), per_unique)  # not BLAS (threads)
    carried = np.empty((s_values.size, 3))
    for i in range(s_values.size):
        carried[i, 0] = s_values[i]
        carried[i, 1] = a_coef * s_values[i] + predicted[i, 2]
        carried[i, 2] = cM * (s_values[i] - predicted[i, 0])
    return carried


@njit(cache=True)
def rail_rows(kind, carried, blk, dofs, w0, s):
    """The rows' rail displacements r_b . s for the recorder (reduced track: from the carried values)."""
    if kind == REDUCED:
        return rows_apply(w0, expand_slots(carried[:, :1], blk[0]))[:, 0].copy()
    return rows_dot(dofs, w0, s)


@njit(cache=True)
def diverged(q, reference, qd, qdd, s):
    """The driver's finiteness and drift check: True when the state is not finite or the vehicle
    drifted more than 1 (m or rad) from its reference."""
    drift = 0.0
    for i in range(q.size):
        drift = max(drift, abs(q[i] - reference[i]))
    return not (drift <= 1.0 and np.isfinite(np.dot(qd, qd) + np.dot(qdd, qdd) + np.dot(s, s)))


@njit(cache=True)
def run_steps(kind, exact, reduced, geometry, vehicle, rows_c, coefficients, inputs, state, record, control):
    """Steps ``control[0]`` up to ``control[1]`` (exclusive) with every wheel in contact.

    Parameters (tuples; :class:`vtiss.timedomain.fast_step.FusedPath` packs them)
    ----------
    kind : EXACT or REDUCED; ``exact``, ``reduced``: the operator's arrays (the other one a dummy).
    geometry : (wheelset offsets (m), x_first (m), element length (m), dof_table, leading position of
        the rows at the start (m), speed (m/s), dt (s), the window's origin (m), shifts, cell (m)
        and start (m), cyclic, warm (warm-up: frozen inputs, no recording), convective, the weight
        polynomials (3, 4, 32))
    vehicle : (Mv, Cv, Kv, Fv, Av_inv, reference q, D'Alembert static (8,), D'Alembert linear (8, n_v))
    rows_c : (comb, Rv, known, cons, creep, springs, active, output, comb_a, Rv_a, Y, H_a, P, Rv_cons,
        known_cons, inverse_weights, creep_group, gravitational_group, comb and comb_a as CSR
        (:func:`vtiss.timedomain.row_combination.combination_csr`))
    coefficients : (beta, gamma, alpha_m, alpha_f)
    inputs : (R, Rd, Rdd) per step (rows n); in warm-up R has one row and Rd, Rdd are zero.
    state : (q, qd, qdd, s, sd, sdd, forces, vehicle_force, track_contact, t), updated in place
        (t as a 1-array) after every committed step.
    record : (every, displacement, velocity, acceleration, Q, Q_dalembert, Y, rail_vertical,
        rail_lateral, in_contact); every = 0 records nothing.
    control : int64 (n_first, n_end)

    Returns
    -------
    (first step not taken, stop code, leading position of the last step taken)
    """
    offsets, x_first, length, dof_table, leading, speed, dt = (geometry[0], geometry[1], geometry[2], geometry[3], geometry[4],
                                                               geometry[5], geometry[6])
    warm, convective, poly = geometry[12], geometry[13], geometry[14]
    Cv, Kv, Av_inv, reference, dal_static, dal_linear = vehicle[1], vehicle[2], vehicle[4], vehicle[5], vehicle[6], vehicle[7]
    comb, Rv, known, cons, creep, springs, active = rows_c[0], rows_c[1], rows_c[2], rows_c[3], rows_c[4], rows_c[5], rows_c[6]
    output, comb_a, Rv_a, Y, H_a, P = rows_c[7], rows_c[8], rows_c[9], rows_c[10], rows_c[11], rows_c[12]
    Rv_cons, known_cons, inv_w = rows_c[13], rows_c[14], rows_c[15]
    creep_group, grav_group, comb_csr, comb_a_csr = rows_c[16], rows_c[17], rows_c[18], rows_c[19]
    beta, gamma, alpha_f = coefficients[0], coefficients[1], coefficients[3]
    R, Rd, Rdd = inputs
    q, qd, qdd, s, sd, sdd, forces, vehicle_force, track_contact, clock = state
    every = record[0]
    n_rows, n_b = comb.shape[0], dof_table.shape[1] * offsets.size
    p = 1.0 - alpha_f
    a_coef = gamma / (beta * dt)
    cM = 1.0 / (beta * dt * dt)
    elements_prev = np.empty(offsets.size, dtype=np.int64)
    elements_new = np.empty(offsets.size, dtype=np.int64)
    dofs_p, dofs_n = np.empty((n_b, 4), dtype=np.int64), np.empty((n_b, 4), dtype=np.int64)
    w0p, w1p, w2p = np.empty((n_b, 4)), np.empty((n_b, 4)), np.empty((n_b, 4))
    w0n, w1n, w2n = np.empty((n_b, 4)), np.empty((n_b, 4)), np.empty((n_b, 4))
    if not contact_rows(leading, offsets, x_first, length, dof_table, poly, elements_prev, dofs_p, w0p, w1p, w2p):
        return control[0], OFF_RAIL, leading
    blk_p = row_blocks(kind, dofs_p, exact, reduced)
    zeros_s = np.zeros(s.size)
    Rv_creep, known_springs = np.ascontiguousarray(Rv[creep]), np.ascontiguousarray(known[springs])  # constant row picks
    # Reduced track: the values of (s, s', s'') at the rows' distinct DOFs, carried from step to
    # step (the new displacement values come out of the Schur solve), recomputed from the state
    # only when a wheelset moves to another rail element. The exact track gathers them directly.
    carried = _unique_values(reduced, blk_p, s, sd, sdd) if kind == REDUCED else np.zeros((1, 3))
    # Reduced track with a stored contact force (alpha_f != 0): its modal block Phi_u^T R^T y / p enters
    # a step only through D^-1 (the load of the right-hand side), and D^-1 Phi_u^T R^T y is the track
    # solve's own product. So D^-1 f_n is carried (``inverse_load``), and the block itself is formed
    # once, when the loop stops (:func:`_settle_contact`): one pass over the rows of Phi_r less per step.
    folded = kind == REDUCED and alpha_f != 0.0
    inverse_load = np.zeros(0)
    if folded:
        inverse_load = selected_rows_dot(reduced[3], np.arange(reduced[0]), track_contact[:reduced[0]].copy())
    committed, last_blk, last_per_unique = False, blk_p, np.zeros(0)
    for step in range(control[0], control[1]):
        position, shift_due = step_position(geometry, step)
        if shift_due:
            _settle_contact(committed, reduced, last_blk, last_per_unique, p, track_contact)
            return step, SHIFT, leading
        i_prev, i_new = (0, 0) if warm else (step, step + 1)
        if not contact_rows(position, offsets, x_first, length, dof_table, poly, elements_new, dofs_n, w0n, w1n, w2n):
            _settle_contact(committed, reduced, last_blk, last_per_unique, p, track_contact)
            return step, OFF_RAIL, leading
        blk_n, carried_n = moved_blocks(kind, exact, reduced, elements_prev, elements_new, dofs_n, blk_p, carried, s, sd, sdd)
        r_prev, r_new = R[i_prev], R[i_new]
        rd_prev, rd_new, rdd_prev, rdd_new = Rd[i_prev], Rd[i_new], Rdd[i_prev], Rdd[i_new]
        # Slaving (the law's): contact wheels onto the rails under them, three levels.
        if convective:
            t0, t1, t2, _rate = _kinematics(_gathered(kind, dofs_p, blk_p, carried, s, sd, sdd), w0p, w1p, w2p, comb_csr, speed,
                                            convective)
        else:
            t0, t1, t2, _rate = _kinematics(_gathered(kind, dofs_n, blk_n, carried_n, s, sd, sdd), w0n, w1n, w2n, comb_csr, speed,
                                            convective)
        levels = np.empty((3, q.size))
        levels[0], levels[1], levels[2] = q, qd, qdd
        track_levels = np.empty((3, cons.size))
        track_levels[0], track_levels[1], track_levels[2] = t0[cons], t1[cons], t2[cons]
        known_levels = np.empty((3, r_prev.size))
        known_levels[0], known_levels[1], known_levels[2] = r_prev, rd_prev, rdd_prev
        slaved = _slave(levels, P, Rv_cons, known_cons, track_levels, known_levels)
        # The solver's step (GeneralizedAlpha.step) from the slaved state.
        u_q, w_q, u_s, v_s, w_s, b_q, b_s, h = step_right_hand_sides(kind, exact, reduced, blk_n, vehicle, coefficients, dt,
                                                                      slaved[0].copy(), slaved[1].copy(), slaved[2].copy(), s, sd, sdd,
                                                                      vehicle_force, track_contact, zeros_s, True, inverse_load)
        known_rd = np.dot(known, rd_new)
        predicted, tu, conv, rate_u, w_track = predicted_rows(kind, carried_n, blk_n, dofs_n, w0n, w1n, w2n, comb_csr, u_s, v_s, w_s,
                                                              zeros_s, dt, beta, gamma, speed, convective)
        n_c, n_d = cons.size, creep.size
        c = np.empty(active.size)
        target = np.dot(known_cons, rdd_new) + conv[cons]
        c[:n_c] = (np.dot(Rv_cons, u_q) + tu[cons]) - target / cM
        w_rows = np.dot(Rv_creep, w_q) + w_track[creep]
        if convective and n_d > 0:
            # Slip velocity relative to the rail surface under the moving wheel: + V R' s at the
            # predictor u~ (as GeneralizedAlpha.step does with Rows.convective_rate).
            w_rows = w_rows + rate_u[creep]
        c[n_c:n_c + n_d] = -(w_rows + known_rd[creep]) / a_coef
        c[n_c + n_d:] = -np.dot(known_springs, r_new)
        # system.solve: Schur complement over the active rows, then one track solve.
        slot = blk_n[0]
        c_rows = c - combination_vector(comb_a_csr, rows_dot(slot, w0n, h))
        q0 = np.dot(Av_inv, b_q)
        z = scaled_solve(combination_gram(comb_a_csr, H_a, rows_gram(slot, w0n, blk_n[6])), inv_w, np.dot(Rv_a, q0), c_rows)
        q_new = q0 - np.dot(Y, z)
        s_new, per_unique, load_new = track_solve(kind, exact, reduced, blk_n, dofs_n, w0n, np.dot(comb_a.T, z), b_s)
        qd_new, qdd_new = _correct(q_new, u_q, w_q, a_coef, cM)
        sd_new, sdd_new = _correct(s_new, u_s, w_s, a_coef, cM)
        f_new = np.zeros(n_rows)
        for i in range(active.size):
            f_new[active[i]] = z[i] / p
        # The law's update: a tensile constraint force changes the active set (not taken here).
        for i in range(n_c):
            if f_new[cons[i]] < 0.0:
                _settle_contact(committed, reduced, last_blk, last_per_unique, p, track_contact)
                return step, RELEASE, leading
        if diverged(q_new, reference, qd_new, qdd_new, s_new):
            _settle_contact(committed, reduced, last_blk, last_per_unique, p, track_contact)
            return step, DIVERGED, leading
        if alpha_f != 0.0:
            f_a = f_new[active]
            vehicle_force[:] = np.dot(Cv, qd_new) + np.dot(Kv, q_new) + np.dot(Rv_a.T, f_a)
            store_contact_force(kind, reduced, blk_n, load_new, per_unique, p, track_contact, not folded)
            if folded:
                inverse_load = load_new / p
                committed, last_blk, last_per_unique = True, blk_n, per_unique
        if kind == REDUCED:
            carried = carried_values(blk_n, h, per_unique, predicted, a_coef, cM)
        q[:], qd[:], qdd[:], s[:], sd[:], sdd[:], forces[:] = q_new, qd_new, qdd_new, s_new, sd_new, sdd_new, f_new
        clock[0] += dt
        leading = position
        if every > 0 and (step + 1) % every == 0:
            _record(record, (step + 1) // every, q, qd, qdd, f_new, cons, creep_group, grav_group, output,
                    combination_vector(comb_csr, rail_rows(kind, carried, blk_n, dofs_n, w0n, s)), dal_static, dal_linear)
        elements_prev[:] = elements_new
        dofs_p[:], w0p[:], w1p[:], w2p[:] = dofs_n, w0n, w1n, w2n
        blk_p = blk_n
    _settle_contact(committed, reduced, last_blk, last_per_unique, p, track_contact)
    return control[1], DONE, leading


@njit(cache=True)
def _settle_contact(committed, reduced, blk, per_unique, p, track_contact):
    """The stored contact force's modal block at the last step :func:`run_steps` committed on the
    reduced track with ``inverse_load`` (``committed``: one was; its residual block is current)."""
    if committed:
        store_contact_force(REDUCED, reduced, blk, np.zeros(0), per_unique, p, track_contact, True)


@njit(cache=True)
def _record(record, j, q, qd, qdd, f, cons, creep_group, grav_group, output, track_rows, dal_static, dal_linear):
    """The recorder's outputs (Recorder.record with ConstraintContact.forces and .dalembert)."""
    displacement, velocity, acceleration, Q, Q_dalembert, Y, rail_vertical, rail_lateral, in_contact = (
        record[1], record[2], record[3], record[4], record[5], record[6], record[7], record[8], record[9])
    displacement[j], velocity[j], acceleration[j] = q, qd, qdd
    dal = dal_static + np.dot(dal_linear, qdd)
    for k in range(Q.shape[1]):
        grav = f[grav_group[k]]
        for side in range(2):
            Q[j, k, side] = f[cons[2 * k + side]]
            Q_dalembert[j, k, side] = dal[2 * k + side]
            Y[j, k, side] = f[creep_group[4 * k + 2 + side]] + 0.5 * grav
            rail_vertical[j, k, side] = track_rows[output[4 * k + side]]
            rail_lateral[j, k, side] = track_rows[output[4 * k + 2 + side]]
            in_contact[j, k, side] = True
