"""``vtiss bench`` (time domain): the reference case against the naive re-assembling baseline.

Reference case: preset huo-dai-2019, 350 km/h, TB/T 3352 irregularity seed 1 (2-120 m), 1 s of
running, dt = 1e-4 s, HHT, every step recorded; timed as the median of ``repeats`` runs of the
exact track with the compiled kernels, of the exact track on the NumPy path and of the reduced
track (:mod:`vtiss.timedomain.reduced_track`), interleaved in one call; the reduced run's rms
errors against the exact run of the same call. Baseline: the seed's procedure, re-assembling the global matrices and solving
them with a sparse LU every step (:mod:`vtiss.timedomain.naive`), run for ``baseline_steps``
steps and scaled per step. The agreement is measured on identical equations (Newmark average
acceleration, the seed's per-step update without convective terms, the same initial state).
"""

from __future__ import annotations

import os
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


#: Highest track mode of the benchmark's reduced operator, Hz (330 modes on the reference track).
REDUCED_CUTOFF_HZ = 550.0


def _reference_track(params, speed):
    """The window :func:`simulate` builds for the reference case (cyclic, default margin and mesh)."""
    import math

    from vtiss.timedomain.simulate import decay_length
    from vtiss.track import SlabTrack

    cell = params.track.fasteners_per_slab * params.track.fastener_spacing
    wheelbase = 2 * (params.vehicle.half_bogie_spacing + params.vehicle.half_wheelbase)
    margin = max(6.0, decay_length(params))
    return SlabTrack(params.track, n_slabs=int(math.ceil((wheelbase + 2 * margin + cell) / cell)), slab_mesh=(4, 2))


