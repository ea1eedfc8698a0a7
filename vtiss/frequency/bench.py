"""The frequency-domain benchmark (``vtiss bench --frequency``).

PSD of 12 outputs at 2000 frequencies for the coupled model (huo-dai-2019, 9-slab window,
china-hsr spectrum, 350 km/h), by two paths:

* reduced: :func:`vtiss.frequency.reduction.reduce_track` (<= 400 states) and the modal
  first-order form (``wall_s``, the time of the PSD itself; the one-off reduction is reported
  separately as ``reduction_wall_s``);
* full sparse: one SuperLU factorisation per frequency (``full_sparse_wall_s``).

``max_rel_err_vs_full`` is the largest relative difference of the reduced PSD from the full one,
``|S_r - S| / max_f S`` per output, over the PSD band. ``details`` adds the reduction's FRF error
on 0.5-500 Hz in the acceptance bands (vehicle outputs to 200 Hz, wheel-rail forces and rail
displacements to 500 Hz; :func:`vtiss.frequency.reduction.measure_error`), the expansion points
and the state count, and ``target_budget``: the state count the same reduction needs for an FRF
error <= ``target`` (1 %, the acceptance figure), found by letting the greedy run until its grid
estimate is below 0.8 ``target`` (under a ``target_max_states`` cap) and measured on the same
0.5-500 Hz grid (``met`` says whether the measured error is within ``target``).
"""

from __future__ import annotations

import time

import numpy as np

from vtiss.coupled import CoupledModel
from vtiss.frequency.frozen import frozen
from vtiss.frequency.psd import output_psd
from vtiss.frequency.reduction import measure_error, reduce_track

#: The benchmark's outputs (>= 10, as the issue asks): car body, bogies, forces, rail.
BENCH_OUTPUTS = (
    "car_az", "car_ay", "car_aroll", "bogie1_az", "bogie1_ay", "bogie2_az",
    "ws1_Q_left", "ws1_Q_right", "ws1_Y_left", "ws4_Q_left", "rail_left_w_ws1", "rail_left_v_ws1",
)


def frequency_benchmark(params=None, n_frequencies: int = 2000, max_states: int = 400, spectrum: str = "china-hsr", deflation: float = 1e-8,
                        speed: float = 350 / 3.6, n_slabs: int = 9, frf_points: int = 300, full: bool = True, target: float = 1e-2,
                        target_max_states: int = 800) -> dict:
    """Run the benchmark and return the JSON dict (see the module docstring)."""
    from vtiss.params import load_preset
    from vtiss.track import SlabTrack

    params = params or load_preset("huo-dai-2019")
    track = SlabTrack(params.track, n_slabs=n_slabs)
    model = CoupledModel(params, track, speed)
    system = frozen(model, 0.5 * track.length + 10.0)
    t0 = time.perf_counter()
    reduced = reduce_track(system, fmax=500.0, max_states=max_states, deflation=deflation)
    t_reduce = time.perf_counter() - t0

    t0 = time.perf_counter()
    fast = output_psd(reduced.system, spectrum, BENCH_OUTPUTS, n=n_frequencies, fast=True)
    wall = time.perf_counter() - t0
    out = {
        "outputs": len(BENCH_OUTPUTS),
        "frequencies": int(fast.f_hz.size),
        "wall_s": round(wall, 4),
        "full_sparse_wall_s": None,
        "states": reduced.n_states,
        "max_rel_err_vs_full": None,
    }
    details = {
        "reduction_wall_s": round(t_reduce, 3),
        "full_dofs": system.n_dof,
        "expansion_points_hz": [round(p, 3) for p in reduced.points_hz],
        "selection_residual": reduced.residual,
        "band_hz": list(fast.band_hz),
        "spectrum": spectrum,
        "speed_kmh": speed * 3.6,
    }
    if full:
        t0 = time.perf_counter()
        exact = output_psd(system, spectrum, BENCH_OUTPUTS, n=n_frequencies)
        out["full_sparse_wall_s"] = round(time.perf_counter() - t0, 3)
        err = max(float(np.max(np.abs(fast.psd[o] - exact.psd[o])) / np.max(exact.psd[o])) for o in BENCH_OUTPUTS)
        out["max_rel_err_vs_full"] = err
        details["rms_reduced"] = {o: fast.rms[o] for o in BENCH_OUTPUTS}
        details["rms_full"] = {o: exact.rms[o] for o in BENCH_OUTPUTS}
        f = np.linspace(0.5, 500.0, frf_points)
        frf = measure_error(reduced, f)
        details["frf_error"] = {k: frf[k] for k in ("max_car_bogie_200hz", "max_vehicle_200hz", "max_force_500hz", "max_rail_500hz", "max", "max_relative_to_peak")}
        worst = sorted(frf["per_output"].items(), key=lambda kv: -kv[1])[:5]
        details["frf_error_worst_outputs"] = dict(worst)
        if target:
            # The budget the acceptance figure needs: run the greedy until its grid estimate is
            # below 0.8 target (margin for the denser check grid), then measure.
            t0 = time.perf_counter()
            big = reduce_track(system, fmax=500.0, max_states=target_max_states, deflation=deflation, tolerance=0.8 * target)
            t_big = time.perf_counter() - t0
            e_big = measure_error(big, f, reference=frf["reference"])
            details["target_budget"] = {
                "target": target,
                "states": big.n_states,
                "met": bool(e_big["max"] <= target),
                "reduction_wall_s": round(t_big, 3),
                "frf_error": {k: e_big[k] for k in ("max_car_bogie_200hz", "max_vehicle_200hz", "max_force_500hz", "max_rail_500hz", "max", "max_relative_to_peak")},
            }
    out["details"] = details
    return out
