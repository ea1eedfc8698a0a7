"""The frequency-domain benchmark (``vtiss bench --frequency``).

PSD of 12 outputs at 2000 frequencies for the coupled model (huo-dai-2019, 9-slab window,
china-hsr spectrum, 350 km/h), by two paths:

* reduced: :func:`vtiss.frequency.balanced.reduce_model` (dual interpolation to 700 second-order
  states, then weighted balanced truncation to <= 400 first-order states) and its modal form
  (``wall_s``, the time of the PSD itself; the one-off reduction is reported separately as
  ``reduction_wall_s``, split into its two stages);
* full sparse: one SuperLU factorisation per frequency (``full_sparse_wall_s``).

``max_rel_err_vs_full`` is the largest relative difference of the reduced PSD from the full one,
``|S_r - S| / max_f S`` per output, over the PSD band. ``details`` adds the reduced model's FRF
error on 0.5-500 Hz in the acceptance bands (vehicle outputs to 200 Hz, wheel-rail forces and rail
displacements to 500 Hz; :func:`vtiss.frequency.reduction.measure_error`), the same for the
intermediate model, and ``target_budget``: the smallest state count (a multiple of 10) at which
the balanced truncation of the same intermediate model meets ``target`` (1 %, the acceptance
figure) on the same grid, with its error.
"""

from __future__ import annotations

import time

import numpy as np

from vtiss.coupled import CoupledModel
from vtiss.frequency.frozen import frozen
from vtiss.frequency.psd import output_psd
from vtiss.frequency.balanced import INTERMEDIATE_STATES, check_budgets, reduce_model
from vtiss.frequency.reduction import measure_error

#: The benchmark's outputs (>= 10, as the issue asks): car body, bogies, forces, rail.
BENCH_OUTPUTS = (
    "car_az", "car_ay", "car_aroll", "bogie1_az", "bogie1_ay", "bogie2_az",
    "ws1_Q_left", "ws1_Q_right", "ws1_Y_left", "ws4_Q_left", "rail_left_w_ws1", "rail_left_v_ws1",
)


def frequency_benchmark(params=None, n_frequencies: int = 2000, max_states: int = 400, spectrum: str = "china-hsr",
                        speed: float = 350 / 3.6, n_slabs: int = 9, frf_points: int = 300, full: bool = True, target: float = 1e-2,
                        intermediate_states: int = INTERMEDIATE_STATES, target_step: int = 10) -> dict:
    """Run the benchmark and return the JSON dict (see the module docstring)."""
    from vtiss.params import load_preset
    from vtiss.track import SlabTrack

    check_budgets(max_states, intermediate_states)  # before the model is built
    params = params or load_preset("huo-dai-2019")
    track = SlabTrack(params.track, n_slabs=n_slabs)
    model = CoupledModel(params, track, speed)
    system = frozen(model, 0.5 * track.length + 10.0)
    t0 = time.perf_counter()
    reduced = reduce_model(system, max_states=max_states, intermediate_states=intermediate_states)
    t_reduce = time.perf_counter() - t0

    t0 = time.perf_counter()
    fast = output_psd(reduced, spectrum, BENCH_OUTPUTS, n=n_frequencies)
    wall = time.perf_counter() - t0
    out = {
        "outputs": len(BENCH_OUTPUTS),
        "frequencies": int(fast.f_hz.size),
        "wall_s": round(wall, 4),
        "full_sparse_wall_s": None,
        "states": reduced.n_states,
        "max_rel_err_vs_full": None,
    }
    intermediate = reduced.intermediate
    details = {
        "reduction_wall_s": round(t_reduce, 3),
        "method": "dual interpolation (second order) then frequency-weighted balanced truncation",
        "full_dofs": system.n_dof,
        "intermediate_states": intermediate.n_states,
        "expansion_points_hz": [round(p, 3) for p in intermediate.points_hz],
        "hankel_value_at_cut": float(reduced.hankel_values[reduced.n_states - 1] / reduced.hankel_values[0]),
        "out_of_band_weight": reduced.out_of_band_weight,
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
        keys = ("max_car_bogie_200hz", "max_vehicle_200hz", "max_force_500hz", "max_rail_500hz", "max", "max_relative_to_peak")
        details["frf_error"] = {k: frf[k] for k in keys}
        worst = sorted(frf["per_output"].items(), key=lambda kv: -kv[1])[:5]
        details["frf_error_worst_outputs"] = dict(worst)
        details["intermediate_frf_error"] = {k: v for k, v in measure_error(intermediate, f, reference=frf["reference"]).items() if k in keys}
        if target:
            # The smallest budget meeting the acceptance figure: truncate the same balancing at
            # growing sizes (its Gramians are reused) and measure each on the same grid.
            t0 = time.perf_counter()
            balancer = reduced.balancer
            found = None
            for n in range(target_step * 10, intermediate.n_states, target_step):
                candidate = balancer.truncate(n)
                if candidate is None:
                    continue
                e = measure_error(candidate, f, reference=frf["reference"])
                if e["max"] <= target:
                    found = (n, e)
                    break
            details["target_budget"] = {
                "target": target,
                "states": found[0] if found else None,
                "met": found is not None,
                "search_wall_s": round(time.perf_counter() - t0, 3),
                "frf_error": {k: found[1][k] for k in keys} if found else None,
            }
    out["details"] = details
    return out
