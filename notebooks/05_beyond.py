# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Beyond the paper: periodic orbits, bifurcation points, coexisting attractors and 2-D maps
#
# The paper locates its bifurcations by eye on brute-force diagrams ("P1 above 0.17", "P4 near 0.068", "a
# jump near Ω = 0.61"). Here the periodic orbits themselves are computed by shooting (Newton on the
# stroboscopic map with the monodromy matrix from the variational equations), followed in one parameter by
# pseudo-arclength continuation, and their bifurcations located where a Floquet multiplier leaves the unit
# circle (through −1: period doubling, through +1: fold). The attractor's path through these points is the
# one a slow sweep would follow; its doublings give the Feigenbaum ratio. Coexisting attractors are mapped
# by their basins, and the motion, largest Lyapunov exponent and impact state over two parameters by 2-D
# maps, with an operating map in physical units. Methods and references: `docs/beyond.md`.
#
# Set-up: `paper_params(load)` (Sec. 3.2-3.4: μ = 0.07, ζ = 0.07, b = 1, Ω = 1 for the ζ and b sweeps).
# Run headless with `make figures`, or with `GEARLIB_QUICK=1` for reduced resolution.

# %%
import os
import time

import numpy as np
import pandas as pd
from IPython.display import Image, display

from gearlib.beyond import basins, bifurcations, continuation, maps, operating, orbits
from gearlib import paper_params, plots, simulate, sweep
from gearlib.analysis import classify

# figures are pyplot-free (gearlib.plots), saved by plots.save and shown from the saved PNG

# %% tags=["parameters"]
quick = os.environ.get("GEARLIB_QUICK") == "1"   # reduced resolution (CI: make test); full otherwise
n_sweep = 150 if quick else 600                  # values per brute-force bifurcation diagram (from rest)
sweep_transient = 300 if quick else 500          # mesh periods discarded per value
sweep_record = 60 if quick else 150              # Poincare points drawn per value
n_hysteresis = 80 if quick else 300              # values of the forward / backward sweeps
n_basin = 30 if quick else 100                   # initial states per axis of a basin plot
n_fraction = 13 if quick else 61                 # parameter values of a basin-fraction diagram
fraction_samples = 30 if quick else 200          # random initial states per value (the same at every value)
n_map = 24 if quick else 100                     # cells per axis of a 2-D map
n_operating = 20 if quick else 80                # cells per axis of the operating map
max_period = 16 if quick else 128                # the cascades are followed up to this period
tol = 1e-4                                       # final-state tolerance of the basin grids (section 3)
fig_dir = "../figures"                           # figures: <fig_dir>/beyond_*.png (+ .pdf)
formats = ["png"] if quick else ["png", "pdf"]   # the CI run skips the PDFs
reports_dir = "../reports"

# %%
os.makedirs(reports_dir, exist_ok=True)
light = paper_params("light")
t_start = time.perf_counter()

# %% [markdown]
# ## 1. A periodic orbit by shooting
#
# The period-5 orbit of Fig. 14 (light load, Ω = 1.2): Newton from the simulated state that returns closest
# to itself after five periods. Its multipliers are the eigenvalues of the monodromy matrix; they are
# checked here against central differences of the reference integrator's (DOP853, rtol 1e-10) map. The
# same Newton step converges on unstable orbits: from the guess (0.3, 0) it finds a saddle of period 5.

# %%
p5 = light.replace(Omega=1.2)
orbit = orbits.find_orbit(p5, 5)
t_orbit = []
for _ in range(5):                               # timed once compiled (the first call loads the kernels)
    t0 = time.perf_counter()
    orbits.find_orbit(p5, 5)
    t_orbit.append(time.perf_counter() - t0)
t_orbit = float(np.median(t_orbit))
saddle = orbits.find_orbit(p5, 5, 0.3, 0.0)
z, eps, cols = orbit.points[0], 1e-5, []
for d in (np.array([eps, 0.0]), np.array([0.0, eps])):
    plus = simulate(p5, 0, 6, method="reference", x0=z[0] + d[0], v0=z[1] + d[1]).poincare[5]
    minus = simulate(p5, 0, 6, method="reference", x0=z[0] - d[0], v0=z[1] - d[1]).poincare[5]
    cols.append((plus - minus) / (2 * eps))
