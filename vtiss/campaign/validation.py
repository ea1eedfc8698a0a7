"""Time-domain Monte Carlo against the frequency domain, band by band (issue 15 item 3).

For one (speed, C_Y) a time-domain campaign holds n runs, each over its own irregularity seed,
and each run's Welch PSD. The comparison, per 1/3-octave band (:mod:`vtiss.statistics.bands`):

* **Time domain**: the band power P_r = int_band G_r df of every run r; their mean and its
  sampling interval mean +- t_{(1+c)/2, n-1} s / sqrt(n) (s the standard deviation over runs: the
  runs are independent samples, so the Student interval holds for the mean whatever the band
  power's own distribution, by the central limit theorem).
* **Frequency domain**, the same quantity: a Welch estimate is not the PSD but its average through
  the window's spectral kernel, E[G_Welch(f)] = int G(nu) K(f - nu) d nu with, for the Hann window
  of length T, K(D) = |W(D)|^2 / int w^2 dt, W(D) = T/2 sinc(D T) + T/4 [sinc(D T - 1) + sinc(D T + 1)]
  (the Fourier transform of w(t) = (1 - cos(2 pi t / T)) / 2; int w^2 dt = 3 T / 8, so int K = 1
  by Parseval). Where the PSD changes within a few 1/T, as near the car-body modes, the raw PSD
  and the Welch estimate differ by more than the sampling interval, so the frequency-domain PSD
  is passed through K before it is integrated over the band (:func:`expected_welch`). The raw band
  power is reported beside it.
* The frequency-domain band power "agrees" when it lies inside the interval; the fraction of bands
  where it does is reported, with the ratio in dB. With 19 bands (0.5-30 Hz) and a 95 % interval
  in each, a perfect model still misses at least one band with probability 1 - 0.95^19 = 62 %
  (independent bands), so "inside in every band" is also judged with Bonferroni intervals,
  per-band level 1 - (1 - c) / n_bands, which hold every band with probability >= c
  (``inside_family``).
* **Bias or chance**: the per-band counts cannot tell a small systematic error from bad luck, so
  the z-scores z_b = (reference - mean) / (s / sqrt(n)) of one output are also tested together
  against "no error" (:func:`chi_square_test`). Under that hypothesis each z_b is Student t with
  n - 1 degrees of freedom (exactly so for normal band powers, and by the central limit theorem
  otherwise), so q_b = Phi^-1(F_t(z_b)) is standard normal, and X^2 = sum_b q_b^2 over the B bands is
  chi-square with B degrees of freedom if the bands are independent (distinct frequencies of a
  stationary process are asymptotically uncorrelated in the Welch estimate; adjacent 1/3-octave
  bands share only the window's leakage, one 1/T wide). The p-value P(chi2_B >= X^2) is small
  when the reference misses by more than chance allows, in any pattern (one band far out or many a
  little). Converting through the t distribution, rather than summing z^2 directly, keeps the test
  exact for small n (E z^2 = (n-1)/(n-3), 3 % above 1 at n = 64).
"""

from __future__ import annotations

import numpy as np
import scipy.stats as stats

from vtiss.statistics.bands import band_integral, third_octave_edges


def hann_kernel(delta_hz: np.ndarray, segment_s: float) -> np.ndarray:
    """K(D), 1/Hz: the spectral window of a Hann-windowed Welch segment of length T (module docstring)."""
    x = np.asarray(delta_hz) * segment_s
    w = 0.5 * segment_s * np.sinc(x) + 0.25 * segment_s * (np.sinc(x - 1.0) + np.sinc(x + 1.0))
    return w**2 / (3.0 * segment_s / 8.0)


def expected_welch(f_ref: np.ndarray, psd_ref: np.ndarray, f_out: np.ndarray, segment_s: float, points_per_bin: int = 16) -> np.ndarray:
    """E[Welch PSD] at ``f_out`` of a process whose one-sided PSD is ``psd_ref`` on ``f_ref`` and 0 outside it.

    ``psd_ref`` (..., n_ref) is interpolated log-log onto a uniform grid of ``points_per_bin``
    points per 1/T and convolved with :func:`hann_kernel` (midpoint rule).
    """
    df = 1.0 / (segment_s * points_per_bin)
    fine = np.arange(f_ref[0] + 0.5 * df, f_ref[-1], df)
    flat = np.asarray(psd_ref, dtype=float).reshape(-1, f_ref.size)
    values = np.exp(np.stack([np.interp(np.log(fine), np.log(f_ref), np.log(np.maximum(row, 1e-300))) for row in flat]))
    kernel = hann_kernel(np.asarray(f_out)[:, None] - fine[None, :], segment_s) * df  # (n_out, n_fine)
    return (values @ kernel.T).reshape(np.shape(psd_ref)[:-1] + (np.size(f_out),))