def run_time_benchmark(repeats: int = 3, duration: float = 1.0, dt: float = 1e-4, baseline_steps: int = 100,
                       reduced_cutoff_hz: float = REDUCED_CUTOFF_HZ, curve_cutoffs_hz=(), compile_check: bool = False) -> dict:
    """The time-domain benchmark (``vtiss bench --json``); see the module docstring.

    Timed in one call, interleaved run by run so that the machine's load affects all alike: the
    exact track with the compiled kernels, the exact track on the NumPy path (the previous fast
    path) and the reduced track; medians of ``repeats`` runs, each after a short untimed run that
    loads the compiled kernels. ``compile_check`` measures the kernels' compile time in a fresh
    process with an empty numba cache, and again in a second process with that cache.
    ``curve_cutoffs_hz``: extra reduced runs (one each) for the accuracy-cost curve.
    """
    from vtiss.coupled import CoupledModel
    from vtiss.dofs import CONTACT_VEHICLE_DOFS
    from vtiss.irregularity import wheel_inputs
    from vtiss.timedomain import simulate
    from vtiss.timedomain.naive import naive_newmark
    from vtiss.timedomain.simulate import _moving_start, decay_length
    from vtiss.timedomain.system import CoupledSystem

    params = load_preset("huo-dai-2019")
    speed = SPEED_KMH / 3.6
    profile, wheelbase = _profile(params, speed, duration)
    start = wheelbase + 1.0
    track = _reference_track(params, speed)
    compile_times = _compile_times() if compile_check else {"compile_s": None, "compile_s_cached": None, "compile_cpu_s": None,
                                                             "compile_cpu_s_cached": None}

    from vtiss.timedomain import fast_step, kernels

    cpu = {"exact": [], "numpy": [], "reduced": [], "generic": []}
    loads = []

    def run(reduction, system=None, length=duration, fused=True, label=None):
        # The previous NumPy fast path: neither the track's nor the step's compiled kernels.
        previous = kernels.compiled()
        kernels.set_compiled(previous and reduction != "sparse-numpy")
        fused_before = fast_step.set_enabled(fused)
        try:
            t0, c0 = time.perf_counter(), time.process_time()
            out = simulate(params, speed, length, dt=dt, irregularity=profile, start_position=start, track=track, reduction=reduction,
                           system=system)
            if label is not None:
                cpu[label].append(time.process_time() - c0)
                loads.append(os.getloadavg()[0])
            return out, time.perf_counter() - t0
        finally:
            kernels.set_compiled(previous)
            fast_step.set_enabled(fused_before)

    # Load (or compile) the kernels of both paths, untimed: the fused loop and the generic step it
    # falls back to (window shift, contact changes).
    run("sparse", length=20 * dt)
    run("sparse", length=20 * dt, fused=False)
    t0 = time.perf_counter()
    reduced_system = CoupledSystem(params, track, speed, "reduced", reduced_cutoff_hz)
    reduced_build = time.perf_counter() - t0
    # The reduced track's own kernels too, through a window shift (one every ~520 steps here): the
    # loop's reduced-track specialisation and the operator's row kernels load on first use (~1 s;
    # the first timed reduced run was an outlier: 1.83 against 1.02 and 0.99 s per simulated second),
    # and the operator forms its configured matrices and its shift map once, as the exact track's
    # factor is formed with the system.
    run("reduced", reduced_system, length=0.06)
    walls = {"exact": [], "numpy": [], "reduced": [], "generic": []}
    for _ in range(max(1, repeats)):
        result, wall = run("sparse", label="exact")
        walls["exact"].append(wall)
        numpy_result, wall = run("sparse-numpy", label="numpy")
        walls["numpy"].append(wall)
        reduced_result, wall = run("reduced", reduced_system, label="reduced")
        walls["reduced"].append(wall)
        generic_result, wall = run("sparse", fused=False, label="generic")
        walls["generic"].append(wall)
    fast_wall = statistics.median(walls["exact"])
    reduced_errors = reduced_rel_errors(result, reduced_result)
    # Baseline on the same equations as a fast run with the seed's per-step update.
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
    kernel_times = _kernel_times(system, front0, dt)
    reduced_kernels = _kernel_times(reduced_system, front0, dt)
    numpy_kernels = _kernel_times(CoupledSystem(params, track, speed, "sparse-numpy"), front0, dt)
    op = reduced_system.op
    curve = [_curve_point(params, track, speed, cutoff, run, result, duration) for cutoff in curve_cutoffs_hz]
    return {
        "case": f"huo-dai-2019, {SPEED_KMH:g} km/h, TB/T 3352 seed 1 (2-120 m), {duration:g} s, all outputs recorded, "
                f"{result.metadata['integrator']} on the exact sparse track ({result.metadata['track_dofs']} DOFs, {result.metadata['n_slabs']} slabs)",
        "dt_s": dt,
        "simulated_s": duration,
        "repeats": len(walls["exact"]),
        "wall_s_runs": walls["exact"],
        "wall_s_per_simulated_s": per_sim_s,
        "wall_s_per_simulated_s_numpy": statistics.median(walls["numpy"]) / duration,
        "wall_s_runs_numpy": walls["numpy"],
        "compiled_speedup_vs_numpy": statistics.median(walls["numpy"]) / fast_wall,
        "wall_s_per_simulated_s_generic": statistics.median(walls["generic"]) / duration,
        "wall_s_runs_generic": walls["generic"],
        "cpu_s_per_simulated_s": {k: statistics.median(v) / duration for k, v in cpu.items()},
        "load_average_1min": loads,
        "load_note": "os.getloadavg()[0] after each timed run (exact, numpy, reduced, generic per repeat) on the shared 2-core machine; "
                     "cpu_s_per_simulated_s (process time) is less affected by the load than the wall figures",
        "fused_steps": int(result.metadata["fused_steps"]),
        "generic_steps": int(result.metadata["generic_steps"]),
        "max_rel_diff_fused_vs_generic": compiled_vs_numpy(result, generic_result),
        "max_rel_diff_compiled_vs_numpy": compiled_vs_numpy(result, numpy_result),
        **compile_times,
        "baseline_wall_s_per_simulated_s": baseline_per_sim_s,
        "baseline_steps": n,
        "speedup": baseline_per_sim_s / per_sim_s,
        "speedup_numpy": baseline_per_sim_s * duration / statistics.median(walls["numpy"]),
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "max_rel_diff_vs_baseline": max(rel.values()),
        "max_rel_diff_by_output": rel,
        "max_rel_diff_definition": "max over the baseline steps (after t = 0) of |fast - baseline| / max |baseline|, per output "
                                   "(vertical and lateral wheel-rail forces; each vehicle coordinate's displacement), the largest "
                                   "reported; same equations (Newmark average acceleration, the seed's per-step update)",
        "per_step_us": per_sim_s * dt * 1e6,
        "track_kernels_us": kernel_times,
        "track_kernels_us_numpy": numpy_kernels,
        "track_kernels_floor_wall_s_per_simulated_s": sum(kernel_times.values()) * 1e-6 / dt,
        "track_kernels_note": "median standalone time of the track operations of one exact step (solve, M a + C b + K c, "
                              "contact compliance block, row products with the track's inverse, gathers), compiled and "
                              "NumPy; a lower bound for the track's share of a step, cache-warm",
        "reduced_wall_s_per_simulated_s": statistics.median(walls["reduced"]) / duration,
        "reduced_wall_s_runs": walls["reduced"],
        "reduced_per_step_us": statistics.median(walls["reduced"]) / duration * dt * 1e6,
        "reduced_wall_includes": "the whole simulate() call on the prebuilt reduced system (system=...; its modes, residual "
                                 "flexibility and configured matrices are built once, reduced_build_s and the untimed warm-up "
                                 "run): the wheel inputs, the moving start, 0.02 s of warm-up steps, 1 s of steps (fused loop, "
                                 "and the generic window-shift steps), recording every step and the result's assembly",
        "reduced_max_rel_err": max(reduced_errors.values()),
        "reduced_rel_err_by_output": reduced_errors,
        "reduced_rel_err_definition": "|rms(reduced) - rms(exact)| / rms(exact), same call and case, for the wheel-load fluctuation "
                                      "(each wheel, about its mean), the lateral wheel-rail force (each wheel) and the car-body "
                                      "vertical and lateral acceleration; the largest reported",
        "reduced_states": int(op.n_modes + op.n_residual),
        "reduced_modes": int(op.n_modes),
        "reduced_residual_dofs": int(op.n_residual),
        "reduced_cutoff_hz": float(op.cutoff_hz),
        "reduced_build_s": reduced_build,
        "reduced_track_kernels_us": reduced_kernels,
        "reduced_accuracy_cost": curve,
    }