fd = np.sort(np.linalg.eigvals(np.column_stack(cols)).real)
display(pd.DataFrame({"orbit": ["stable (attractor)", "saddle"],
                      "multipliers": [np.round(o.multipliers.real, 6) for o in (orbit, saddle)],
                      "stable": [o.stable for o in (orbit, saddle)], "residual": [o.residual for o in (orbit, saddle)],
                      "impact": [o.impact for o in (orbit, saddle)]}))
print(f"find_orbit: {1e3 * t_orbit:.1f} ms; reference finite differences: multipliers {np.round(fd, 6)}, "
      f"largest difference {np.abs(fd - np.sort(orbit.multipliers.real)).max():.1e}")

# %% [markdown]
# ## 2. Bifurcation points along the paper's sweeps
#
# `bifurcations.follow` continues the stable branch of the attractor reached from rest at the start of the
# range, locates the first bifurcation on it (to 1e-8 in the parameter), finds the attractor just past it
# (the doubled orbit from the flip eigenvector, or the attractor the jump leads to) and repeats. Each sweep
# is followed in both directions: at a hysteresis loop the two directions jump at its two folds.

# %%
setups = {"zeta": paper_params("light", Omega=1.0), "Omega": light, "b": paper_params("light", Omega=1.0)}
ranges = {"zeta": (0.05, 0.2), "Omega": (0.2, 2.2), "b": (0.05, 1.2)}       # of the brute-force diagrams
# each sweep in both directions, from a periodic attractor (at zeta = 0.05 the motion is chaotic: start at 0.06)
starts = {("zeta", "forward"): (0.2, 0.05), ("zeta", "backward"): (0.06, 0.2), ("Omega", "forward"): (0.2, 2.2),
          ("Omega", "backward"): (2.2, 0.2), ("b", "forward"): (0.05, 1.2), ("b", "backward"): (1.2, 0.05)}
paths, t_paths = {}, {}
for (name, direction), (lo, hi) in starts.items():
    t0 = time.perf_counter()
    paths[name, direction] = bifurcations.follow(setups[name], name, lo, hi, max_period=max_period)
    t_paths[name, direction] = time.perf_counter() - t0
rows = []
for (name, direction), path in paths.items():
    for bif in path.bifurcations:
        rows.append({"sweep": f"{name}: {path.start:g} → {path.stop:g}", "event": bif.kind + (" (reverse)" if bif.reverse else ""),
                     "value": float(f"{bif.value:.4g}"), "motion": f"P{bif.period_before} → {bif.motion_after}",
                     "|λ| - 1": f"{abs(bif.multipliers[0]) - 1:.0e}"})
    rows.append({"sweep": f"{name}: {path.start:g} → {path.stop:g}", "event": "end", "value": np.nan,
                 "motion": path.message, "|λ| - 1": ""})
located = pd.DataFrame(rows)
display(located)
print("time per path [s]: " + ", ".join(f"{k[0]} {k[1]} {v:.2f}" for k, v in t_paths.items()))

# %% [markdown]
# ### The located points beside the paper's rough values
#
# Each statement of the paper (Secs. 3.2-3.4) is set beside the located bifurcation it describes (the event
# of that kind and periods nearest to the paper's value, in either direction of the sweep; the onset of
# chaos of a cascade is its last located doubling). The paper's values are read off brute-force diagrams
# started from rest, which jump between coexisting attractors: the ζ jump it sees near 0.115 is the fold
# where the increasing path leaves the lower P2 branch (the decreasing path leaves the upper one much
# lower, at the other fold of the hysteresis loop), and its chaos at Ω = 1.05 is not on the path of the
# attractor (which ends in the cascade just below Ω = 0.89; from rest, P2 and P4 coexist there).

