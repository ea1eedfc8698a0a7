"""``vtiss bench`` (time domain): the reference case against the naive re-assembling baseline.

Reference case: preset huo-dai-2019, 350 km/h, TB/T 3352 irregularity seed 1 (2-120 m), 1 s of
running, dt = 1e-4 s, every step recorded; timed as the median of ``repeats`` runs of the
default fast path. Baseline: the seed's procedure, re-assembling the global matrices and solving
them with a sparse LU every step (:mod:`vtiss.timedomain.naive`), run for ``baseline_steps``
steps and scaled per step. The agreement is measured on identical equations (Newmark average
acceleration, the seed's per-step update without convective terms, the same initial state).
"""

from __future__ import annotations

import resource
import statistics
import time

import numpy as np

from vtiss.params import load_preset

SPEED_KMH = 350.0


def _profile(params, speed, duration, seed=1):
    from vtiss.irregularity import COMPONENTS, generate_profile, get_spectrum

    wheelbase = 2 * (params.vehicle.half_bogie_spacing + params.vehicle.half_wheelbase)
    spectra = [get_spectrum("china-hsr", c) for c in COMPONENTS]
    return generate_profile(spectra, max(speed * duration + wheelbase + 5.0, 240.0), 0.25, seed=seed, band=(2.0, 120.0), method="fft"), wheelbase


def run_time_benchmark(repeats: int = 3, duration: float = 1.0, dt: float = 1e-4, baseline_steps: int = 100) -> dict:
    from vtiss.coupled import CoupledModel
    from vtiss.dofs import CONTACT_VEHICLE_DOFS
    from vtiss.irregularity import wheel_inputs
    from vtiss.timedomain import simulate
    from vtiss.timedomain.naive import naive_newmark
    from vtiss.timedomain.simulate import _moving_start, decay_length
    from vtiss.timedomain.system import CoupledSystem
    from vtiss.track import SlabTrack

    params = load_preset("huo-dai-2019")
    speed = SPEED_KMH / 3.6
    profile, wheelbase = _profile(params, speed, duration)
    start = wheelbase + 1.0
    walls = []
    result = None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        result = simulate(params, speed, duration, dt=dt, irregularity=profile, start_position=start)
        walls.append(time.perf_counter() - t0)
    fast_wall = statistics.median(walls)
    # Baseline on the same equations as a fast run with the seed's per-step update.
    track = SlabTrack(params.track, n_slabs=result.metadata["n_slabs"], slab_mesh=(4, 2))
    n = int(baseline_steps)
    model = CoupledModel(params, track, speed)
    front0 = track.rails.x_first + max(6.0, decay_length(params)) + model.length
    w = wheel_inputs(profile, speed, start + model.offsets, dt * np.arange(n + 1))
    system = CoupledSystem(params, track, speed, "sparse")
    st, _ = _moving_start(system, front0, w.displacement[0])
    sel = system.vehicle.coordinates.ell(CONTACT_VEHICLE_DOFS)
    initial = tuple(np.concatenate([getattr(st, a)[sel], getattr(st, b)]) for a, b in (("q", "s"), ("qd", "sd"), ("qdd", "sdd")))
    fast_same = simulate(params, speed, n * dt, dt=dt, irregularity=profile, start_position=start, track=track,
                         integrator="newmark", convective=False, warmup=0.0)
    t0 = time.perf_counter()
    slow = naive_newmark(model, front0, n, dt, (w.displacement, w.velocity, w.acceleration), initial=initial)
    baseline_wall = time.perf_counter() - t0
    rel = {}
    for key, fast_key in (("Q", "wheel_force_vertical"), ("Y", "wheel_force_lateral")):
        fast_values, slow_values = getattr(fast_same, fast_key)[1:], slow[key][1:]
        rel[key] = float(np.abs(fast_values - slow_values).max() / np.abs(slow_values).max())
    names = list(CONTACT_VEHICLE_DOFS)
    idx = [fast_same.dof_names.index(nm) for nm in names]
    x_fast, x_slow = fast_same.displacement[1:, idx], slow["x"][1:, : len(names)]
    rel["vehicle_displacement"] = float(np.max(np.abs(x_fast - x_slow).max(axis=0) / np.maximum(np.abs(x_slow).max(axis=0), 1e-300)))
    per_sim_s = fast_wall / duration
    baseline_per_sim_s = baseline_wall / (n * dt)
    kernels = _kernel_times(system, front0, dt)
    return {
        "case": f"huo-dai-2019, {SPEED_KMH:g} km/h, TB/T 3352 seed 1 (2-120 m), {duration:g} s, all outputs recorded, "
                f"{result.metadata['integrator']} on the exact sparse track ({result.metadata['track_dofs']} DOFs, {result.metadata['n_slabs']} slabs)",
        "dt_s": dt,
        "simulated_s": duration,
        "repeats": len(walls),
        "wall_s_runs": walls,
        "wall_s_per_simulated_s": per_sim_s,
        "baseline_wall_s_per_simulated_s": baseline_per_sim_s,
        "baseline_steps": n,
        "speedup": baseline_per_sim_s / per_sim_s,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "max_rel_diff_vs_baseline": max(rel.values()),
        "max_rel_diff_by_output": rel,
        "max_rel_diff_definition": "max over the baseline steps (after t = 0) of |fast - baseline| / max |baseline|, per output "
                                   "(vertical and lateral wheel-rail forces; each vehicle coordinate's displacement), the largest "
                                   "reported; same equations (Newmark average acceleration, the seed's per-step update)",
        "per_step_us": per_sim_s * dt * 1e6,
        "track_kernels_us": kernels,
        "track_kernels_floor_wall_s_per_simulated_s": sum(kernels.values()) * 1e-6 / dt,
        "track_kernels_note": "median standalone time of the three track operations every step needs (banded solve, one "
                              "sparse product with [M C K], gather of precomputed responses at the contact DOFs): a lower "
                              "bound for the exact track, cache-warm; inside a run they take 2-3x longer",
    }


def _kernel_times(system, front: float, dt: float, calls: int = 300) -> dict:
    """Median time (us) of the per-step track operations of the exact path, on the HHT setting."""
    from vtiss.timedomain.integrators import HHT

    system.configure(*HHT().coefficients(dt))
    rows = system.rows(front)
    op = system.op
    rng = np.random.default_rng(0)
    b = rng.standard_normal(op.n)
    out = {}
    for name, call in (("banded_solve", lambda: op.solve(b)), ("sparse_product", lambda: op.combine(b, b, b)),
                       ("contact_gather", lambda: rows.basis.inverse_dot(b))):
        times = []
        for _ in range(calls):
            t0 = time.perf_counter()
            call()
            times.append(time.perf_counter() - t0)
        out[name] = statistics.median(times) * 1e6
    return out
