"""The fused fast path (one compiled loop over many steps) against the generic step-by-step path.

The generic path (driver.advance -> law -> solver -> recorder, itself compiled kernel by kernel)
is the oracle; ``fast_step.set_enabled(False)`` selects it. Differences are round-off of a
different operation order (BLAS calls from numba instead of NumPy, the weights' cubics by Horner's
rule instead of a product with the monomials, the reduced track's contact values from the Schur
solve): displacements, forces and rail outputs agree to ~1e-11 of their peaks;
velocities and accelerations carry the c_M = 1/(beta dt^2) ~ 3e8 amplification of that round-off,
the same floor as between the generic compiled path and the NumPy path (measured below in the
same test).
"""

import numpy as np
import pytest

from vtiss.irregularity import DipIrregularity
from vtiss.timedomain import fast_step, kernels, simulate
from vtiss.timedomain.bench import SPEED_KMH, _profile, _reference_track

pytestmark = pytest.mark.skipif(kernels.njit is None, reason="numba not installed")

OUTPUTS = ("displacement", "velocity", "acceleration", "wheel_force_vertical", "wheel_force_vertical_dalembert", "wheel_force_lateral",
           "rail_vertical", "rail_lateral")
#: Outputs without the c_M amplification (displacement level and the contact forces).
DIRECT = ("displacement", "wheel_force_vertical", "wheel_force_lateral", "rail_vertical", "rail_lateral")


def relative_differences(a, b) -> dict:
    """max |a - b| / max |b| per recorded output."""
    return {key: float(np.abs(getattr(a, key) - getattr(b, key)).max() / np.abs(getattr(b, key)).max()) for key in OUTPUTS}


def run(fused: bool, **kw):
    previous = fast_step.set_enabled(fused)
    try:
        return simulate(**kw)
    finally:
        fast_step.set_enabled(previous)


def numpy_floor(generic, case, run_case=None, compare=None) -> dict:
    """Round-off floor of the case: the generic compiled path against the NumPy path (VTISS_NUMBA=0);
    ``run_case`` and ``compare`` default to this module's ``run`` and ``relative_differences``."""
    run_case, compare = run_case or run, compare or relative_differences
    previous = kernels.set_compiled(False)
    try:
        return compare(generic, run_case(False, **dict(case, reduction="sparse-numpy")))
    finally:
        kernels.set_compiled(previous)


@pytest.fixture(scope="module")
def reference_case(preset):
    """The benchmark's reference case (350 km/h, TB/T 3352 seed 1, HHT, dt = 1e-4 s), 0.05 s
    after the 0.02 s warm-up: 700 steps, one window shift."""
    speed = SPEED_KMH / 3.6
    profile, wheelbase = _profile(preset, speed, 1.0)
    return dict(params=preset, speed=speed, duration=0.05, dt=1e-4, irregularity=profile, start_position=wheelbase + 1.0,
                track=_reference_track(preset, speed))


def test_fused_equals_generic_on_the_reference_case(reference_case):
    fused, generic = run(True, **reference_case), run(False, **reference_case)
    # Every step in the compiled loop: it stops before the window shift, the driver shifts the
    # state, and the loop takes the step in the shifted window.
    assert fused.metadata["fused_steps"] == 700 and fused.metadata["generic_steps"] == 0
    assert fused.metadata["fused_stops_shift"] == 1 and generic.metadata["fused_steps"] == 0
    diff = relative_differences(fused, generic)
    # Measured 2.8e-12 (displacement), 7.1e-12 (Q), 4.2e-12 (Y), 6.3e-12 (rail; 2.6 / 5.2 / 3.7 / 5.2e-12
    # with the shift step on the generic path): bound 2e-11 (~3x), inside the 1e-10.
    assert max(diff[k] for k in DIRECT) <= 2e-11, diff
    # Velocities, accelerations and the D'Alembert loads (from the accelerations): measured 3.4e-10,
    # 2.8e-9, 1.7e-9 (floor below: 3.1e-10, 1.9e-9, 1.2e-9). The independent yardstick is the generic compiled path against the NumPy path
    # (VTISS_NUMBA=0) on the same case: the same round-off amplified by c_M (1.4-2.4e-9 in the
    # benchmark). The fused path stays within 3x of that floor, output by output.
    floor = numpy_floor(generic, reference_case)
    for key in ("velocity", "acceleration", "wheel_force_vertical_dalembert"):
        assert diff[key] <= 3 * floor[key], (key, diff[key], floor[key])


def test_fused_reduced_track_equals_generic(reference_case):
    case = dict(reference_case, track_model="reduced")
    fused, generic = run(True, **case), run(False, **case)
    # 700 steps with one window shift (the reduced operator's modal shift map and its stored contact
    # force, formed when the loop stops, both on the way)
    assert fused.metadata["fused_steps"] == 700 and fused.metadata["generic_steps"] == 0 and fused.metadata["fused_stops_shift"] == 1
    diff = relative_differences(fused, generic)
    # Contact values from the Schur solve instead of row products over the modes: measured 1.7e-12
    # (displacement), 6.1e-12 (Q), 4.6e-12 (Y), 5.8e-12 (rail vertical); bound 3e-11 (~5x).
    assert max(diff[k] for k in DIRECT) <= 3e-11, diff
    # Measured 4.0e-10 (velocity), 2.8e-9 (acceleration), 1.7e-9 (D'Alembert): the exact track's
    # round-off floor above; bound 1e-8 (~3.5x).
    assert max(diff[k] for k in ("velocity", "acceleration", "wheel_force_vertical_dalembert")) <= 1e-8, diff