# %%
paper = [
    ("zeta", "period-doubling", 1, 2, 0.17, "P1 for ζ > 0.17, P2 below"),
    ("zeta", "fold", 2, 2, 0.115, "jump at ζ ≈ 0.115, P2 on both sides"),
    ("zeta", "period-doubling", 2, 4, 0.068, "P4 at ζ = 0.068"),
    ("zeta", "period-doubling", 4, 8, 0.061, "P8 at ζ = 0.061"),
    ("zeta", "onset of chaos", 0, 0, 0.058, "chaos below ζ = 0.058"),
    ("Omega", "fold", 1, 1, 0.61, "jump at Ω = 0.61, P1 on both sides"),
    ("Omega", "period-doubling", 1, 2, 0.78, "P1 below Ω = 0.78, P2 at 0.83"),
    ("Omega", "period-doubling", 2, 4, 0.83, "P2 and P4 in 0.83 < Ω < 1.04"),
    ("Omega", "onset of chaos", 0, 0, 1.05, "chaos at Ω = 1.05"),
    ("Omega", "period-doubling", 1, 2, 1.9, "P2 at Ω = 1.82, P1 at 2.1"),
    ("b", "period-doubling", 1, 2, 0.2, "P1 for b < 0.2"),
    ("b", "period-doubling", 2, 4, 0.21, "P2, P4 in 0.2 < b < 0.22"),
    ("b", "onset of chaos", 0, 0, 0.22, "chaos in 0.22 < b < 0.27"),
    ("b", "period-doubling", 4, 8, 0.605, "P4 at b = 0.605, then chaos"),
]
# the onset of chaos of a cascade: its last located doubling (the accumulation point to ~1e-4 and better)
onsets = {key: pth.doublings()[-1] for key, pth in paths.items() if len(pth.doublings()) >= 3}
table = []
for name, kind, n1, n2, ref, text in paper:
    if kind == "onset of chaos":
        cands = [(abs(v - ref), v, d) for (nm, d), v in onsets.items() if nm == name]
    else:
        cands = [(abs(bf.value - ref), bf.value, d) for (nm, d), pth in paths.items() if nm == name
                 for bf in pth.bifurcations if bf.kind == kind and {bf.period_before, bf.period_after} == {n1, n2}]
    best = min(cands) if cands else None          # the nearest to the paper's value (tuples: distance first)
    table.append({"parameter": name, "bifurcation": kind if kind == "onset of chaos" else f"{kind} P{n1}↔P{n2}",
                  "paper": text, "paper value": ref, "gearlib": float(f"{best[1]:.4g}") if best else np.nan,
                  "path": best[2] if best else "not found",
                  "shift": f"{100 * (best[1] / ref - 1):+.1f} %" if best else ""})
table = pd.DataFrame(table)
display(table)
table.to_csv(f"{reports_dir}/bifurcation_points.csv", index=False)       # beside the paper's values
located.to_csv(f"{reports_dir}/bifurcations_located.csv", index=False)   # every located point of every path

# %% [markdown]
# ### Feigenbaum ratio
#
# δ_k = (λ_k − λ_{k−1}) / (λ_{k+1} − λ_k) of successive doublings P1 → P2 → P4 → ... along each path. The
# first ratios of the ζ and Ω cascades span a jump between two P2 branches (the path leaves the first P2
# branch at a fold), so only the later ones belong to one cascade; they approach δ = 4.669 (Feigenbaum
# 1978).

# %%
feig = []
for (name, direction), path in paths.items():
    d = path.feigenbaum()
    if d:
        feig.append({"path": f"{name}: {path.start:g} → {path.stop:g}",
                     "doublings": ", ".join(f"{v:.6g}" for v in path.doublings()),
                     "ratios δ_k": ", ".join(f"{x:.4f}" for x in d), "last": round(d[-1], 4),
                     "vs 4.669": f"{100 * (d[-1] / bifurcations.FEIGENBAUM_DELTA - 1):+.2f} %"})
display(pd.DataFrame(feig))

# %% [markdown]
# ### Branches over the brute-force diagrams
#
# Grey: the brute-force diagram of the paper's kind (every value from rest). Lines: the branches followed
# along both paths, solid where stable, dashed where unstable; circles: the located bifurcations.

# %%
brute = {name: sweep(setups[name], name, np.linspace(min(ranges[name]), max(ranges[name]), n_sweep),
                     transient=sweep_transient, periods=sweep_record, progress=False) for name in ranges}
