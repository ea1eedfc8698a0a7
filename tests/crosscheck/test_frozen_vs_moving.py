"""Frozen (frequency domain) vs moving (time domain): two independent solution paths of one model.

The time domain moves the wheels over the discrete fasteners with the moving-contact terms and
integrates in time (HHT); the frequency domain holds the wheels at fixed positions and solves the
exact sparse FRF. Car-body and bogie outputs must agree (issue: within 2 % harmonic, +-1.5 dB PSD;
those stay floors, the tolerances below are 3-5x the measured agreement).
"""

import pytest

from tests.conftest import load_example
from vtiss.crosscheck import harmonic_crosscheck, psd_crosscheck
from vtiss.errors import ParameterError

SPEED = 350 / 3.6
BODY_OUTPUTS = ("car_az", "car_apitch", "bogie1_az", "bogie2_az")
# Complex-amplitude error of the car-body and bogie outputs, measured: <= 0.096 % (10 m),
# 0.040 % (20 m), 0.033 % (40 m); tolerance 0.3 %, 3x the largest.
BODY_TOLERANCE = 3e-3
# Wheel-rail force ws1_Q_left, measured 1.11 % (10 m), 0.47 % (20 m), 0.27 % (40 m): the frozen
# model lacks the parametric excitation of the discrete supports, whose sidebands grow with the
# excitation frequency. Tolerances ~3x per wavelength.
FORCE_TOLERANCE = {10.0: 3.5e-2, 20.0: 1.5e-2, 40.0: 1e-2}


@pytest.mark.slow
@pytest.mark.parametrize("wavelength", [10.0, 40.0])
def test_harmonic_steady_state_matches_frf(preset, wavelength):
    # 9.72 and 2.43 Hz (the 20 m case is the example's): well away from the wheelbase-filter
    # notches (2.5 m and 17.5 m spacings), where a relative error of a near-zero response is
    # meaningless.
    out = harmonic_crosscheck(preset, SPEED, wavelength)["outputs"]
    for name in BODY_OUTPUTS:
        assert out[name]["relative_error"] <= BODY_TOLERANCE, (name, out[name])
    assert out["ws1_Q_left"]["relative_error"] <= FORCE_TOLERANCE[wavelength]
    # The frozen FRF barely depends on where in the span the wheels are frozen (measured spread
    # <= 1.6e-4 at 10 m; tolerance 6e-4), so the agreement above is not an artefact of the
    # position average.
    assert max(out[n]["position_spread"] for n in BODY_OUTPUTS) < 6e-4


def test_wheel_force_at_25_hz_needs_the_fine_step(preset):  # 15 s
    # Why docs/campaigns/td_validation.toml runs at dt = 1e-4 s (docs/campaign.md, cause (d)): a
    # 25 Hz vertical harmonic (wavelength V / 25 Hz, 1 mm, dynamic wheel force 41 kN, below the
    # 61.7 kN static load so the contact stays closed), the moving model on the reduced track against
    # the frozen FRF. Measured power ratio: +0.015 dB at 1e-4 s (exact track +0.014 dB); +0.397 dB at
    # 6.468e-4 s, the coarsest step the dt guard allows at 350 km/h. Tolerance at 1e-4 s: 0.07 dB,
    # the 64-run campaign's interval half-width in this band (4.5x the measured); at the coarse
    # step the error must exceed that interval (it is what put the campaign's wheel force outside).
    import math

    ratios = {dt: 20 * math.log10(harmonic_crosscheck(preset, SPEED, SPEED / 25.0, outputs=("ws1_Q_left",), dt=dt,
                                                      track_model="reduced")["outputs"]["ws1_Q_left"]["ratio"])
              for dt in (1e-4, 6.468e-4)}
    assert abs(ratios[1e-4]) <= 0.07
    assert 0.25 <= ratios[6.468e-4] <= 0.55


