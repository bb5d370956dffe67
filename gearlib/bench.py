"""Benchmark of the integration engines (``make bench``, ``python -m gearlib bench --json [--quick]``).

Measured in one run, on the same machine state, so the ratios are meaningful (medians of interleaved
repetitions; ``--quick`` takes fewer repetitions of the same diagrams):

(a) the peer baselines on trajectories of the paper's light-load Omega sweep (``BENCH_OMEGAS``: no impact,
    single-sided P2, P5): scipy ``solve_ivp`` RK45 at rtol 1e-6 over whole trajectories (``baselines.rk45``)
    with its time per trajectory-period, and the error of its Poincare points, of the uniform RK4
    (``baselines.plain_rk4``, 256 steps per period) and of the fast engine against a tight reference
    (``simulate`` with the reference method: DOP853, rtol 1e-10, segmented at every jump and kink);
(b) the wall time of a 1000-point Omega sweep (light load, 0.05 <= Omega <= 2.2, 500 transient + 200
    recorded mesh periods, 256 steps per period; the whole ``sweep()`` call, compilation excluded;
    ``sweep_1000_integration_s`` is the integration alone), and in the same repetitions the uniform RK4
    baseline on the same diagram (``plain_rk4_1000_s``) and ``sweep(transient="auto")`` on the light- and
    heavy-load diagrams (``auto_speedup_*`` = fixed / auto time, ``auto_labels_equal_*`` = points with the
    same ``analysis.sweep_labels`` label and impact state as the fixed transient);
(c) ratios: per trajectory-period against solve_ivp, per diagram against the uniform RK4;
(d) RK4 steps per second per core and GFLOP/s of (b): FLOPS_PER_POINT_STEP x point-steps / sweep time;
(e) ``map_200x200_s``: a 200 x 200 motion map (``maps.benchmark_map``: Omega x zeta, 500 + 200 periods per
    cell and the exponent of every cell), once (``maps=False`` skips it);
(f) the long-run figures of ``bench_runs``: ``store_overhead`` (a checkpoint store on the 1000-point sweep)
    and ``dask_speedup_2_workers`` (``runs=False`` skips them);
(g) ``explore_update_ms``: the compute of one explorer update (``explore=False`` skips it).
Errors are the largest Poincare-point difference divided by the orbit size (x_max - x_min).
"""
from __future__ import annotations

import statistics
import time
import warnings

import numpy as np

from . import kernels as _k
from .baselines import plain_rk4, rk45
from .engine import Points
from .integrate import simulate
from .model import paper_params
from .sweeps import sweep

#: Trajectories of (a): periodic orbits of the light-load Omega sweep (no impact, single-sided P2, P5).
BENCH_OMEGAS = (0.3, 0.83, 1.2)
BENCH_TRANSIENT = 100
BENCH_PERIODS = 40
SWEEP_POINTS = 1000
SWEEP_RANGE = (0.05, 2.2)
SWEEP_TRANSIENT = 500
SWEEP_PERIODS = 200
SWEEP_STEPS = 256
#: Floating-point operations per point-step of the sweep kernel's vector pass in the transient periods (the
#: bulk of the work; shared zeta, phi = 0: the benchmark's case), counted in the generated AVX-512 assembly
#: of that loop (8 point-steps per iteration, ``kernel_loops()``): 27 FMA (2 each) + 5 adds + 3 multiplies
#: per lane; min, max and compares not counted (docs/engine.md, "Work per step"; docs/model.md §7). The
#: same count was 62 before the region pass (23 FMA, 7 adds, 6 subtracts, 3 multiplies) and 67 for the
#: kernel of branch house (24 FMA, 8 mul, 6 add, 5 sub).
FLOPS_PER_POINT_STEP = 62


def _err(points, ref):
    scale = max(ref.x_max - ref.x_min, 1e-12)
    return float(np.max(np.abs(points - ref.poincare)) / scale)


def _median(ts):
    return statistics.median(ts)


def _labels_equal(a, b):
    from .analysis import sweep_labels

    la, lb = sweep_labels(a), sweep_labels(b)
    return int(np.sum((la.label.values == lb.label.values) & (la.impact.values == lb.impact.values)))


def host() -> dict:
    """host() -> {"cpu": LLVM's name of this CPU, "vector_bits": 512 when the kernels may use AVX-512 registers
    (NUMBA_CPU_FEATURES without -prefer-256-bit, Makefile), 256 with AVX2, else 128, "numpy_avx512":
    ``store.numpy_avx512()``}: the numbers of ``run`` depend on it (docs/engine.md §8: the same kernel runs 4
    lanes per instruction on an AVX2 host)."""
    import os

    import llvmlite.binding as ll

    feats = os.environ.get("NUMBA_CPU_FEATURES") or ll.get_host_cpu_features().flatten()
    f = set(feats.split(","))
    bits = 512 if "+avx512f" in f and "-prefer-256-bit" in f else 256 if "+avx2" in f or "+avx512f" in f else 128
    from .store import numpy_avx512

    return {"cpu": ll.get_host_cpu_name(), "vector_bits": bits, "numpy_avx512": numpy_avx512()}