for name in ranges:
    branches = [br for d in ("forward", "backward") for br in paths[name, d].branches]
    bifs = [bf for d in ("forward", "backward") for bf in paths[name, d].bifurcations]
    fig = plots.branches_over(brute[name], branches, bifs, param=name,
                                     title=f"light load: branches over the brute-force diagram ({name})")
    display(Image(plots.save(fig, f"{fig_dir}/beyond_branches_{name}", formats=formats)[0], width=700))
    fig = plots.multipliers(branches, title=f"leading multiplier along the branches ({name})")
    display(Image(plots.save(fig, f"{fig_dir}/beyond_multipliers_{name}", formats=formats)[0], width=700))

# %% [markdown]
# ## 3. Coexisting attractors
#
# ### Hysteresis: forward and backward continuation sweeps
#
# Each value starts from the previous value's final state (a slow sweep up, then down). Where the two
# differ, two attractors coexist; each direction jumps where its branch ends at a fold.

# %%
for name, (lo, hi) in {"Omega": (0.3, 1.0), "zeta": (0.05, 0.2)}.items():
    values = np.linspace(lo, hi, n_hysteresis)
    with orbits.small_call(0):
        fw = sweep(setups[name], name, values, transient=sweep_transient, periods=40, start="continue-forward",
                   progress=False)
        bw = sweep(setups[name], name, values, transient=sweep_transient, periods=40, start="continue-backward",
                   progress=False)
    fig = plots.hysteresis(fw, bw, name, title=f"light load: {name} increasing and decreasing")
    display(Image(plots.save(fig, f"{fig_dir}/beyond_hysteresis_{name}", formats=formats)[0], width=700))

# %% [markdown]
# ### Basins of attraction at Ω = 2.1 and Ω = 1.82 (light load)
#
# At both speeds the paper reports one motion (P1 at 2.1, P2 at 1.82) and gearlib, started from rest, finds
# another (P3, P12): the scorecard's "coexisting attractor" mismatches. Every initial state of the grid is
# integrated; the attractors are told apart by their Poincaré sets and each is confirmed as a periodic
# orbit by shooting (its multipliers, all inside the unit circle).
# The grid runs with `tol` = 1e-4 (each initial state's steps per period chosen for a final-state error of at
# most 1e-4 of its orbit, `engine.accuracy`): the attractors are told apart by Poincaré sets that agree
# within 1e-3 of the grid's spread (`basins.SET_RTOL`), ten times the tolerance. Measured on a 40 × 40 grid
# at Ω = 2.1 the fractions equal those at 256 steps per period (0.769 P1, 0.231 P3) in 1.19 s instead of
# 1.78 s; in `make figures` this cell took 5.0 s instead of 6.4 s.

# %%
basin_sets = {}
for om in (2.1, 1.82):
    t0 = time.perf_counter()
    ds_b = basins.basins(light.replace(Omega=om), (-3.0, 3.0), (-3.0, 3.0), n_basin, tol=tol)
    basin_sets[om] = ds_b
    confirm = []
    for k in ds_b.k.values:
        per = int(ds_b.period.values[k])
        o = orbits.find_orbit(light.replace(Omega=om), per, float(ds_b.points_X.values[k, 0]),
                              float(ds_b.points_V.values[k, 0])) if per else None
        confirm.append("" if o is None else f"{'stable' if o.stable else 'unstable'}, |λ|max = {abs(o.multipliers[0]):.3f}")
    display(pd.DataFrame({"attractor": ds_b.motion.values, "share of initial states": np.round(ds_b.fraction.values, 3),
                          "LLE": np.round(ds_b.lle.values, 4), "shooting": confirm}))
    rest = classify(simulate(light.replace(Omega=om), 1000, 200, method="fast")).label
    print(f"Ω = {om}: {n_basin} x {n_basin} initial states in {time.perf_counter() - t0:.1f} s; from rest: {rest}")
    fig = plots.basin_plot(ds_b, title=f"light load, Ω = {om}")
    display(Image(plots.save(fig, f"{fig_dir}/beyond_basins_{str(om).replace('.', '_')}", formats=formats)[0],
                  width=560))