def reduced_rel_errors(exact, reduced) -> dict:
    """Largest relative error in rms, per output group, of a reduced-track run against the exact one."""
    def rms(result):
        Q, Y = result.wheel_force_vertical, result.wheel_force_lateral
        acc = result.acceleration
        return {
            "wheel_load_fluctuation_rms": (Q - Q.mean(axis=0)).std(axis=0).ravel(),
            "lateral_force_rms": np.sqrt((Y**2).mean(axis=0)).ravel(),
            "car_vertical_acceleration_rms": np.array([acc[:, result.dof_names.index("car_z")].std()]),
            "car_lateral_acceleration_rms": np.array([acc[:, result.dof_names.index("car_y")].std()]),
        }

    e, r = rms(exact), rms(reduced)
    return {k: float(np.max(np.abs(r[k] - e[k]) / e[k])) for k in e}


def compiled_vs_numpy(compiled, numpy_result) -> dict:
    """max |compiled - numpy| / max |numpy| per output array (all recorded outputs)."""
    out = {}
    for key in ("displacement", "velocity", "acceleration", "wheel_force_vertical", "wheel_force_vertical_dalembert",
                "wheel_force_lateral", "rail_vertical", "rail_lateral"):
        a, b = getattr(compiled, key), getattr(numpy_result, key)
        out[key] = float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))
    return out