def run(quick: bool = False, explore: bool = True, maps: bool = True, runs: bool = True) -> dict:
    """run(quick=False, explore=True, maps=True, runs=True) -> dict of measurements (module docstring)."""
    reps = 3 if quick else 7
    omegas = BENCH_OMEGAS[:2] if quick else BENCH_OMEGAS
    light, heavy = paper_params("light"), paper_params("heavy")
    values = np.linspace(*SWEEP_RANGE, SWEEP_POINTS)
    out = {"threads": _k.numba_threads(), "quick": bool(quick), "repetitions": reps, "sweep_points": SWEEP_POINTS,
           **host()}
    # warm-up: load / compile the kernels before any timing (short transients: no warning wanted)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        simulate(light, 1, 1, method="fast")
        sweep(light, "Omega", values[:16], transient=2, periods=2, progress=False)
        sweep(light, "Omega", values[:16], transient="auto", periods=2, progress=False)
        plain_rk4(Points.of(light, Omega=values[:16]), 0.0, 0.0, transient=1, periods=1)
    # (a) baselines and the fast engine on the same trajectories, against the reference
    t_ivp, e_ivp, e_fast, e_plain, per_traj = [], [], [], [], []
    for Om in omegas:
        p = light.replace(Omega=Om)
        ref = simulate(p, BENCH_TRANSIENT, BENCH_PERIODS, method="reference")
        t0 = time.perf_counter()
        r = rk45([p], [0.0], [0.0], transient=BENCH_TRANSIENT, periods=BENCH_PERIODS)
        t_ivp.append((time.perf_counter() - t0) / (BENCH_TRANSIENT + BENCH_PERIODS))
        e_ivp.append(_err(np.column_stack([r["poincare_X"][0], r["poincare_V"][0]]), ref))
        q = plain_rk4([p], [0.0], [0.0], transient=BENCH_TRANSIENT, periods=BENCH_PERIODS, steps_per_period=SWEEP_STEPS)
        e_plain.append(_err(np.column_stack([q["poincare_X"][0], q["poincare_V"][0]]), ref))
        fast = simulate(p, BENCH_TRANSIENT, BENCH_PERIODS, method="fast")
        e_fast.append(_err(fast.poincare, ref))
        per_traj.append({"Omega": Om, "solve_ivp_s_per_period": t_ivp[-1], "solve_ivp_error": e_ivp[-1],
                         "plain_rk4_error": e_plain[-1], "fast_error": e_fast[-1]})
    out["trajectories"] = per_traj
    out["solve_ivp_s_per_traj_period"] = _median(t_ivp)
    out["solve_ivp_error"] = max(e_ivp)
    out["plain_rk4_error"] = max(e_plain)
    out["fast_error"] = max(e_fast)
    # (b) the 1000-point diagrams, interleaved repetitions
    kw = dict(periods=SWEEP_PERIODS, steps_per_period=SWEEP_STEPS, progress=False)
    pts = Points.of(light, Omega=values)
    times, integ, plain, auto_l, fixed_h, auto_h = [], [], [], [], [], []
    last = {}
    for _ in range(reps):
        t0 = time.perf_counter()
        last["fixed_light"] = ds = sweep(light, "Omega", values, transient=SWEEP_TRANSIENT, **kw)
        times.append(time.perf_counter() - t0)  # the whole call: points, kernel, Dataset
        integ.append(ds.attrs["elapsed_s"])     # the integration alone
        t0 = time.perf_counter()
        plain_rk4(pts, 0.0, 0.0, transient=SWEEP_TRANSIENT, periods=SWEEP_PERIODS, steps_per_period=SWEEP_STEPS)
        plain.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        last["auto_light"] = sweep(light, "Omega", values, transient="auto", **kw)
        auto_l.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        last["fixed_heavy"] = sweep(heavy, "Omega", values, transient=SWEEP_TRANSIENT, **kw)
        fixed_h.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        last["auto_heavy"] = sweep(heavy, "Omega", values, transient="auto", **kw)
        auto_h.append(time.perf_counter() - t0)
    out["sweep_times_s"] = times
    out["sweep_1000_s"] = _median(times)
    out["sweep_1000_integration_s"] = _median(integ)
    out["plain_rk4_times_s"] = plain
    out["plain_rk4_1000_s"] = _median(plain)
    out["ratio_vs_plain_rk4"] = out["plain_rk4_1000_s"] / out["sweep_1000_s"]
    out["plain_rk4_error_ratio"] = out["plain_rk4_error"] / max(out["fast_error"], 1e-300)
    out["sweep_auto_light_s"] = _median(auto_l)
    out["sweep_heavy_s"] = _median(fixed_h)
    out["sweep_auto_heavy_s"] = _median(auto_h)
    out["auto_speedup_light"] = out["sweep_1000_s"] / out["sweep_auto_light_s"]
    out["auto_speedup_heavy"] = out["sweep_heavy_s"] / out["sweep_auto_heavy_s"]
    for load in ("light", "heavy"):
        a = last[f"auto_{load}"]
        out[f"auto_labels_equal_{load}"] = _labels_equal(last[f"fixed_{load}"], a)
        out[f"auto_mean_transient_{load}"] = float(a["transient_periods"].mean())
    # (c), (d)
    steps = SWEEP_POINTS * (SWEEP_TRANSIENT + SWEEP_PERIODS)
    per_tp = out["sweep_1000_s"] / steps
    out["fast_s_per_traj_period"] = per_tp
    out["ratio_vs_solve_ivp"] = out["solve_ivp_s_per_traj_period"] / per_tp
    out["steps_per_s_per_core"] = steps * SWEEP_STEPS / out["sweep_1000_s"] / out["threads"]
    out["flops_per_point_step"] = FLOPS_PER_POINT_STEP
    out["gflops"] = FLOPS_PER_POINT_STEP * steps * SWEEP_STEPS / out["sweep_1000_s"] / 1e9
    if maps:
        from .maps import benchmark_map
        benchmark_map(10)  # compile / load the map's kernels first
        t0 = time.perf_counter()
        benchmark_map(200)
        out["map_200x200_s"] = time.perf_counter() - t0
    if runs:
        from . import bench_runs  # (it reads this module's sweep settings)
        out["runs"] = bench_runs.run(quick)
        out["store_overhead"] = out["runs"]["store_overhead"]
        out["dask_speedup_2_workers"] = out["runs"]["dask_speedup_2_workers"]
    if explore:
        from .explore import measure_update_ms
        out["explore_update_ms"] = float(measure_update_ms(n=3 if quick else 7))
    return out


