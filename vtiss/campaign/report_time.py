"""The time-domain part of ``vtiss campaign report``: Monte Carlo PSD against the frequency domain.

For every (speed, C_Y) of a time-domain campaign, over its irregularity seeds:

* the frequency-domain reference (:func:`vtiss.campaign.reference.frequency_reference`): the
  frozen model on the campaign's window at that speed and C_Y on 600 log-spaced frequencies over
  the spectrum's validity band, at the campaign's position (``positions = 1``, full sparse path)
  or averaged over ``positions`` positions in one slab cell;
* the 1/3-octave comparison of :func:`vtiss.campaign.validation.band_comparison` (95 % sampling
  interval of the mean over the runs, Bonferroni intervals for "every band", and the chi-square
  test of the bands' z-scores, bias against chance), with band
  amplitudes by eq 44 (band rms, :mod:`vtiss.statistics.bands`) of both;
* the distribution of the per-run maxima (GEV) and its 99 % quantile with a bootstrap interval
  (:func:`vtiss.statistics.extremes.maxima_statistics`), when there are at least 20 runs.

Every model of ``axes.models`` gets its entries; the reference is always the linear seed-creep
frozen model at the entry's C_Y, so for a nonlinear model the comparison measures how far it is
from the linear one, and :mod:`vtiss.campaign.report_bounds` adds the seed's Fig 8: the nonlinear
PSD against the linear model's 99 % bounds over the C_Y distribution.
"""

from __future__ import annotations

import itertools

import numpy as np

from vtiss.statistics.fit import MIN_SAMPLES

def _band(spec) -> tuple:
    return spec.band_hz if spec.band_hz is not None else (0.5, 30.0)


def compare(spec, ds, confidence: float = 0.95, maxima_level: float = 0.99, bootstrap: int = 200, positions: int = 1) -> list[dict]:
    """One entry per (model, speed, C_Y) with runs: the band comparison, eq-44 band amplitudes, maxima."""
    from vtiss.campaign.reference import frequency_reference
    from vtiss.campaign.validation import band_comparison
    from vtiss.statistics.extremes import maxima_statistics

    from vtiss.campaign.spec import is_nonlinear

    f_welch = ds.frequency_hz.values
    entries = []
    for (m, model), (i, v), (j, cy) in itertools.product(enumerate(spec.models), enumerate(ds.speed_kmh.values),
                                                         enumerate(ds.creep_lateral_N.values)):
        done = ds.status.values[m, i, j] == 1
        if done.sum() < 2:
            continue
        if is_nonlinear(model):
            cy = float(ds.creep_lateral_N.values[0]) if spec.creep is None else spec.creep.location
        f_ref, psd_ref = frequency_reference(spec, v / 3.6, cy, positions)
        band = (max(_band(spec)[0], f_welch[0]), min(_band(spec)[1], f_welch[-1]))
        runs = ds.psd.values[m, i, j, done]  # (n_runs, n_out, n_f)
        cmp = band_comparison(f_welch, runs, f_ref, psd_ref, float(ds.attrs["welch_segment_s"]), band, confidence)
        per_output = {}
        for k, name in enumerate(ds.output.values.tolist()):
            maxima = ds.maximum.values[m, i, j, done, k]
            extremes = (maxima_statistics(maxima, maxima_level, bootstrap=bootstrap, seed=0).as_dict()
                        if maxima.size >= MIN_SAMPLES else f"not evaluated: {maxima.size} runs, a GEV fit needs {MIN_SAMPLES}")
            per_output[name] = {
                "unit": str(ds.unit.values[k]),
                "bands_inside": int(cmp["inside"][k].sum()), "bands_inside_family": int(cmp["inside_family"][k].sum()),
                "bands": int(cmp["centres_hz"].size),
                "centres_hz": cmp["centres_hz"].tolist(),
                "time_domain_band_amplitude": np.sqrt(cmp["mean"][k]).tolist(),
                "time_domain_band_amplitude_interval": np.sqrt(np.maximum(np.stack([cmp["lower"][k], cmp["upper"][k]], 1), 0)).tolist(),
                "frequency_domain_band_amplitude": np.sqrt(cmp["frequency_domain"][k]).tolist(),
                "frequency_domain_raw_band_amplitude": np.sqrt(cmp["frequency_domain_raw"][k]).tolist(),
                "ratio_db": cmp["ratio_db"][k].tolist(), "z": cmp["z"][k].tolist(),
                "chi_square": float(cmp["chi_square"][k]), "chi_square_dof": int(cmp["centres_hz"].size),
                "chi_square_p": float(cmp["chi_square_p"][k]),
                "time_domain_rms_mean": float(np.mean(ds.rms.values[m, i, j, done, k])),
                "frequency_domain_rms": float(np.sqrt(np.sum(cmp["frequency_domain"][k]))),
                "maxima": extremes,
            }
        entries.append({"model": model, "speed_kmh": float(v), "creep_lateral_n": float(cy), "runs": int(done.sum()),
                        "reference_positions": int(positions),
                        "band_hz": list(band), "confidence": confidence, "outputs": per_output, "_comparison": cmp,
                        "_reference": (f_ref, psd_ref), "_index": (m, i, j, done)})
    return entries


