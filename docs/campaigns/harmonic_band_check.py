"""The validation campaign's band misses, one effect at a time, with harmonic irregularities.

At 350 km/h, for wavelengths V / f at the 1/3-octave band centres (and around the 19.3 Hz slab
passing), the moving model's steady state against the frozen FRF (vtiss.crosscheck.harmonic_crosscheck:
least-squares sinusoid after a 1 s run-in, FRF averaged over 4 frozen positions across a fastener
bay), power ratio 20 log10 |Y_td / Y_fd| in dB, under one setting:

    PYTHONPATH=. python docs/campaigns/harmonic_band_check.py TRACK DT TAG [F1,F2,...] [COMPONENTS] [--difference] [--amplitude M]

TRACK is reduced or exact, DT the step in s; writes harmonic_TAG.json (per component and
frequency: ratio_db, phase, relative error, position spread, |Y_fd|) in the current directory.
``--amplitude`` sets the harmonic's amplitude A (default 1 mm). ``--difference`` runs each case at
A / 2 and A and fits the difference: the
model is linear, so that removes what does not scale with the irregularity, i.e. the static
load's response to the slab and fastener passing (a line at V / L_cell = 19.3 Hz (L_cell = 8 x 0.629 m) that a 2 s fit
window, resolution 0.5 Hz, cannot separate from 19-20 Hz), and H_td / H_fd = 2 rho(2A) - rho(A)
with rho the complex ratio Y_td / Y_fd of one run. Keep the dynamic wheel force below the static
wheel load, or the unilateral contact constraint releases the wheel and the run is no longer
linear: at 25 Hz a 2 mm vertical harmonic (~80 kN) gives ws1_Q_left -0.55 dB against +0.015 dB at
0.5 and 1 mm. The static wheel load is 61.7 kN ((m_car + 2 m_bogie + 4 m_wheelset) g / 8) and the
frozen FRF ~6e4 N per mm at 29 Hz and 7.7e4 N per mm at 31.5 Hz, so take A <= 0.5 mm there.
docs/campaign.md: (a) reduced 6.468e-4 (the session-3 campaign), (b) exact 6.468e-4,
(c) exact 1e-4, (d) reduced 1e-4 (the campaign now). (a) - (b) is the reduced track, (b) - (c)
the step, (c) the moving-vs-frozen physics. A ratio is meaningful only where |Y_fd| is not near
zero (the cross terms, vertical -> car_ay and alignment -> car_az, are zero in the frozen model).
"""

import json
import sys
import time

import numpy as np

from vtiss.crosscheck import harmonic_crosscheck
from vtiss.params import load_preset

track_model, dt, tag = sys.argv[1], float(sys.argv[2]), sys.argv[3]
difference = "--difference" in sys.argv
amplitude = float(sys.argv[sys.argv.index("--amplitude") + 1]) if "--amplitude" in sys.argv else 1e-3
args = [a for i, a in enumerate(sys.argv) if a != "--difference" and a != "--amplitude" and sys.argv[i - 1] != "--amplitude"]
frequencies = [float(f) for f in args[4].split(",")] if len(args) > 4 else [10.0, 12.5, 16.0, 20.0, 25.0, 31.5]
components = args[5].split(",") if len(args) > 5 else ["vertical", "alignment"]
params = load_preset("huo-dai-2019")
V = 350 / 3.6
outputs = ["car_az", "car_ay", "bogie1_az", "ws1_Q_left", "ws1_Y_left"]
result = {}
for component in components:
    for f in frequencies:
        clock = time.perf_counter()
        runs = [harmonic_crosscheck(params, V, V / f, component=component, amplitude=a, outputs=outputs, dt=dt,
                                    track_model=track_model)["outputs"] for a in ((amplitude / 2, amplitude) if difference else (amplitude,))]
        entry = {}
        for o in outputs:
            rho = [d[o]["ratio"] * np.exp(1j * d[o]["phase_difference_rad"]) for d in runs]
            rho = 2 * rho[1] - rho[0] if difference else rho[0]
            entry[o] = {"ratio_db": 20 * np.log10(abs(rho)), "phase": float(np.angle(rho)), "rel": abs(rho - 1),
                        "spread": runs[0][o]["position_spread"], "fd": runs[0][o]["frequency_domain_abs"]}
        result[f"{component}:{f}"] = entry
        print(tag, component, f, f"{time.perf_counter() - clock:.1f} s",
              " ".join(f"{o} {v['ratio_db']:+.3f}" for o, v in result[f"{component}:{f}"].items()), flush=True)
with open(f"harmonic_{tag}.json", "w") as fh:
    json.dump(result, fh, indent=1)