def _curve_point(params, track, speed, cutoff_hz, run, exact, duration) -> dict:
    from vtiss.timedomain.system import CoupledSystem

    system = CoupledSystem(params, track, speed, "reduced", cutoff_hz)
    reduced, wall = run("reduced", system)
    errors = reduced_rel_errors(exact, reduced)
    return {"cutoff_hz": float(cutoff_hz), "states": int(system.op.n_modes + system.op.n_residual), "modes": int(system.op.n_modes),
            "wall_s_per_simulated_s": wall / duration, "max_rel_err": max(errors.values()), "rel_err_by_output": errors}


_COMPILE_PROBE = """
import json, time
import vtiss.timedomain.bench as bench
print(json.dumps(bench._compile_probe()))
"""


def _compile_probe() -> dict:
    """In a fresh process: the first short run minus a second identical one (compile or cache-load
    time), wall and process time, s."""
    import vtiss.irregularity  # noqa: F401  (imports are not compile time)
    from vtiss.timedomain import simulate
    from vtiss.timedomain.system import CoupledSystem

    params = load_preset("huo-dai-2019")
    speed = SPEED_KMH / 3.6
    track = _reference_track(params, speed)
    from vtiss.timedomain import fast_step

    walls, cpus = [], []
    for _ in range(2):
        wall = cpu = 0.0
        for fused in (True, False):  # the fused loop, and the generic step it falls back to
            previous = fast_step.set_enabled(fused)
            system = CoupledSystem(params, track, speed, "sparse")
            t0, c0 = time.perf_counter(), time.process_time()
            simulate(params, speed, 2e-3, dt=1e-4, track=track, system=system, warmup=1e-3)
            wall, cpu = wall + time.perf_counter() - t0, cpu + time.process_time() - c0
            fast_step.set_enabled(previous)
        walls.append(wall)
        cpus.append(cpu)
    return {"wall": walls[0] - walls[1], "cpu": cpus[0] - cpus[1]}


def _compile_times() -> dict:
    """Compile time of the kernels in a fresh process with an empty numba cache, then with that cache."""
    import json
    import os
    import subprocess
    import sys
    import tempfile

    out = {}
    with tempfile.TemporaryDirectory(prefix="vtiss-numba-cache-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for key in ("compile_s", "compile_s_cached"):
            done = subprocess.run([sys.executable, "-c", _COMPILE_PROBE], env=env, capture_output=True, text=True, check=True)
            probe = json.loads(done.stdout.strip().splitlines()[-1])
            out[key], out[key.replace("compile_s", "compile_cpu_s")] = float(probe["wall"]), float(probe["cpu"])
    return out


def _kernel_times(system, front: float, dt: float, calls: int = 300) -> dict:
    """Median time (us) of each per-step track operation of ``system``'s operator, on the HHT setting."""
    from vtiss.timedomain.integrators import HHT

    system.configure(*HHT().coefficients(dt))
    rows = system.rows(front)
    op = system.op
    rng = np.random.default_rng(0)
    b = rng.standard_normal(op.n)
    z = rng.standard_normal(rows.combination.shape[1])
    basis = rows.basis
    out = {}
    for name, call in (("solve", lambda: op.solve(b)), ("combine", lambda: op.combine(b, b, b)),
                       ("contact_inverse_dot", lambda: basis.inverse_dot(b)), ("contact_gram", basis.gram),
                       ("contact_transpose", lambda: basis.transpose(z)), ("contact_gather", lambda: basis.apply(basis.gather((b, b, b)))),
                       ("contact_dot", lambda: basis.dot(b))):
        call()
        times = []
        for _ in range(calls):
            t0 = time.perf_counter()
            call()
            times.append(time.perf_counter() - t0)
        out[name] = statistics.median(times) * 1e6
    return out