def _where(positions: int) -> str:
    return "frozen model at one position" if positions == 1 else f"frozen model averaged over {positions} positions in a slab cell"


def markdown(entries: list[dict]) -> list[str]:
    lines = []
    for e in entries:
        lines += ["", f"## Time domain ({e['model']}) vs frequency domain (linear-seed): {e['speed_kmh']:g} km/h, "
                  f"C_Y = {e['creep_lateral_n']:.4g} N, {e['runs']} runs",
                  "", f"Band amplitudes by eq 44 (band rms) in 1/3-octave bands {e['band_hz'][0]:g}-{e['band_hz'][1]:g} Hz; the "
                  f"frequency-domain value ({_where(e['reference_positions'])}) is seen through the Welch window; inside = within the {e['confidence']:.0%} sampling "
                  "interval of the time-domain mean (Bonferroni: all bands at once); X^2 = sum of the bands' z-scores squared (through the "
                  "t distribution), p = its chi-square probability if time and frequency domain agree and only sampling separates them "
                  "(p < 0.05: a real difference, not chance)."]
        for name, d in e["outputs"].items():
            lines += ["", f"**{name}**: {d['bands_inside']}/{d['bands']} bands inside the {e['confidence']:.0%} interval, "
                      f"{d['bands_inside_family']}/{d['bands']} inside the Bonferroni interval; z-scores against chance: "
                      f"X^2 = {d['chi_square']:.1f} on {d['chi_square_dof']} bands, p = {d['chi_square_p']:.2g}; rms over the band: time "
                      f"{d['time_domain_rms_mean']:.4g}, frequency {d['frequency_domain_rms']:.4g} {d['unit']}.",
                      "", f"| band centre (Hz) | time domain ({d['unit']}) | interval | frequency domain | ratio (dB) | z |", "|---|---|---|---|---|---|"]
            for c, a, (lo, hi), r, db, z in zip(d["centres_hz"], d["time_domain_band_amplitude"], d["time_domain_band_amplitude_interval"],
                                                 d["frequency_domain_band_amplitude"], d["ratio_db"], d["z"]):
                lines.append(f"| {c:.3g} | {a:.4g} | [{lo:.4g}, {hi:.4g}] | {r:.4g} | {db:+.2f} | {z:+.2f} |")
            m = d["maxima"]
            if isinstance(m, dict):
                lines += ["", f"Per-run maxima of |{name} - mean| ({m['runs']} runs, GEV c = {m['gev']['shape']:.3g}): "
                          f"{m['level']:.0%} quantile {m['quantile']:.4g} {d['unit']}, {m['confidence']:.0%} bootstrap interval "
                          f"[{m['interval'][0]:.4g}, {m['interval'][1]:.4g}]; empirical {m['empirical_quantile']:.4g}."]
            else:
                lines += ["", f"Per-run maxima: {m}."]
    return lines


