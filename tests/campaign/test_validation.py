"""Time-domain Monte Carlo vs frequency domain in 1/3-octave bands, on a process with a known PSD."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.signal as signal

from vtiss.campaign.validation import band_comparison, hann_kernel

FS, RUN_S, RUNS, SEGMENT_S = 100.0, 18.0, 64, 6.0  # the validation campaign's 64 runs, 18 s kept, 6 s segments
F0, ZETA = 1.2, 0.06  # a car-body-like mode: half-power width 0.14 Hz, below the Welch resolution 1/6 Hz


def psd(f):
    """One-sided PSD of the synthetic process (a damped resonance), zero outside 0.46-45 Hz like the spectrum's validity."""
    return np.where((f >= 0.46) & (f <= 45.0), 1.0 / ((F0**2 - f**2) ** 2 + (2 * ZETA * F0 * f) ** 2), 0.0)


@pytest.fixture(scope="module")
def runs():
    # Gaussian process by FFT synthesis with E|Y_k|^2 = G(f_k) fs n / 2, so that the periodogram's
    # expectation is G: one long record cut into 64 runs (correlation time ~2 s << 18 s).
    n = int(RUNS * RUN_S * FS)
    f = np.fft.rfftfreq(n, 1 / FS)
    rng = np.random.default_rng(5)
    y = np.fft.irfft(np.sqrt(psd(f) * FS * n / 2) * (rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size)) / np.sqrt(2), n)
    fw, p = signal.welch(y.reshape(RUNS, -1), fs=FS, window="hann", nperseg=int(SEGMENT_S * FS), detrend="constant", axis=-1)
    keep = (fw >= 0.5 - 1e-9) & (fw <= 30.0 + 1e-9)
    return fw[keep], p[:, None, keep]


def test_hann_kernel_has_unit_area():
    # Parseval: int K = int w^2 / int w^2 = 1; midpoint sum over +-20 Hz (the tails decay as D^-6): measured 5e-13.
    d = np.linspace(-20, 20, 400001)
    assert np.trapezoid(hann_kernel(d, SEGMENT_S), d) == pytest.approx(1.0, abs=1e-9)


def test_known_psd_lies_in_the_sampling_intervals(runs):
    f_ref = np.geomspace(0.46, 45.0, 800)
    out = band_comparison(*runs, f_ref, psd(f_ref)[None, :], SEGMENT_S)
    # With the Welch window's kernel applied to the known PSD: 18 of 19 bands inside the 95 %
    # intervals (measured; 1 miss is the expected 0.95 x 19 = 18.05) and all 19 inside the
    # Bonferroni (family-wise 95 %) intervals.
    assert out["runs"] == RUNS and out["centres_hz"].size == 19
    assert out["fraction_inside"][0] >= 17 / 19
    assert out["inside_family"].all()
    # The raw PSD integrated over the band is not what a 6 s Welch estimate measures next to the
    # mode: the window leaks the peak's power into the 1.58 Hz band, whose mean is 2.5 dB above the
    # raw band power (measured), far outside the interval, while the windowed reference is inside.
    k = int(np.argmin(np.abs(out["centres_hz"] - 1.58)))
    assert out["frequency_domain_raw"][0, k] < out["lower_family"][0, k]
    assert 10 * np.log10(out["mean"][0, k] / out["frequency_domain_raw"][0, k]) > 1.5
    assert out["inside"][0, k]


def test_a_wrong_psd_is_outside(runs):
    # 30 % more power (+1.1 dB): the 64-run intervals are narrower than that above ~2 Hz;
    # measured 0 of 19 bands inside.
    f_ref = np.geomspace(0.46, 45.0, 800)
    out = band_comparison(*runs, f_ref, 1.3 * psd(f_ref)[None, :], SEGMENT_S)
    assert out["fraction_inside"][0] <= 2 / 19


def test_chi_square_test_holds_its_level_under_no_error():
    # Reference: the nominal level itself. 4000 synthetic campaigns of 64 runs x 19 bands whose band
    # powers are normal with the reference's mean (no error, only sampling): the fraction with
    # p < 0.05 must be 0.05 and with p < 0.5 must be 0.5. Binomial standard error over 4000 trials:
    # 0.0034 at 0.05, 0.0079 at 0.5; tolerance 3.5 of them. Measured (seed 7): 0.0478 and 0.4985.
    # Summing z^2 directly on chi2(19) is biased (z is t with 63 dof, E z^2 = 63/61): 0.064 measured.
    from vtiss.campaign.validation import chi_square_test

    rng = np.random.default_rng(7)
    powers = 10.0 + rng.standard_normal((4000, RUNS, 19))
    z = (10.0 - powers.mean(axis=1)) / (powers.std(axis=1, ddof=1) / np.sqrt(RUNS))
    statistic, p = chi_square_test(z, RUNS)
    assert statistic.shape == p.shape == (4000,)
    assert np.mean(p < 0.05) == pytest.approx(0.05, abs=3.5 * 0.0034)
    assert np.mean(p < 0.5) == pytest.approx(0.5, abs=3.5 * 0.0079)
    # Closed form for one trial: all z = 0 gives q = 0, X^2 = 0, p = 1.
    assert chi_square_test(np.zeros(19), RUNS)[1] == pytest.approx(1.0, abs=1e-12)


def test_chi_square_separates_chance_from_bias(runs):
    f_ref = np.geomspace(0.46, 45.0, 800)
    right = band_comparison(*runs, f_ref, psd(f_ref)[None, :], SEGMENT_S)
    wrong = band_comparison(*runs, f_ref, 1.05 * psd(f_ref)[None, :], SEGMENT_S)
    # The known PSD: its one 95 % miss (18/19 inside) is chance: X^2 = 17.3 on 19 bands, p = 0.57
    # (measured); the threshold 0.05 is the test's level. 5 % more power (+0.21 dB, the size of
    # the validation campaign's misses) is a bias: 14/19 inside, 16/19 Bonferroni, but X^2 = 83.5,
    # p = 4.6e-10 (measured), far below the 1e-6 asserted.
    assert right["chi_square_p"][0] > 0.05
    assert wrong["chi_square_p"][0] < 1e-6