def chi_square_test(z: np.ndarray, runs: int) -> tuple[np.ndarray, np.ndarray]:
    """(X^2, p-value), each (...,): the z-scores over the last axis against "no error" (module docstring).

    Parameters
    ----------
    z : (..., n_bands) z-scores (reference - mean) / standard error of the mean over ``runs`` runs.
    runs : number of runs (>= 2).
    """
    z = np.asarray(z, dtype=float)
    # Phi^-1(F_t(z)) through the survival functions on the upper side, so |z| ~ 10 does not round to 1.
    q = np.where(z < 0, stats.norm.ppf(stats.t.cdf(z, runs - 1)), -stats.norm.ppf(stats.t.sf(z, runs - 1)))
    statistic = np.sum(q**2, axis=-1)
    return statistic, stats.chi2.sf(statistic, z.shape[-1])


def band_comparison(f_welch, psd_runs, f_ref, psd_ref, segment_s: float, band=(0.5, 30.0), confidence: float = 0.95) -> dict:
    """Time-domain runs against the frequency-domain PSD in 1/3-octave bands (module docstring).

    Parameters
    ----------
    f_welch : (n_f,) Welch grid, Hz.
    psd_runs : (n_runs, n_outputs, n_f) Welch PSDs of the runs.
    f_ref, psd_ref : (n_ref,), (n_outputs, n_ref): the frequency-domain PSD over the spectrum's
        validity band (the synthesised irregularity has nothing outside it).
    segment_s : Welch segment, s.

    Returns
    -------
    dict of arrays (n_outputs, n_bands) — ``mean``, ``lower``, ``upper`` (time domain),
    ``frequency_domain`` (through the window), ``frequency_domain_raw``, ``inside``, ``ratio_db``
    (10 log10 mean / frequency_domain), ``lower_family``, ``upper_family``, ``inside_family``
    (Bonferroni), ``z`` ((reference - mean) / standard error) — and ``edges_hz``, ``centres_hz``, ``runs``,
    ``fraction_inside``, ``chi_square``, ``chi_square_p`` (n_outputs,; :func:`chi_square_test`).
    """
    psd_runs = np.asarray(psd_runs, dtype=float)
    n = psd_runs.shape[0]
    edges = third_octave_edges(*band)
    powers = band_integral(f_welch, psd_runs, edges)  # (n_runs, n_out, n_b)
    mean = powers.mean(axis=0)
    sem = powers.std(axis=0, ddof=1) / np.sqrt(n) if n > 1 else np.full_like(mean, np.inf)
    half = stats.t.ppf(0.5 * (1 + confidence), max(n - 1, 1)) * sem
    family = stats.t.ppf(1 - 0.5 * (1 - confidence) / (edges.size - 1), max(n - 1, 1)) * sem
    reference = band_integral(f_welch, expected_welch(f_ref, psd_ref, f_welch, segment_s), edges)
    df = 1.0 / (16 * segment_s)
    fine = np.arange(band[0], band[1] + 0.5 * df, df)
    raw = band_integral(fine, np.exp(np.stack([np.interp(np.log(fine), np.log(f_ref), np.log(row)) for row in psd_ref])), edges)
    inside = (reference >= mean - half) & (reference <= mean + half)
    inside_family = (reference >= mean - family) & (reference <= mean + family)
    z = (reference - mean) / sem
    chi_square, chi_square_p = chi_square_test(z, n) if n > 1 else (np.full(mean.shape[:-1], np.nan),) * 2
    return {"edges_hz": edges, "centres_hz": np.sqrt(edges[:-1] * edges[1:]), "runs": n, "confidence": confidence,
            "mean": mean, "lower": mean - half, "upper": mean + half, "frequency_domain": reference,
            "frequency_domain_raw": raw, "inside": inside, "ratio_db": 10 * np.log10(mean / reference),
            "fraction_inside": inside.mean(axis=-1), "lower_family": mean - family, "upper_family": mean + family,
            "inside_family": inside_family, "z": z, "chi_square": chi_square, "chi_square_p": chi_square_p}