def format_report(r: dict) -> str:
    """Human-readable summary of ``run()``."""
    lines = [
        f"threads: {r['threads']}{'  (quick)' if r['quick'] else ''}, {r['repetitions']} repetitions; "
        f"cpu {r.get('cpu', '?')}, {r.get('vector_bits', '?')}-bit vectors",
        f"(a) solve_ivp RK45 rtol 1e-6: {r['solve_ivp_s_per_traj_period'] * 1e3:.3f} ms per trajectory-period, "
        f"Poincare error {r['solve_ivp_error']:.2e}; uniform RK4 error {r['plain_rk4_error']:.2e}; fast error "
        f"{r['fast_error']:.2e} (relative to orbit size)",
        f"(b) 1000-point Omega sweep, 700 periods x 256 steps: median {r['sweep_1000_s']:.3f} s "
        f"(runs: {', '.join(f'{t:.3f}' for t in r['sweep_times_s'])}; integration alone "
        f"{r['sweep_1000_integration_s']:.3f} s)",
        f"    uniform RK4 (numba prange) on the same diagram: {r['plain_rk4_1000_s']:.3f} s, "
        f"ratio {r['ratio_vs_plain_rk4']:.2f}; error ratio {r['plain_rk4_error_ratio']:.3g}",
        f"    transient='auto': light {r['sweep_auto_light_s']:.3f} s (speedup {r['auto_speedup_light']:.2f}, "
        f"mean transient {r['auto_mean_transient_light']:.0f}, labels equal "
        f"{r['auto_labels_equal_light']}/{r['sweep_points']}); "
        f"heavy {r['sweep_heavy_s']:.3f} -> {r['sweep_auto_heavy_s']:.3f} s (speedup {r['auto_speedup_heavy']:.2f}, "
        f"mean transient {r['auto_mean_transient_heavy']:.0f}, labels equal "
        f"{r['auto_labels_equal_heavy']}/{r['sweep_points']})",
        f"(c) ratio vs solve_ivp (time per trajectory-period): {r['ratio_vs_solve_ivp']:.0f}",
        f"(d) RK4 steps per second per core: {r['steps_per_s_per_core']:.3e}; {r['gflops']:.1f} GFLOP/s "
        f"({r['flops_per_point_step']} flops per point-step)",
    ]
    for t in r["trajectories"]:
        lines.append(f"    Omega={t['Omega']}: solve_ivp {t['solve_ivp_s_per_period'] * 1e3:.3f} ms/period, "
                     f"error {t['solve_ivp_error']:.2e}; uniform RK4 error {t['plain_rk4_error']:.2e}; "
                     f"fast error {t['fast_error']:.2e}")
    if "map_200x200_s" in r:
        lines.append(f"(e) 200 x 200 motion map (Omega x zeta, 500 + 200 periods and the exponent per cell): "
                     f"{r['map_200x200_s']:.1f} s")
    if "runs" in r:
        from . import bench_runs
        lines.append("(f) " + bench_runs.format_report(r["runs"]).replace("\n", "\n    "))
    if r.get("explore_update_ms") is not None:
        lines.append(f"(g) explorer update (compute): median {r['explore_update_ms']:.1f} ms")
    return "\n".join(lines)


