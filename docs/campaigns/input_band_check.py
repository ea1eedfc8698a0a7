"""Cause (a) of docs/campaign.md: the irregularity input alone against its spectrum, band by band.

The campaign's own 64 samples (docs/campaigns/td_validation.toml: length, start, band 2-200 m, FFT
synthesis), evaluated along wheelset 1's path at 350 km/h over 2-20 s, Welch 6 s Hann, against the
spectrum seen through the same window, in the 19 1/3-octave bands of 0.5-30 Hz
(vtiss.campaign.validation.band_comparison). Run from a checkout:

    PYTHONPATH=. python docs/campaigns/input_band_check.py

(at a0acb54, before the band-edge fix of vtiss/irregularity/samples.py, it gives the "before" column).

Besides the four components it checks what simulate feeds the model: the rail signals at wheelset
1 and their rates (ws1_Lv = vertical + cross_level / 2, ws1_Lh = alignment + gauge / 2, and V r'),
taken through vtiss.irregularity.wheel_inputs at t = k dt exactly as vtiss.timedomain.simulate
does, against S_v + S_c / 4 (resp. S_a + S_g / 4) and (2 pi f)^2 times that. ``--dt S`` sets the
step (default: the campaign's, docs/campaigns/td_validation.toml); X^2 and p are the chi-square
test of the 19 z-scores (vtiss.campaign.validation.chi_square_test).
"""

import sys
import tomllib
from pathlib import Path

import numpy as np
from scipy import signal

from vtiss.campaign.validation import band_comparison
from vtiss.frequency.psd import log_grid, validity_band_hz
from vtiss.irregularity import COMPONENTS, generate_profile, get_spectrum, wheel_inputs
from vtiss.params import load_preset

V, T, DURATION, DISCARD = 350 / 3.6, 6.0, 20.0, 2.0
campaign_dt = tomllib.loads((Path(__file__).parent / "td_validation.toml").read_text())["time"].get("dt_s", 6.47e-4)
dt = T / np.ceil(T / (float(sys.argv[sys.argv.index("--dt") + 1]) if "--dt" in sys.argv else campaign_dt) * (1 - 1e-12))
spectra = [get_spectrum("china-hsr", c) for c in COMPONENTS]
wavelengths = spectra[0].wavelength_range
v = load_preset("huo-dai-2019").vehicle
start = 2 * (v.half_bogie_spacing + v.half_wheelbase) + 1.0  # as vtiss.campaign.timedomain
length = max(start + V * DURATION + 20.0, 1.01 * wavelengths[1] + start)
t = np.arange(int(round(DURATION / dt)) + 1) * dt
keep = t >= DISCARD - 1e-9
x = start + V * t[keep]
f_welch = np.arange(3, 181) / T
WHEEL = ("ws1_Lv", "ws1_Lh")
NAMES = COMPONENTS + WHEEL + tuple(f"{w} rate" for w in WHEEL)
runs = []
for seed in range(1, 65):
    profile = generate_profile(spectra, length, 0.25, seed=seed, band=wavelengths, method="fft")
    inputs = wheel_inputs(profile, V, [start], t)
    signals = [profile.evaluate(c, x) for c in COMPONENTS] + [inputs.signal(w)[order][keep] for order in (0, 1) for w in WHEEL]
    rows = []
    for y in signals:
        f, p = signal.welch(y - y.mean(), fs=1 / dt, window="hann", nperseg=int(round(T / dt)), detrend="constant")
        rows.append(np.interp(f_welch, f, p))
    runs.append(rows)
f_ref = log_grid(validity_band_hz(spectrum="china-hsr", speed=V), 600)
reference = np.array([s.psd(f_ref / V) / V for s in spectra])  # temporal PSD seen at speed V
rails = np.array([reference[0] + reference[2] / 4, reference[1] + reference[3] / 4])  # independent components
reference = np.concatenate([reference, rails, (2 * np.pi * f_ref) ** 2 * rails])
cmp = band_comparison(f_welch, np.array(runs), f_ref, reference, T, (0.5, 30.0))
print(f"dt = {dt:.6g} s, 64 seeds; centres (Hz):", " ".join(f"{c:.3g}" for c in cmp["centres_hz"]))
for k, c in enumerate(NAMES):
    print(f"{c:11s} {cmp['inside'][k].sum()}/19 inside, {cmp['inside_family'][k].sum()}/19 Bonferroni, "
          f"X^2 = {cmp['chi_square'][k]:.1f}, p = {cmp['chi_square_p'][k]:.2g}; dB:", " ".join(f"{r:+.2f}" for r in cmp["ratio_db"][k]))
    print(f"{'':11s} z:", " ".join(f"{z:+.1f}" for z in cmp["z"][k]))