def test_example_frozen_vs_moving():
    out = load_example("frozen_vs_moving").result["outputs"]
    for name in BODY_OUTPUTS:
        assert out[name]["relative_error"] <= BODY_TOLERANCE, (name, out[name])
    # Wheel-rail force: the frozen model lacks the parametric excitation, which sits at V/a =
    # 154 Hz, far from 4.9 Hz. Measured 0.47 %.
    assert out["ws1_Q_left"]["relative_error"] <= FORCE_TOLERANCE[20.0]


@pytest.mark.slow
def test_welch_psd_matches_frequency_domain_psd(preset):
    # 20 s over a china-hsr sample (seed 1, FFT synthesis: exact spectral amplitudes, random
    # phases), Welch segments of 4 s. Band average over 0.5-30 Hz, measured: car_az +0.22 dB,
    # bogie1_az -0.10 dB, ws1_Q_left +0.09 dB. This is sampling scatter of a finite record, not
    # a model error: a 40 s record of the same seed gave +0.03, +0.14, -0.04 dB, i.e. a
    # record-to-record spread of ~0.2 dB. Tolerances 0.7 dB (car_az) and 0.5 dB (bogie, wheel
    # force), ~3x the spread; the issue's +-1.5 dB is the floor.
    out = psd_crosscheck(preset, SPEED, duration=20.0, seed=1, segment=4.0, outputs=("car_az", "bogie1_az", "ws1_Q_left"))
    assert out["band_hz"] == [0.5, 30.0]
    tolerance_db = {"car_az": 0.7, "bogie1_az": 0.5, "ws1_Q_left": 0.5}
    for name, tol in tolerance_db.items():
        assert abs(out["outputs"][name]["band_db"]) <= tol, out["outputs"][name]
    # Wheel-rail force over the spectrum's whole validity band (0.49-48.6 Hz): the moving wheel
    # is measured 5.4 % above the frozen one (40 s: 5 %; the P2 resonance and the supports'
    # sidebands the frozen model lacks), tolerance +-2 %; what the time domain has above the
    # band (fastener passing at 154 Hz, P2): 521 N rms (40 s: 437 N, a 16 % record-to-record
    # spread), tolerance 30 %.
    q = out["outputs"]["ws1_Q_left"]
    assert q["validity_band_hz"] == pytest.approx([SPEED / 200.0, SPEED / 2.0], rel=1e-2)
    assert q["time_domain_validity_rms"] / q["frequency_domain_validity_rms"] - 1 == pytest.approx(0.054, abs=0.02)
    assert q["time_domain_above_validity_rms"] == pytest.approx(521.0, rel=0.3)
    # Most of the time-domain force fluctuation lies above 30 Hz (P2 and fastener passing).
    assert q["time_domain_total_rms"] > 2 * q["time_domain_rms"]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"wavelength": 0.0}, "wavelength = 0.0 m: must be > 0"),
        ({"wavelength": 20.0, "settle": 5.0}, r"need 0 <= run_in \(1.0 s\) < settle \(5.0 s\) < duration \(4.0 s\)"),
        ({"wavelength": 200.0, "duration": 3.0}, "fewer than 3 periods"),
        ({"wavelength": 20.0, "speed": -1.0}, "speed = -1.0 m/s: must be > 0"),
    ],
)
def test_harmonic_bad_input(preset, kwargs, message):
    kw = {"speed": SPEED, **kwargs}
    with pytest.raises(ParameterError, match=message):
        harmonic_crosscheck(preset, kw.pop("speed"), kw.pop("wavelength"), **kw)


def test_psd_bad_input(preset):
    with pytest.raises(ParameterError, match="need at least"):
        psd_crosscheck(preset, SPEED, duration=5.0)
    with pytest.raises(ParameterError, match="outside the validity"):
        psd_crosscheck(preset, SPEED, duration=30.0, band=(0.1, 30.0))


def test_cli_refuses_bad_speed(capsys):
    from vtiss.cli import main

    assert main(["crosscheck", "harmonic", "--speed", "0", "--json"]) == 2
    assert "--speed = 0.0 km/h is outside the allowed range" in capsys.readouterr().err