# ----------------------------------------------------------------------------- the generated assembly
_ASM_SCRIPT = """
import json, sys
import numpy as np
from gearlib import engine, kernels, paper_params
from gearlib.engine import Points
pts = Points.of(paper_params("light"), Omega=np.linspace(0.5, 1.5, 16))
engine.run_batch(pts, np.zeros(16), np.zeros(16), transient=1, periods=1)
sys.stdout.write(kernels.run_points.inspect_asm(kernels.run_points.signatures[0]))
"""


def masked_store(line: str) -> bool:
    """masked_store(line) -> bool: an x86 (AT&T) instruction is a vector store under a mask: AVX2 VMASKMOVPD /
    VMASKMOVPS with the memory operand last (the load form has it first), AVX-512 vmov... mem {%k}."""
    ln = line.split("#")[0].strip()
    if ln.startswith("vmaskmov"):
        return ln.endswith(")")
    return ln.startswith("vmov") and "{%k" in ln and ln.split("{")[0].strip().endswith(")")


def _vector_loops(asm: str, max_len: int = 200):
    """Innermost loops of an x86 asm listing that use the widest vector registers of the listing (zmm on
    AVX-512 hosts, ymm on AVX2 ones): per loop the instruction counts and the doubles per register."""
    import collections
    import re

    reg = "zmm" if "zmm" in asm else "ymm"
    labels, ins = {}, []
    for line in asm.splitlines():
        s = line.strip()
        m = re.match(r"^(\.?L\w+|\w+):", s)
        if m:
            labels[m.group(1)] = len(ins)
            ins.append(("L", m.group(1)))
        elif s and not s.startswith((".", "#")):
            ins.append(("I", s.split("#")[0].strip()))
    out = []
    for k, (t, s) in enumerate(ins):
        if t != "I" or not s.startswith("j") or len(s.split()) < 2:
            continue
        tgt = s.split()[1]
        if tgt not in labels or labels[tgt] >= k:
            continue
        body = [x for tt, x in ins[labels[tgt]:k + 1] if tt == "I"]
        if len(body) > max_len or sum(reg in x for x in body) < 30:
            continue
        ops = collections.Counter(x.split()[0] for x in body)
        vec = [x for x in body if reg in x or (reg == "zmm" and x.split()[0].startswith("k"))]
        flops = sum(2 if re.match(r"vf(n)?m(add|sub)\d*pd", x.split()[0]) else
                    1 if re.match(r"v(add|sub|mul|div)pd", x.split()[0]) else 0 for x in vec)
        out.append({"label": tgt, "register": reg, "lanes": 8 if reg == "zmm" else 4, "instructions": len(body),
                    "vector_instructions": len(vec), "flops_per_lane": flops,
                    "masked_stores": sum(masked_store(x) for x in body),
                    "ops": dict(ops.most_common())})
    return out


def kernel_loops() -> list:
    """kernel_loops() -> list of dicts: the vectorised inner loops of ``kernels.run_points`` as compiled on
    this machine (a fresh compile in a temporary numba cache, with this process's NUMBA_CPU_FEATURES):
    instructions per iteration (``lanes`` point-steps: 8 on zmm registers, AVX-512; 4 on ymm, AVX2), of
    them vector (``register`` / mask) instructions, the masked stores (``masked_store``; VMASKMOVPD is
    microcoded on AMD Zen) and the floating-point operations per lane (FMA 2, add / sub / mul / div 1; min, max, abs,
    compares 0). The source of FLOPS_PER_POINT_STEP and of the counts in docs/engine.md. Takes a minute
    (compilation)."""
    import os
    import subprocess
    import sys
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d)
        asm = subprocess.run([sys.executable, "-c", _ASM_SCRIPT], capture_output=True, text=True, env=env,
                             check=True).stdout
    return _vector_loops(asm)
