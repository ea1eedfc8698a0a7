"""Reduced track operator: modal truncation plus a static (residual-flexibility) correction.

The exact track (:class:`~vtiss.timedomain.track_operator.SparseTrack`) costs a banded solve and a
sparse product over all 1272 DOFs per step. Here the track is

    x = Phi eta + x_res,   x_res = P G gamma,

* ``eta`` (m): amplitudes of the mass-normalised undamped track modes up to ``cutoff_hz``, with the
  *full* modal damping matrix Phi^T C Phi (the track's damping is not proportional: the fastener
  and CA-mortar dampers; dropping the off-diagonal part, as :class:`ModalTrack` does, changes the
  wheel-load fluctuation by ~1 %), and
* ``gamma`` (one entry per rail DOF, n_r): the residual coordinates. ``G`` (n_r, n_r) is the residual
  flexibility of the truncated modes at the rail DOFs, G = P^T K^-1 P - Phi_r Lambda^-1 Phi_r^T
  (P selects the rail DOFs). The residual part is quasi-static: no mass, no damping, stiffness G in
  these coordinates; its equilibrium c_K G gamma = -G R^T z gives gamma = -(contact force on the rail
  DOFs) / c_K. So it adds, at the contact, exactly the static compliance that the truncated modes
  would have contributed, and the static compliance of the operator equals the exact track's.

Vectors of the force space (``combine``, ``transpose``; consumed by ``solve``, ``inverse_dot``)
carry, in their residual block, h with the true generalised force G h: then ``combine``'s
residual block is a copy, ``transpose``'s a scatter and ``solve``'s a division, and only the row
operations touch G, through its rows at the contact DOFs. G itself is not local (the rail's axial
and torsional residual flexibility reaches far), but gamma is non-zero only where the contact
loaded the rail in the last few steps, so the row operations read G's columns only within
``reach_nodes`` rail nodes of the rows' nodes (both rails; reach 1 and 3 give the same results).

Measured on the reference case (docs/performance.md): 0.14 % largest rms error against the exact
track at 550 Hz (330 modes); modes alone 3.9 %, diagonal modal damping with the residual 1.0 %.

The residual coordinates are algebraic (massless); the integrator's Newmark-type rate and
acceleration of an algebraic variable carry a homogeneous error that HHT (alpha = -0.1) damps by
0.82 per step. Newmark's average acceleration does not damp it: use HHT (the default) with this
operator. Explicit integrators (Zhai) cannot step a massless coordinate and are refused.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from vtiss.errors import ParameterError
from vtiss.timedomain import track_kernels
from vtiss.timedomain.track_operator import RowCache, rail_dofs


class ReducedTrack:
    """Modes to ``cutoff_hz`` with full modal damping, plus the residual flexibility at the rail DOFs.

    Parameters
    ----------
    track : SlabTrack
    cutoff_hz : float
        Highest undamped track mode kept, Hz (> 0).
    damping : {"full", "diagonal"}
        Modal damping matrix kept whole, or only its diagonal (for the accuracy study).
    residual : bool
        Add the static residual flexibility (default True); False gives plain modal truncation.
    reach_nodes : int
        Rail nodes on each side of the contact over which the residual flexibility is read (>= 1).
    """

    kind = "reduced"

    def __init__(self, track, cutoff_hz: float = 550.0, damping: str = "full", residual: bool = True, reach_nodes: int = 1):
        if not np.isfinite(cutoff_hz) or cutoff_hz <= 0:
            raise ParameterError(f"cutoff_hz = {cutoff_hz!r} Hz must be > 0")
        if damping not in ("full", "diagonal"):
            raise ParameterError(f"damping = {damping!r}: allowed values are full, diagonal")
        if int(reach_nodes) != reach_nodes or reach_nodes < 1:
            raise ParameterError(f"reach_nodes = {reach_nodes!r}: a whole number >= 1")
        self.track = track
        self.cutoff_hz, self.damping_model, self.residual, self.reach = float(cutoff_hz), damping, bool(residual), int(reach_nodes)
        K, M = track.K.toarray(), track.M.toarray()
        w2, phi = sla.eigh(K, M, subset_by_value=(-np.inf, (2 * np.pi * cutoff_hz) ** 2), driver="gvx")
        if w2.size == 0:
            raise ParameterError(f"cutoff_hz = {cutoff_hz} Hz keeps no track mode (lowest is above it)")
        self.omega2 = np.clip(w2, 0.0, None)
        self.phi = np.ascontiguousarray(phi)
        self.n_modes = m = w2.size
        self.modal_damping = phi.T @ (track.C @ phi)
        self.modal_damping = 0.5 * (self.modal_damping + self.modal_damping.T)
        if damping == "diagonal":
            self.modal_damping = np.diag(np.diag(self.modal_damping))
        self.rail = rail_dofs(track)
        n_r = self.rail.size
        self._rail_pos = -np.ones(track.n_dof, dtype=int)
        self._rail_pos[self.rail] = np.arange(n_r)
        # Rail node of each rail DOF (the residual coordinates are read near the rows' nodes).
        self._node = np.zeros(n_r, dtype=int)
        nodes = np.arange(track.rails.n_nodes)
        for side in ("left", "right"):
            self._node[self._rail_pos[track.rail_node_dofs(side, nodes)]] = nodes[:, None]
        self._phi_rail = self.phi[self.rail]
        if self.residual:
            P = np.zeros((track.n_dof, n_r))
            P[self.rail, np.arange(n_r)] = 1.0
            static = spla.splu(track.K.tocsc()).solve(P)[self.rail]
            G = static - (self._phi_rail / np.where(self.omega2 > 0, self.omega2, np.inf)) @ self._phi_rail.T
            self.G = 0.5 * (G + G.T)
        else:
            self.G = np.zeros((n_r, n_r))
        self.n_residual = n_r if self.residual else 0
        self.n = m + n_r
        self._M_phys = track.M
        self._coeffs = None
        self._configured = {}  # (c_K, c_M, c_C) -> (D^-1, c_K, Phi_r D^-1, S_rail), the last two sets
        self._shift_maps = {}  # n -> Phi^T M S_n Phi, the modal block of a shift by n cells
        self._row_cache = RowCache(self._rail_pos)

    # --- constant matrices ------------------------------------------------------------------
    def configure(self, c_K: float, c_M: float, c_C: float) -> None:
        key = (c_K, c_M, c_C)
        if self._coeffs == key:
            return
        if not c_K > 0:
            raise ParameterError("the reduced track's residual coordinates are massless: it needs an implicit integrator "
                                 "(hht or newmark), not an explicit one; use the exact track for zhai")
        if key not in self._configured:
            # A run configures twice (the static start with (1, 0, 0), then the integrator's
            # coefficients): the last two sets are kept, so that the next simulate() on this system
            # does not form them again (~15 ms each on the reference track, 330 modes).
            D = c_K * np.diag(self.omega2) + c_M * np.eye(self.n_modes) + c_C * self.modal_damping
            Dinv = np.ascontiguousarray(sla.inv(D))
            Dinv = 0.5 * (Dinv + Dinv.T)
            # Over all rail DOFs: rows of (A^-1 restricted to the modes) and the compliance block
            # S = Phi_r D^-1 Phi_r^T + G / c_K; the rows only gather from them.
            Ft_rail = np.ascontiguousarray(self._phi_rail @ Dinv)
            self._configured[key] = (Dinv, float(c_K), Ft_rail, Ft_rail @ self._phi_rail.T + self.G / float(c_K))
            while len(self._configured) > 2:
                self._configured.pop(next(iter(self._configured)))
        self._Dinv, self._c_K, self._Ft_rail, self._S_rail = self._configured[key]
        self._row_cache.clear()
        self._coeffs = key

    def fused_arrays(self) -> tuple | None:
        """The configured operator's arrays for the compiled whole-step loop
        (:mod:`vtiss.timedomain.fused_kernels`, ``REDUCED``), in the order the loop reads them; the last two
        (indices 12, 13) are c_M and c_C of the configured effective matrix."""
        if self._coeffs is None:
            return None
        return (int(self.n_modes), self.omega2, np.ascontiguousarray(self.modal_damping), self._Dinv, self._c_K, self._phi_rail,
                self._Ft_rail, np.ascontiguousarray(self.G), np.ascontiguousarray(self._S_rail), self._rail_pos.astype(np.int64),
                self._node.astype(np.int64), int(self.reach), float(self._coeffs[1]), float(self._coeffs[2]))

    def from_physical(self, x: np.ndarray) -> np.ndarray:
        out = np.zeros(self.n)
        out[: self.n_modes] = self.phi.T @ (self._M_phys @ x)
        return out

    def to_physical(self, s: np.ndarray) -> np.ndarray:
        x = self.phi @ s[: self.n_modes]
        x[self.rail] += self.G @ s[self.n_modes :]
        return x

    def combine(self, a_M: np.ndarray, a_C: np.ndarray, a_K: np.ndarray) -> np.ndarray:
        """M a_M + C a_C + K a_K; residual block: the stiffness part, in the G-scaled force form."""
        m = self.n_modes
        out = np.empty(self.n)
        out[:m] = a_M[:m] + self.modal_damping @ a_C[:m] + self.omega2 * a_K[:m]
        out[m:] = a_K[m:]
        return out

    def solve(self, b: np.ndarray) -> np.ndarray:
        m = self.n_modes
        out = np.empty_like(b, dtype=float)
        out[:m] = self._Dinv @ b[:m]
        out[m:] = b[m:] / self._c_K
        return out

    def prepare(self, dofs: np.ndarray, weights: np.ndarray) -> "_ReducedRows":
        return _ReducedRows(self, self._row_cache.get(dofs, self._row_blocks), np.ascontiguousarray(weights, dtype=float))

    def _row_blocks(self, pos: np.ndarray):
        unique, slot = np.unique(pos, return_inverse=True)
        # The residual coordinates are non-zero only at the DOFs the contact loaded in the last
        # few steps (they equal minus the contact force there): ``reach`` rail nodes around
        # the rows' nodes cover them, whatever the range of G itself.
        near_nodes = np.unique((self._node[unique][:, None] + np.arange(-self.reach, self.reach + 1)).ravel())
        near = np.nonzero(np.isin(self._node, near_nodes))[0]
        G_un = self.G[np.ix_(unique, near)]
        return (
            slot.reshape(pos.shape).astype(np.int64), unique, np.concatenate([np.arange(self.n_modes), self.n_modes + near]).astype(np.int64),
            self.n_modes + unique,
            np.ascontiguousarray(np.hstack([self._phi_rail[unique], G_un])),
            np.ascontiguousarray(np.hstack([self._Ft_rail[unique], G_un / self._c_K])),
            np.ascontiguousarray(self._S_rail[np.ix_(unique, unique)].T),  # transposed: rows_gram's layout
        )

    def shift(self, s: np.ndarray, n: int) -> np.ndarray:
        # The modal basis is not shift-invariant: through physical DOFs and back, Phi^T M S_n Phi,
        # formed once per n (m x m; two 1272 x 330 products per vector before, 19 window shifts of
        # three vectors per simulated second on the reference case: ~20 ms of each second). The
        # residual coordinates are per rail DOF and move with the rail.
        m = self.n_modes
        if n not in self._shift_maps:
            moved = self.track.shift_cells(self.phi.T, n).T  # S_n Phi, column by column
            self._shift_maps[n] = np.ascontiguousarray(self.phi.T @ (self._M_phys @ moved))
        out = np.empty_like(s)
        out[:m] = self._shift_maps[n] @ s[:m]
        full = np.zeros(self.track.n_dof)
        full[self.rail] = s[m:]
        out[m:] = self.track.shift_cells(full, n)[self.rail]
        return out

    def shift_force(self, f: np.ndarray, n: int) -> np.ndarray:
        """:meth:`shift` for a force-space vector (what ``transpose`` returns, e.g. HHT's stored
        contact force). Its residual block is the load on the rail DOFs, which moves with the rail;
        its modal block is that load's projection Phi_r^T, formed again after the move. (The state
        formula of :meth:`shift` would project the modal block as a displacement, which is wrong
        for a load.)"""
        m = self.n_modes
        full = np.zeros(self.track.n_dof)
        full[self.rail] = f[m:]
        out = np.empty_like(f)
        out[m:] = self.track.shift_cells(full, n)[self.rail]
        out[:m] = self._phi_rail.T @ out[m:]
        return out

    def highest_frequency(self) -> float:
        return float(np.sqrt(self.omega2.max()))

    def static_compliance(self, dofs: np.ndarray, weights: np.ndarray) -> np.ndarray:
        """R K^-1 R^T of the reduced model (modes plus residual), for checks."""
        R = np.zeros((dofs.shape[0], self.rail.size))
        np.add.at(R, (np.repeat(np.arange(dofs.shape[0]), dofs.shape[1]), self._rail_pos[dofs].ravel()), weights.ravel())
        modal = (R @ self._phi_rail) / np.where(self.omega2 > 0, self.omega2, np.inf)
        return modal @ (R @ self._phi_rail).T + R @ self.G @ R.T

    def receptance(self, dofs: np.ndarray, weights: np.ndarray, frequency_hz: float) -> np.ndarray:
        """R H(omega) R^T of the reduced model: modes with their damping plus the static residual."""
        R = np.zeros((dofs.shape[0], self.rail.size))
        np.add.at(R, (np.repeat(np.arange(dofs.shape[0]), dofs.shape[1]), self._rail_pos[dofs].ravel()), weights.ravel())
        w = 2 * np.pi * frequency_hz
        Z = np.diag(self.omega2 - w * w) + 1j * w * self.modal_damping
        Rp = R @ self._phi_rail
        return Rp @ np.linalg.solve(Z, Rp.T) + R @ self.G @ R.T


class _ReducedRows:
    """Rows r_b = sum_k w_bk e_{dof_bk} over the reduced state [eta, gamma].

    Every row operation reads the state at ``index`` (all modes, the residual coordinates near the
    contact) and multiplies by one block over the rows' distinct rail DOFs: ``B = [Phi_u, G_un]``
    for displacements, ``[Phi_u D^-1, G_un / c_K]`` for ``inverse_dot``; ``slot`` maps each of the
    32 x 4 slots to a distinct DOF."""

    def __init__(self, op: ReducedTrack, cached, weights):
        self.op, self.w = op, weights
        self.slot, self.unique, self._index, self._unique_state, self._B, self._B_inverse, self._S_u_transposed = cached

    def dot(self, s: np.ndarray) -> np.ndarray:
        if s.ndim == 1:
            return track_kernels.block_dot(self._B, self._index, self.slot, self.w, s)
        return track_kernels.rows_apply(self.w, (self._B @ s[self._index])[self.slot])

    def gather(self, vectors) -> np.ndarray:
        return track_kernels.block_gather(self._B, self._index, self.slot, np.stack(vectors))

    def apply(self, gathered: np.ndarray) -> np.ndarray:
        return track_kernels.rows_apply(self.w, gathered)

    def gram(self) -> np.ndarray:
        return track_kernels.rows_gram(self.slot, self.w, self._S_u_transposed)

    def inverse_dot(self, b: np.ndarray) -> np.ndarray:
        return track_kernels.block_dot(self._B_inverse, self._index, self.slot, self.w, b)

    def transpose(self, z: np.ndarray) -> np.ndarray:
        per_unique = track_kernels.rows_transpose(self.slot, self.w, np.ascontiguousarray(z, dtype=float), self.unique.size)
        out = np.zeros(self.op.n)
        # Phi_u^T through the displacement block's first columns (the memory the gathers read).
        out[: self.op.n_modes] = self._B[:, : self.op.n_modes].T @ per_unique
        out[self._unique_state] = per_unique
        return out
