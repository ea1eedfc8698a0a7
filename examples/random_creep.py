"""PSD bounds over a random lateral creep coefficient (seed Section 4.2, Fig. 8 analogue).

Run ``python examples/random_creep.py`` to print the rms bounds and write
``random_creep_psd.png`` (rail lateral displacement and wheel-rail lateral force, nominal PSD
and the band holding 99 % of the probability at each frequency). Importing the module computes
``result`` only (no figures).

Model: huo-dai-2019 preset, 9-slab CRTS window, 350 km/h, china-hsr spectrum, all four
components. C_Y ~ t location-scale (seed eq 41) with location = the preset's creep_lateral
(9.66e6 N), scale 10 % of it and shape 5. **The scale and shape are illustrative**: the seed's
fitted values (its Fig. 7) are not legible in our copy; with them, pass
``--creep-lateral-scale`` and ``--creep-lateral-shape`` to ``vtiss psd``.
"""

from __future__ import annotations

import numpy as np

from vtiss.frequency.random_creep import CreepDistribution, creep_psd_bounds, reduced_creep_family
from vtiss.params import load_preset
from vtiss.track import SlabTrack

SPEED_KMH = 350.0
OUTPUTS = ["rail_left_v_ws1", "ws1_Y_left", "car_ay", "bogie1_ay"]
SCALE_FRACTION, SHAPE = 0.10, 5.0  # illustrative (see the module docstring)
LOW_BAND_HZ = 16.5  # the seed's conclusion (3): C_Y enlarges the responses over 0-16.5 Hz


def compute(nodes: int = 21, n: int = 300) -> dict:
    params = load_preset("huo-dai-2019")
    track = SlabTrack(params.track, n_slabs=9)
    mu = params.contact.creep_lateral
    distribution = CreepDistribution(mu, SCALE_FRACTION * mu, SHAPE)
    family = reduced_creep_family(params, track, SPEED_KMH / 3.6, 0.5 * track.length + 10.0, distribution)
    bounds = creep_psd_bounds(family, distribution, "china-hsr", OUTPUTS, nodes=nodes, n=n)
    low = bounds.f_hz <= LOW_BAND_HZ
    # Does a larger C_Y enlarge the low-frequency response (the seed's claim)? Ratio of the
    # PSD integrals over 0-16.5 Hz at the highest and the lowest represented C_Y.
    def low_band_power(creep):
        S = family.psd(creep, "china-hsr", OUTPUTS, bounds.f_hz)
        return np.trapezoid(S[:, low], bounds.f_hz[low], axis=1)

    ratio = low_band_power(bounds.creep_nodes[-1]) / low_band_power(bounds.creep_nodes[0])
    return {
        "distribution": distribution,
        "creep_range_n": (float(bounds.creep_nodes[0]), float(bounds.creep_nodes[-1])),
        "reduced_states": family.n_states,
        "bounds": bounds,
        "rms": {o: (bounds.rms_lower[o], bounds.rms_nominal[o], bounds.rms_upper[o]) for o in OUTPUTS},
        "low_band_power_ratio_high_vs_low_creep": dict(zip(OUTPUTS, ratio.tolist())),
    }


result = compute()


if __name__ == "__main__":
    from vtiss.fileio import save_figure
    from vtiss.plot import _pyplot

    b = result["bounds"]
    lo, hi = result["creep_range_n"]
    print(f"C_Y represented from {lo:.4g} to {hi:.4g} N ({result['reduced_states']}-state reduced model)")
    for o, (r_lo, r_nom, r_hi) in result["rms"].items():
        print(f"{o:<18} rms {r_nom:.4g} {b.units[o]}; 99 % band [{r_lo:.4g}, {r_hi:.4g}]; "
              f"0-{LOW_BAND_HZ} Hz power ratio (high/low C_Y) {result['low_band_power_ratio_high_vs_low_creep'][o]:.3f}")
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, o in zip(axes, OUTPUTS[:2]):
        ax.fill_between(b.f_hz, b.lower[o], b.upper[o], alpha=0.3, lw=0, label="99 % band over C_Y")
        ax.loglog(b.f_hz, b.nominal[o], label="C_Y = location")
        ax.set_xlabel("frequency (Hz)"), ax.set_ylabel(f"PSD ({b.units[o]}^2/Hz)"), ax.set_title(o)
        ax.grid(True, which="both", alpha=0.3), ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, "random_creep_psd.png", dpi=120)
    print("wrote random_creep_psd.png")