def figures(spec, ds, entries: list[dict], directory) -> list[str]:
    """Per (speed, C_Y) and output: PSDs (time-domain mean and interval, frequency domain) and band ratios."""
    from scipy import stats

    from vtiss.campaign.validation import expected_welch
    from vtiss.fileio import save_figure
    from vtiss.plot import _pyplot

    plt = _pyplot()
    names = []
    f = ds.frequency_hz.values
    segment = float(ds.attrs["welch_segment_s"])
    for n_entry, e in enumerate(entries):
        m, i, j, done = e["_index"]
        cmp, (f_ref, psd_ref) = e["_comparison"], e["_reference"]
        seeds = ds.irregularity_seed.values[done]
        for k, name in enumerate(ds.output.values.tolist()):
            runs = ds.psd.values[m, i, j, done, k]
            mean, sem = runs.mean(0), runs.std(0, ddof=1) / np.sqrt(runs.shape[0])
            half = stats.t.ppf(0.975, runs.shape[0] - 1) * sem
            unit = str(ds.unit.values[k])
            fig, (ax, bx) = plt.subplots(2, 1, figsize=(8, 7), gridspec_kw={"height_ratios": [2, 1]})
            ax.fill_between(f, np.maximum(mean - half, mean * 1e-3), mean + half, color="C0", alpha=0.25, lw=0,
                            label="time domain, 95 % interval of the mean")
            ax.loglog(f, mean, "C0", lw=1.2, label=f"time domain ({e['model']}), mean of {runs.shape[0]} runs (Welch)")
            ax.loglog(f_ref, psd_ref[k], "k--", lw=1.0, label=f"frequency domain ({_where(e['reference_positions'])}, exact)")
            ax.loglog(f, expected_welch(f_ref, psd_ref[k], f, segment), "C3", lw=1.0, label="frequency domain through the Welch window")
            ax.set_xlim(f[0], f[-1])
            ax.set_xlabel("frequency (Hz)"), ax.set_ylabel(f"PSD of {name} (({unit})^2/Hz, one-sided)")
            ax.grid(True, which="both", alpha=0.3), ax.legend(fontsize=7)
            centres = cmp["centres_hz"]
            lo = 10 * np.log10(np.maximum(cmp["lower"][k], 0.1 * cmp["mean"][k]) / cmp["mean"][k])  # floor -10 dB (lower <= 0 with few runs)
            hi = 10 * np.log10(cmp["upper"][k] / cmp["mean"][k])
            bx.fill_between(centres, lo, hi, color="C0", alpha=0.25, step="mid", label="95 % interval of the time-domain mean")
            bx.plot(centres, -cmp["ratio_db"][k], "C3o-", ms=3, lw=1, label="frequency domain / time-domain mean")
            bx.axhline(0, color="0.4", lw=0.8)
            # Scaled to the data (at least +-0.5 dB), so misses of a few tenths of a dB stay visible.
            span = max(0.5, 1.25 * float(np.max(np.abs(np.concatenate([lo, hi, cmp["ratio_db"][k]])))))
            bx.set_ylim(-min(span, 10.5), span)
            bx.set_xscale("log"), bx.set_xlabel("1/3-octave band centre (Hz)"), bx.set_ylabel("band power ratio (dB)")
            bx.grid(True, which="both", alpha=0.3), bx.legend(fontsize=7)
            ax.set_title(f"{spec.name}: {name}, {e['speed_kmh']:g} km/h, C_Y {e['creep_lateral_n'] * 1e-6:.4g} MN; {spec.spectrum}, "
                         f"seeds {seeds.min()}-{seeds.max()} ({seeds.size});\nmoving model {e['model']} ({ds.attrs['track_model']} track, HHT), "
                         f"Welch {segment:g} s Hann vs frozen-position FRF", fontsize=8)
            fig.tight_layout()
            names.append(f"time_vs_frequency_{n_entry}_{name}.png")  # entry n: the order of the summary's time_vs_frequency
            save_figure(fig, directory / names[-1], dpi=110)
            plt.close(fig)
    return names
