"""Track reduction: exact at its expansion points, measured error elsewhere."""

import numpy as np
import pytest

from vtiss.frequency import frequency_response
from vtiss.frequency.psd import output_psd
from vtiss.frequency.reduction import measure_error, reduce_track
from vtiss.errors import ParameterError


def test_reduced_model_is_exact_at_its_expansion_points(small_reduced):
    # The static block is in the basis whole: every output is exact there for every input.
    assert small_reduced.exact_points_hz == (1e-3,)
    H0 = frequency_response(small_reduced.full, [1e-3])
    Hr0 = frequency_response(small_reduced.system, [1e-3])
    scale0 = np.abs(H0).max(axis=(1, 2))[:, None, None]
    assert np.all(np.abs(Hr0 - H0) <= 1e-8 * np.maximum(scale0, 1e-300))
    # Tangential pairs (f_k, output o_k): the dual vector of o_k makes its FRF row exact at f_k
    # (all 16 inputs); only round-off remains (1e-8 of the output's size; measured ~1e-12).
    pairs = small_reduced.exact_pairs
    assert len(pairs) >= 5
    f = np.array([p[0] for p in pairs])
    H = frequency_response(small_reduced.full, f)
    Hr = frequency_response(small_reduced.system, f)
    scale = np.abs(H).max(axis=(1, 2))
    for k, (fk, output) in enumerate(pairs):
        o = small_reduced.full.outputs.index(output)
        assert np.all(np.abs(Hr[o, :, k] - H[o, :, k]) <= 1e-8 * scale[o]), (fk, output)
    assert small_reduced.n_states <= 200


def test_reduced_model_is_a_stable_symmetric_second_order_system(small_reduced):
    # Galerkin on the symmetric coupled M, C, K keeps them symmetric and M positive definite, so
    # the reduced model is stable (eigenvalues of the first-order form in Re <= 0).
    from vtiss.frequency.statespace import first_order_form

    red = small_reduced.system
    for A in (red.M, red.C, red.K):
        assert np.abs(A - A.T).max() <= 1e-9 * np.abs(A).max()
    assert np.linalg.eigvalsh(red.M).min() > 0
    lam = np.linalg.eigvals(first_order_form(red, remove_rigid_body=False).A)
    assert lam.real.max() <= 1e-6 * np.abs(lam).max()


def test_reduced_psd_rms_matches_full_in_the_ride_band(small_reduced):
    # The PSD band of china-hsr at 350 km/h is 0.49-48.6 Hz, well inside the band where the
    # 200-state basis is accurate: measured rms differences < 1e-3. Tolerance 1 %.
    outputs = ["car_az", "car_ay", "bogie1_az", "ws1_Q_left", "ws1_Y_left", "rail_left_w_ws1"]
    full = output_psd(small_reduced.full, "china-hsr", outputs, n=200)
    red = output_psd(small_reduced.system, "china-hsr", outputs, n=200, fast=True)
    for o in outputs:
        assert red.rms[o] == pytest.approx(full.rms[o], rel=1e-2), o


def test_measure_error_reports_bands(small_reduced):
    f = np.linspace(1.0, 500.0, 40)
    e = measure_error(small_reduced, f)
    assert set(e) >= {"max_car_bogie_200hz", "max_vehicle_200hz", "max_force_500hz", "max_rail_500hz", "max", "per_output"}
    # Consistency of the report: the overall figure is the largest band figure.
    assert e["max"] == max(e["max_vehicle_200hz"], e["max_force_500hz"], e["max_rail_500hz"])
    assert e["per_output"]["car_az"] <= e["max_vehicle_200hz"]


def test_bad_budget_is_refused(small_frozen):
    with pytest.raises(ParameterError, match="max_states"):
        reduce_track(small_frozen, max_states=10)
    with pytest.raises(ParameterError, match="frequenc"):
        reduce_track(small_frozen, fmax=-1.0)


@pytest.fixture(scope="module")
def window9(preset):
    """The acceptance case: huo-dai-2019, 9-slab CRTS window, 350 km/h, and its exact FRF."""
    from vtiss.coupled import CoupledModel
    from vtiss.frequency import frozen
    from vtiss.track import SlabTrack

    track = SlabTrack(preset.track, n_slabs=9)
    full = frozen(CoupledModel(preset, track, 350 / 3.6), 0.5 * track.length + 10.0)
    f = np.linspace(0.5, 500.0, 150)
    return full, f, frequency_response(full, f)


@pytest.fixture(scope="module")
def acceptance_model(window9):
    """The default two-stage reduction of the acceptance case to 400 states."""
    from vtiss.frequency.balanced import reduce_model

    return reduce_model(window9[0], max_states=400)


@pytest.mark.slow
def test_acceptance_one_percent_at_400_states(window9, acceptance_model):
    # The acceptance: 1 % against the full sparse FRF (vehicle outputs to 200 Hz, forces
    # and rail displacements to 500 Hz) with about 400 states or fewer. Measured 0.23 % (car/bogie
    # 0.17 %, all vehicle 0.21 %, forces 0.23 %, rail 0.19 %): the balanced truncation adds
    # < 1e-4 to the intermediate's own error.
    full, f, H = window9
    assert acceptance_model.n_states <= 400
    e = measure_error(acceptance_model, f, reference=H)
    assert e["max"] <= 1e-2


@pytest.mark.slow
def test_intermediate_second_order_model_at_700_states(window9, acceptance_model):
    # The second-order (physical, symmetric M, C, K) intermediate model alone: measured 0.23 %
    # at 700 states (600: 1.3 %). Its coupled modes are what vtiss.frequency.modes labels.
    full, f, H = window9
    intermediate = acceptance_model.intermediate
    assert intermediate.n_states == 700
    e = measure_error(intermediate, f, reference=H)
    assert e["max"] <= 1e-2
