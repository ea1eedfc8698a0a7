"""Cause (f) of docs/campaign.md: does averaging the frozen model over a slab cell make it the moving one?

At 350 km/h, the frozen FRF (vertical and alignment inputs) at 16 positions of wheelset 1 over one
slab cell (vtiss.campaign.reference.reference_positions, from mid-window + 10 m as the campaign's
reference), averaged as complex numbers (what a quasi-static moving load sees at the excitation
frequency) and as power (the report's --reference-positions), in dB against the FRF of the
harmonic check (vtiss.crosscheck: mean over 4 positions across one fastener bay), i.e. on the same
scale as docs/campaigns/harmonic_band_check.py's ratios. ~2 min:

    PYTHONPATH=. python docs/campaigns/cell_average_frf.py
"""

import numpy as np

from vtiss.campaign.reference import reference_positions
from vtiss.coupled import CoupledModel
from vtiss.crosscheck import _frozen_systems
from vtiss.frequency import component_response
from vtiss.frequency.frozen import frozen
from vtiss.params import load_preset
from vtiss.track import SlabTrack

V, N = 350 / 3.6, 16
FREQUENCIES = [10, 12.5, 16, 18, 19.3, 20, 21, 22.4, 25, 27, 29.1, 31.5]
CASES = {"vertical": ["car_az", "bogie1_az", "ws1_Q_left"], "alignment": ["car_ay", "ws1_Y_left", "ws1_Q_left"]}
params = load_preset("huo-dai-2019")
track = SlabTrack(params.track, n_slabs=9)
model = CoupledModel(params, track, V)
cell = [frozen(model, float(x)) for x in reference_positions(track, 0.5 * track.length + 10.0, N)]
bay = _frozen_systems(params, V, 4)
print(f"slab cell {track.cell_length:g} m, {N} positions; dB against the bay-mean FRF of the harmonic check")
for component, outputs in CASES.items():
    h_cell = np.array([component_response(s, FREQUENCIES, component, outputs)[component] for s in cell])  # (N, n_out, n_f)
    h_bay = np.mean([component_response(s, FREQUENCIES, component, outputs)[component] for s in bay], axis=0)
    mean_db = 20 * np.log10(np.abs(h_cell.mean(axis=0)) / np.abs(h_bay))
    power_db = 10 * np.log10(np.mean(np.abs(h_cell) ** 2, axis=0) / np.abs(h_bay) ** 2)
    for i, o in enumerate(outputs):
        print(f"{component} -> {o}: complex mean", " ".join(f"{f:g}:{d:+.2f}" for f, d in zip(FREQUENCIES, mean_db[i])))
        print(f"{'':{len(component) + len(o) + 4}s}  power mean  ", " ".join(f"{f:g}:{d:+.2f}" for f, d in zip(FREQUENCIES, power_db[i])))
