"""Reduced track operator (modes + static residual flexibility) and the benchmark's keys.

Independent references: the exact sparse track's static compliance and receptance at the contact
(sparse solves of K and of K - w^2 M + i w C, no modes involved), the operator's own solve for the
row products, and the exact-track simulation of the same case.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from vtiss.params import load_preset
from vtiss.timedomain.reduced_track import ReducedTrack
from vtiss.timedomain.system import CoupledSystem
from vtiss.track import SlabTrack

SPEED = 350 / 3.6


@pytest.fixture(scope="module")
def setup():
    params = load_preset("huo-dai-2019")
    track = SlabTrack(params.track, n_slabs=8, slab_mesh=(4, 2))  # the reference window
    system = CoupledSystem(params, track, SPEED, "sparse")
    front = track.rails.x_first + 6.0 + system.wheelbase + 0.213  # a contact inside an element
    dofs, weights = system.interaction.basis(front + system.offsets)
    op = ReducedTrack(track, 550.0)
    return params, track, system, op, dofs, weights[0]


def _row_matrix(track, dofs, weights):
    R = np.zeros((dofs.shape[0], track.n_dof))
    np.add.at(R, (np.repeat(np.arange(dofs.shape[0]), dofs.shape[1]), dofs.ravel()), weights.ravel())
    return R


def _primary(dofs, weights):
    """Lz, Ly (vertical and lateral rail displacement under the left wheel) of wheelsets 1 and 3."""
    pick = np.array([0, 2, 16, 18])
    return dofs[pick], weights[pick]


def test_static_compliance_at_the_contact_equals_the_exact_track(setup):
    # With the residual flexibility the reduced model's static compliance is the exact one by
    # construction (modal part + residual = K^-1 on the rail DOFs); measured 1.1e-15 (5e-15 allowed). Without it the
    # modes alone (550 Hz, 330 modes) are too stiff at the contact: 3.5 % / 4.1 % short vertically,
    # 1.8 % / 2.0 % laterally (wheelsets 1 / 3), enough to move the P2 resonance.
    _, track, _, op, dofs, weights = setup
    d, w = _primary(dofs, weights)
    R = _row_matrix(track, d, w)
    exact = R @ spla.spsolve(track.K.tocsc(), R.T)
    reduced = op.static_compliance(d, w)
    assert np.abs(reduced - exact).max() / np.abs(np.diag(exact)).max() < 5e-15
    modes_only = ReducedTrack(track, 550.0, residual=False).static_compliance(d, w)
    shortfall = 1 - np.diag(modes_only) / np.diag(exact)
    assert np.all(shortfall > 0.01)  # measured 0.018-0.041


@pytest.mark.parametrize("frequency_hz, tolerance", [(20.0, 4e-3), (80.0, 1.5e-2), (150.0, 5e-2), (300.0, 0.2)])
def test_contact_receptance_below_the_cutoff(setup, frequency_hz, tolerance):
    # Point and transfer receptance (vertical and lateral, wheelsets 1 and 3) against the exact
    # sparse solve. The static residual is exact at 0 Hz and drifts as the truncated modes respond
    # dynamically, first the slab cluster at 577-600 Hz (87 modes just above the cutoff; at 300 Hz
    # their response is 1/(1 - (300/577)^2) = 1.37 times the static one). Measured max error
    # relative to the largest entry: 1.0e-3 at 20 Hz, 4.0e-3 at 80 Hz, 1.3e-2 at 150 Hz, 6.4e-2 at
    # 300 Hz (24 % at 450 Hz); tolerances ~3-4x. The wheel-rail forces of the reference case have
    # little content above ~200 Hz, which is why their rms errors are 0.2-0.8 % (bench test below).
    _, track, _, op, dofs, weights = setup
    d, w = _primary(dofs, weights)
    R = _row_matrix(track, d, w)
    omega = 2 * np.pi * frequency_hz
    Z = (track.K - omega**2 * track.M + 1j * omega * track.C).tocsc()
    exact = R @ spla.spsolve(Z, R.T.astype(complex))
    reduced = op.receptance(d, w, frequency_hz)
    assert np.abs(reduced - exact).max() / np.abs(exact).max() < tolerance


def test_row_products_are_consistent_with_the_solve(setup):
    # gram = R A^-1 R^T and inverse_dot = R A^-1 b, each against the operator's own solve and
    # transpose (the driver relies on both forms agreeing); HHT setting at dt = 1e-4 s.
    # Measured 1.7e-16 (gram), 3.1e-16 (inverse_dot), 1.1e-15 (apply): round-off; each bound ~5x.
    _, track, _, op, dofs, weights = setup
    beta, gamma = 1.1**2 / 4, 0.6
    op.configure(0.9, 1.0 / (beta * 1e-8), 0.9 * gamma / (beta * 1e-4))
    rows = op.prepare(dofs, weights)
    rng = np.random.default_rng(5)
    z = rng.standard_normal(dofs.shape[0])
    b = np.zeros(op.n)
    b[: op.n_modes] = rng.standard_normal(op.n_modes)
    b[op.n_modes :] = rows.transpose(rng.standard_normal(dofs.shape[0]))[op.n_modes :]  # residual loads where the contact is
    via_solve = rows.dot(op.solve(rows.transpose(z)))
    assert np.abs(rows.gram() @ z - via_solve).max() / np.abs(via_solve).max() < 1e-15
    assert np.abs(rows.inverse_dot(b) - rows.dot(op.solve(b))).max() / np.abs(rows.dot(op.solve(b))).max() < 1.5e-15
    X = rows.gather((b, 2 * b, 3 * b))
    np.testing.assert_allclose(rows.apply(X)[:, 2], 3 * rows.dot(b), rtol=0, atol=5e-15 * np.abs(rows.dot(b)).max())


def test_window_shift_map_equals_the_shift_through_physical_dofs(setup, rng):
    # The modal block of a window shift, formed once per n as Phi^T M S_n Phi, against the direct
    # route of each vector through the physical DOFs: Phi^T M shift_cells(Phi eta). Same products in
    # another association: measured 1.1-1.2e-15 of the largest entry (seeded draw, n = -1 and 1);
    # bound 1e-13, ~100x (round-off of sums over 1272 DOFs and 330 modes).
    _, track, _, op, _, _ = setup
    s = np.concatenate([rng.standard_normal(op.n_modes) * 1e-4, rng.standard_normal(op.n_residual) * 1e-6])
    for n in (-1, 1):
        direct = op.phi.T @ (track.M @ track.shift_cells(op.phi @ s[: op.n_modes], n))
        shifted = op.shift(s, n)
        np.testing.assert_allclose(shifted[: op.n_modes], direct, rtol=0, atol=1e-13 * np.abs(direct).max())
        full = np.zeros(track.n_dof)
        full[op.rail] = s[op.n_modes :]
        np.testing.assert_array_equal(shifted[op.n_modes :], track.shift_cells(full, n)[op.rail])  # a block move: exact


def test_reduced_track_refuses_explicit_integration(setup):
    from vtiss.errors import ParameterError

    _, track, _, op, _, _ = setup
    with pytest.raises(ParameterError, match="massless"):
        op.configure(0.0, 1.0, 0.0)
    op.configure(1.0, 0.0, 0.0)


@pytest.fixture(scope="module")
def bench():
    from vtiss.timedomain.bench import run_time_benchmark

    return run_time_benchmark(repeats=1, duration=0.02, baseline_steps=10)


def test_bench_reports_the_issue_keys_and_agreement(bench):
    # Shortened benchmark (0.02 s, 10 baseline steps): structure and agreement only, no timings.
    keys = {"wall_s_per_simulated_s", "compile_s", "compile_s_cached", "wall_s_per_simulated_s_numpy", "speedup",
            "max_rel_diff_vs_baseline", "reduced_wall_s_per_simulated_s", "reduced_max_rel_err", "reduced_states",
            "baseline_wall_s_per_simulated_s", "track_kernels_us", "track_kernels_us_numpy", "reduced_track_kernels_us"}
    assert keys <= set(bench)
    assert bench["speedup"] == pytest.approx(bench["baseline_wall_s_per_simulated_s"] / bench["wall_s_per_simulated_s"], rel=1e-12)
    assert bench["max_rel_diff_vs_baseline"] < 1e-6  # the issue's bound (measured 9.6e-8, lateral forces)
    assert bench["max_rel_diff_vs_baseline"] < 4e-7  # tight: ~4x the measured 9.6e-8
    # Compiled vs NumPy exact path, all outputs: round-off of a different summation order. Forces
    # and displacements measured <= 4e-12 with numpy 2.3 / scipy 1.16; with numpy 2.4.6 / scipy
    # 1.17.1 (the NumPy path's LAPACK and sparse product) displacements 2.6e-10 (the car body's
    # longitudinal coordinate, held by the static start's 1e-9 spring), vertical forces and rail
    # 1.2-1.3e-10, lateral 4.6-8.7e-12; velocities 2.0e-8, accelerations 7.4e-9 (c_M =
    # 1/(beta dt^2) = 3.3e8 times a displacement difference). Bounds ~4x those: still 4 orders
    # below the 1e-6 the issue allows against the baseline.
    diff = bench["max_rel_diff_compiled_vs_numpy"]
    for key in ("wheel_force_lateral", "rail_lateral"):
        assert diff[key] < 4e-11
    for key in ("displacement", "wheel_force_vertical", "rail_vertical"):
        assert diff[key] < 1e-9
    assert max(diff.values()) < 1e-7
    # Reduced vs exact, same call: rms errors over the short run, measured 0.26 % wheel load,
    # 0.43 % lateral force, 0.12 % car body (the 1 s reference case: docs/performance.md).
    assert bench["reduced_max_rel_err"] < 0.015
    assert set(bench["reduced_rel_err_by_output"]) == {"wheel_load_fluctuation_rms", "lateral_force_rms",
                                                        "car_vertical_acceleration_rms", "car_lateral_acceleration_rms"}
    assert bench["reduced_states"] == bench["reduced_modes"] + bench["reduced_residual_dofs"] == 330 + 768


@pytest.mark.parametrize("argv, message", [
    (["bench", "--reduced-curve", "300,abc"], "--reduced-curve = '300,abc': give cutoffs in Hz"),
    (["bench", "--reduced-cutoff", "5"], "reduced-track cutoff = 5.0 Hz is outside the allowed range [20, 3000] Hz"),
])
def test_bench_refuses_bad_cutoffs_before_running(capsys, argv, message):
    from vtiss import cli

    assert cli.main(argv) == 2
    assert message in capsys.readouterr().err
