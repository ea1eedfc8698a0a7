"""Frozen vs moving: time-domain steady state against the frequency response, one wavelength.

Run ``python examples/frozen_vs_moving.py`` to print the comparison and write
``frozen_vs_moving.png`` (amplitude ratio time domain / FRF per output). Importing the module
computes ``result`` only (no figures).

A 20 m vertical profile harmonic (1 mm) at 350 km/h (4.86 Hz): the moving-contact simulation
(vtiss.timedomain, HHT, dt = 2e-4 s, 4 s with a 1 s run-in) against amplitude x FRF of the
frozen model (vtiss.frequency, exact sparse, mean over 4 positions across a fastener span).
"""

from __future__ import annotations

from vtiss.crosscheck import harmonic_crosscheck
from vtiss.params import load_preset

SPEED_KMH = 350.0
WAVELENGTH_M = 20.0

result = harmonic_crosscheck(load_preset("huo-dai-2019"), SPEED_KMH / 3.6, WAVELENGTH_M)


if __name__ == "__main__":
    print(f"{WAVELENGTH_M:g} m vertical harmonic at {SPEED_KMH:g} km/h ({result['frequency_hz']:.3f} Hz): time domain / FRF")
    for name, d in result["outputs"].items():
        print(f"  {name:<12} |td| {d['time_domain_abs']:.4g}  |fd| {d['frequency_domain_abs']:.4g}  "
              f"ratio {d['ratio']:.4f}  phase {d['phase_difference_rad']:+.4f} rad  complex error {100 * d['relative_error']:.2f} %")
    from pathlib import Path

    from vtiss.fileio import save_figure
    from vtiss.plot import _pyplot

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.bar(range(len(result["outputs"])), [d["ratio"] for d in result["outputs"].values()], tick_label=list(result["outputs"]))
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_ylim(0.95, 1.05), ax.set_ylabel("|time domain| / |FRF|")
    ax.set_title(f"frozen vs moving, {WAVELENGTH_M:g} m harmonic, {SPEED_KMH:g} km/h")
    fig.tight_layout()
    save_figure(fig, Path.cwd() / "frozen_vs_moving.png", dpi=120)