@pytest.mark.parametrize("integrator, options, bound", [("newmark", None, 2e-8), ("generalized-alpha", {"spectral_radius": 0.6}, 1.5e-8)])
def test_fused_other_family_members(reference_case, integrator, options, bound):
    # Newmark (alpha_f = 0: no stored internal forces) and generalized-alpha (alpha_m != 0).
    case = dict(reference_case, duration=0.01, integrator=integrator, integrator_options=options)
    fused, generic = run(True, **case), run(False, **case)
    assert fused.metadata["fused_steps"] == 300 and fused.metadata["generic_steps"] == 0
    diff = relative_differences(fused, generic)
    # Direct outputs: measured 6.0e-12 (Newmark), 6.3e-12 (generalized-alpha); bound 3e-11 (~5x).
    assert max(diff[k] for k in DIRECT) <= 3e-11, diff
    # Accelerations (the largest of the amplified ones): measured 5.9e-9 and 3.8e-9; bounds ~3.5x.
    assert max(diff[k] for k in ("velocity", "acceleration", "wheel_force_vertical_dalembert")) <= bound, diff


def test_fused_on_timoshenko_rails_equals_generic(preset):
    # Timoshenko rails: the loop must take the Timoshenko element's interpolation (not the EB
    # Hermite cubics) at the contact, as the generic path does. The rail-compliant contact that
    # simulate() takes by default on Timoshenko rails runs on the generic step, so this compares
    # the constraint law on the interpolation alone (contact_options rail_compliance=False).
    speed = SPEED_KMH / 3.6
    profile, wheelbase = _profile(preset, speed, 1.0)
    params = preset.replace(**{"track.rail_model": "timoshenko"})
    case = dict(params=params, speed=speed, duration=0.01, dt=1e-4, irregularity=profile, start_position=wheelbase + 1.0,
                track=_reference_track(params, speed), contact_options={"rail_compliance": False})
    fused, generic = run(True, **case), run(False, **case)
    assert fused.metadata["fused_steps"] == 300 and fused.metadata["generic_steps"] == 0
    diff = relative_differences(fused, generic)
    # Measured 3.0e-12 (displacement), 3.0e-12 (Q), 4.2e-12 (Y), 9.5e-12 (rail lateral); bound 3e-11
    # (~3x). Whole EB rails instead differ by 1.7e-2 in the rail vertical displacement: a loop on the
    # EB weights would fail this by far.
    assert max(diff[k] for k in DIRECT) <= 3e-11, diff


def dip_fused_and_generic(preset, small_track, run_case, **options):
    """The 5 mm dip of the contact-loss test on the fused and on the generic path: wheels lift and
    land. Checks that the loop stopped and resumed around the losses and that both paths lost and
    regained contact at the same steps; returns (case, fused, generic)."""
    dip = DipIrregularity(0.005, 2.0, 26.0, 100.0)
    case = dict(params=preset, speed=350 / 3.6, duration=0.12, dt=1e-4, irregularity=dip, start_position=21.0, track=small_track,
                integrator="newmark", **options)
    fused, generic = run_case(True, **case), run_case(False, **case)
    meta = fused.metadata
    # Measured (constraint law): 970 fused, 430 generic steps, 4 stops on a tensile force (and one
    # window shift); 1400 steps in all.
    assert meta["fused_stops_release"] >= 2 and meta["generic_steps"] > 50 and meta["fused_steps"] > 800
    assert meta["fused_steps"] + meta["generic_steps"] == 1400
    np.testing.assert_array_equal(fused.in_contact, generic.in_contact)
    assert [(c["wheel"], c["start_s"], c["duration_s"]) for c in fused.contact_losses] == \
        [(c["wheel"], c["start_s"], c["duration_s"]) for c in generic.contact_losses]
    return case, fused, generic


def test_fused_contact_loss_falls_back_and_equals_generic(preset, small_track):
    # The loop stops before every step whose constraint force turns tensile; the generic path takes
    # the steps with a wheel in the air and the landings, then the loop resumes.
    case, fused, generic = dip_fused_and_generic(preset, small_track, run)
    diff = relative_differences(fused, generic)
    # Vertical outputs: measured 1.7e-11 (displacement, Q, rail vertical); bound 5e-11 (~3x).
    assert max(diff[k] for k in ("displacement", "wheel_force_vertical", "rail_vertical")) <= 5e-11, diff
    # The dip drives no lateral motion: Y (peak 9.3 N against 112 kN vertical) and the rail's
    # lateral displacement are round-off themselves, and velocities/accelerations carry the c_M
    # amplification. Yardstick: the generic compiled path against the NumPy path on the same case
    # (measured fused/floor ratios 0.07-0.94 over the outputs with numpy 2.3; with numpy 2.4.6 /
    # scipy 1.17.1 the NumPy path's floor of Q fell to 6.9e-12 while fused-vs-generic Q is 2.2e-11,
    # inside the direct 5e-11 bound above); bound 3x the floor, or the direct bound where larger.
    floor = numpy_floor(generic, case)
    for key in OUTPUTS:
        assert diff[key] <= max(3 * floor[key], 5e-11), (key, diff[key], floor[key])


@pytest.mark.parametrize("options", [dict(integrator="zhai", dt=2e-5), dict(contact_judgement="seed")])
def test_plumbing_unsupported_runs_stay_generic(preset, small_track, options):
    # Zhai and the seed's eq-4 judgement are not in the fused loop: every step generic.
    case = dict(dict(params=preset, speed=350 / 3.6, duration=0.002, dt=1e-4, track=small_track, warmup=0.001), **options)
    meta = simulate(**case).metadata
    assert meta["fused_steps"] == 0 and meta["generic_steps"] == round(0.003 / case["dt"])