# %% [markdown]
# ### Basin fractions along the speed and the backlash
#
# How likely is each state? At every value the same random initial states, uniform in (X, X') ∈ [−3, 3]²,
# are mapped to their attractors (`basins.fractions`: each state stops as soon as its Poincaré points are
# near an attractor already known at that value, have converged to an orbit or have recurred as a cloud;
# docs/beyond.md §8), and each attractor keeps one id along the sweep (matched by the state carried from
# the previous value, by the continued orbit and by the distance of the Poincaré sets). Above each stack
# of fractions: the brute-force diagram from rest on the same axis, with continued branches (solid: stable,
# dashed: unstable): the P1 and P3 of the Ω = 2.1 window, and along b the P2 that Sec. 3.4 reports over
# 0.36 < b < 0.53 (statement B13): stable only up to its period doubling at b = 0.452, one attractor at
# every value of the window (docs/identification.md, "The unexplained statements"); black dots: the
# attractor the rest state reaches.
#
# The fraction diagrams run at 256 steps per period, not with `tol` (`basins.fractions(..., tol=)`): measured
# on the Zen 5 host (2026-12-24), `tol` = 1e-4 took 26.8 s instead of 30.2 s for the three diagrams, with the
# fractions equal at 177 of the 183 values, but at b = 0.5775 it ran at 128 steps and called every start P20
# where 256 steps call 93.5 % of them quasi-periodic (a long orbit near its bifurcation, whose label the step
# count decides), which changes the figure for an 11 % gain.

# %%
fraction_cases = {"light_Omega": (light, "Omega", (1.6, 2.2)), "heavy_Omega": (paper_params("heavy"), "Omega", (1.6, 2.2)),
                  "light_b": (light.replace(Omega=1.0), "b", (0.15, 0.6))}
fraction_sets = {}
for key, (p, name, (lo, hi)) in fraction_cases.items():
    t0 = time.perf_counter()
    vals = np.linspace(lo, hi, n_fraction)
    brs = []
    if key == "light_Omega":   # the P1 and the P3 of the Omega = 2.1 window, continued both ways
        brs = [continuation.continue_branch(p, "Omega", 2.1, hi, 1), continuation.continue_branch(p, "Omega", 2.1, 2.0, 1),
               continuation.continue_branch(p, "Omega", 2.1, hi, 3), continuation.continue_branch(p, "Omega", 2.1, 2.0, 3)]
    if key == "light_b":       # the P2 of Sec. 3.4's 0.36 < b < 0.53 (B13): stable up to its doubling only
        brs = [continuation.continue_branch(p, "b", 0.4, 0.53, 2), continuation.continue_branch(p, "b", 0.4, 0.3, 2)]
    ds_f = basins.fractions(p, name, vals, samples=fraction_samples, branches=brs, progress=False)
    fraction_sets[key] = ds_f
    brute_f = sweep(p, name, np.linspace(lo, hi, n_sweep), transient=sweep_transient, periods=sweep_record, progress=False)
    print(f"{key}: {n_fraction} values x {fraction_samples} starts in {time.perf_counter() - t0:.1f} s "
          f"({ds_f.attrs['integrated_periods']} mesh periods), {ds_f.attractor.size} attractors, "
          f"{ds_f.event.size} births and deaths")
    fig = plots.fraction_diagram(ds_f, sweep=brute_f, branches=brs, title=f"{key.split('_')[0]} load: basin fractions along {name}")
    display(Image(plots.save(fig, f"{fig_dir}/beyond_fractions_{key}", formats=formats)[0], width=760))

# %% [markdown]
# The fractions at the two speeds where the scorecard's light-load states differ from the paper's (its
# "coexisting attractor" mismatches): the share of the starts that reach each attractor, with its binomial
# standard error.

# %%
rows = []
for om in (1.82, 2.1):
    ds_p = basins.fractions(light, "Omega", [om], samples=fraction_samples, progress=False)
    rest = int(ds_p.from_rest.values[0])
    for a in np.flatnonzero(ds_p.exists.values[0]):
        f, se = float(ds_p.fraction.values[0, a]), float(ds_p.stderr.values[0, a])
        rows.append({"Ω": om, "attractor": str(ds_p.label.values[0, a]), "fraction %": round(100 * f, 1),
                     "± %": round(100 * se, 1), "impact": str(ds_p.impact.values[0, a]),
                     "LLE": round(float(ds_p.lle.values[0, a]), 4), "from rest": bool(a == rest)})
display(pd.DataFrame(rows))

# %% [markdown]
# ## 4. Two-parameter maps
#
# Motion class, largest Lyapunov exponent and impact state over Ω × ζ, Ω × b and ζ × b (Ω = 1), light and
# heavy load, every cell from rest as `state` does (`maps.motion_map`; the exponent of a cell on a periodic
# orbit is its Floquet exponent, elsewhere Benettin's estimate).

# %%
axes = {"Omega-zeta": (f"Omega:0.2:2.2:{n_map}", f"zeta:0.02:0.2:{n_map}", {}),
        "Omega-b": (f"Omega:0.2:2.2:{n_map}", f"b:0.05:1.2:{n_map}", {}),
        "zeta-b": (f"zeta:0.02:0.2:{n_map}", f"b:0.05:1.2:{n_map}", {"Omega": 1.0})}
maps_ds, summary = {}, []
for load in ("light", "heavy"):
    for key, (ax_x, ax_y, extra) in axes.items():
        t0 = time.perf_counter()
        ds_m = maps.motion_map(paper_params(load, **extra), ax_x, ax_y)
        maps_ds[load, key] = ds_m
        counts = ds_m.motion.to_series().value_counts(normalize=True)
        summary.append({"load": load, "map": key, "cells": ds_m.motion.size, "s": round(time.perf_counter() - t0, 1),
                        "chaos": round(float(counts.get("chaos", 0.0)), 3),
                        "periodic": round(float((ds_m.kind == "periodic").mean()), 3),
                        "double-sided": round(float((ds_m.impact == "double-sided").mean()), 3),
                        "most common": ", ".join(counts.index[:4])})
        fig = plots.motion_map_plot(ds_m, title=f"{load} load: motion")
        display(Image(plots.save(fig, f"{fig_dir}/beyond_map_{load}_{key}_motion", formats=formats)[0], width=640))
        fig = plots.lle_map_plot(ds_m, title=f"{load} load: largest Lyapunov exponent")
        plots.save(fig, f"{fig_dir}/beyond_map_{load}_{key}_lle", formats=formats)
        fig = plots.impact_map_plot(ds_m, title=f"{load} load: impact state")
        plots.save(fig, f"{fig_dir}/beyond_map_{load}_{key}_impact", formats=formats)
display(pd.DataFrame(summary))

# %% [markdown]
# The exponent and impact maps of the light-load Ω × ζ plane (the others are written beside them):

# %%
for what in ("lle", "impact"):
    display(Image(f"{fig_dir}/beyond_map_light_Omega-zeta_{what}.png", width=640))

# %% [markdown]
# ### An operating map in physical units
#
# The paper's Table 1 gear (z = 25, m = 5 mm, 60 mm face width; k_m and m_e from the potential-energy
# stiffness), transmission-error amplitude 2 µm, at the pinion torque of the light load case (Fm = 0.1) and
# at four times that torque: pinion speed × total backlash, chaos and double-sided impact (back-flank
# contact) shaded. Ω = 1 is the mesh resonance at the speed printed below.

# %%
phys = light.physical()
torque = phys["pinion_torque_Nm"]
rpm = np.linspace(0.1, 2.2, n_operating) * phys["pinion_rpm"]
backlash = np.linspace(2.0, 60.0, n_operating)
print(f"Table 1 gear: k_m = {phys['k_m_N_per_m']:.3g} N/m, m_e = {phys['m_e_kg']:.3g} kg, Ω = 1 at "
      f"{phys['pinion_rpm']:.0f} rpm; light-load torque {torque:.1f} N·m, b = 1 is {2e6 * phys['half_backlash_m']:.0f} µm")
for factor in (1, 4):
    ds_o = operating.operating_map(rpm, backlash, factor * torque, error_um=2.0)
    fig = plots.operating_map_plot(ds_o, title=f"Table 1 gear, {factor * torque:.0f} N·m")
    display(Image(plots.save(fig, f"{fig_dir}/beyond_operating_{factor}x", formats=formats)[0], width=640))
    print(f"{factor * torque:.0f} N·m: chaos in {100 * float(ds_o.chaos.mean()):.0f} % of the map, double-sided "
          f"impact in {100 * float(ds_o.double_sided.mean()):.0f} %")

# %%
print(f"notebook computed in {time.perf_counter() - t_start:.0f} s")
