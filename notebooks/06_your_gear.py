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
# # Your gear pair: where it runs smoothly, where it rattles, and its dynamic factor
#
# A drivetrain engineer's question, in engineering units: for *this* pair (tooth numbers, module, face width,
# inertias), this torque and this backlash, at which pinion speeds does the mesh run smoothly (periodic, one
# response per mesh period), where does it rattle (double-sided impact: the back flanks hit), where is it
# chaotic, and how much larger than the static tooth force does the dynamic force get (the dynamic factor
# $K_v$ of ISO 6336-1)?
#
# The pair and its operating point come from a gear file (`gear_file` in the parameters cell; TOML, read by
# `gearlib.load_gear`; the files in `examples/` show the keys). Every number below is computed with the
# paper's model (eq. 17: potential-energy mesh stiffness, backlash, transmission error, friction), converted
# to and from engineering units by `model.physical_fields`. The same results from the command line:
# `python -m gearlib geometry --gear FILE`, `state --gear FILE --rpm N`, `sweep --gear FILE --param rpm ...`,
# `operating-map --gear FILE --rpm 500:6000:60 --backlash-um 20:200:20 --torque-Nm 300`.
#
# Run headless for another pair with `papermill 06_your_gear.ipynb out.ipynb -p gear_file ../examples/...`
# (`make figures` runs it for the paper's pair and the 31/62 stage); `GEARLIB_QUICK=1` for a draft.

# %%
import os
import pathlib
import time

import numpy as np
import pandas as pd
from IPython.display import Image, Markdown, display

import gearlib
from gearlib import plots, sweep
from gearlib.beyond import operating
from gearlib.model import iso6336, physical_fields, physical_scales

t_start = time.perf_counter()

# %% tags=["parameters"]
quick = os.environ.get("GEARLIB_QUICK") == "1"   # reduced resolution (CI: make test); full otherwise
gear_file = "../examples/paper_gear.toml"        # the pair and its operating point (cwd: notebooks/)
rpm_range = None                                 # (lo, hi) pinion speeds [rpm]; None: 5 % to 160 % of Omega = 1
backlash_range = None                            # (lo, hi) total backlash [um]; None: 1/4 to 4 x the file's
torque_range = None                              # (lo, hi) pinion torque [N m]; None: 1/5 to 2 x the file's
max_kv = 1.5                                     # a safe cell: P1, no double-sided impact, K_v below this
n_speed = 80 if quick else 600                   # speeds of the sweep
n_map_rpm = 16 if quick else 80                  # speeds of each operating map
n_map_y = 5 if quick else 20                     # backlash (torque) values of each operating map
transient = 300 if quick else 500                # mesh periods discarded per point (from rest)
periods = 64 if quick else 200                   # mesh periods recorded per point
lle_periods = 100 if quick else 600              # averaging periods of the exponent of non-periodic cells
fig_dir = "../figures/your_gear"                 # figures: <fig_dir>/<gear file stem>_*.png (+ .pdf)
formats = ["png"] if quick else ["png", "pdf"]   # the CI run skips the PDFs

# %% [markdown]
# ## The pair, its stiffness and its resonance beside ISO 6336-1
#
# gearlib's mean mesh stiffness $k_m$ comes from the potential-energy method (Hertz contact, bending, shear,
# axial compression and the fillet-foundation deflection of both teeth, docs/stiffness.md); its resonance
# speed is the pinion speed where the mesh frequency $z_1 n/60$ equals $\sqrt{k_m/m_e}/2\pi$ ($\Omega = 1$). ISO
# 6336-1 method B gives the single stiffness $c'$, the mesh stiffness $c_{\gamma\alpha} = c'(0.75
# \varepsilon_\alpha + 0.25)$ and the resonance speed $n_{E1}$ from an empirical fit (`model.iso6336`;
# docs/model.md, section 9, for why they differ).

# %%
name = pathlib.Path(gear_file).stem
gear, point = gearlib.load_gear(gear_file)
print(pathlib.Path(gear_file).read_text())
phys = point.physical()
scales = physical_scales(gear, point.b_n)
cmp = iso6336.compare(gear, phys["pinion_torque_Nm"])     # what `geometry --json` prints beside the geometry
comparison = pd.DataFrame(
    {"gearlib": [cmp["k_mean_N_per_mm_um"], cmp["k_single_max_N_per_m"] * 1e-9 / gear.face_width,
                 cmp["resonance_rpm"]],
     "ISO 6336-1 method B": [cmp["iso6336_c_gamma_alpha_N_per_mm_um"], cmp["iso6336_c_prime_N_per_mm_um"],
                             cmp["iso6336_n_E1_rpm"]]},
    index=["mean mesh stiffness per face width [N/(mm·µm)] (k_m/b; c_γα)",
           "single-pair stiffness per face width [N/(mm·µm)] (largest k/b; c')",
           "resonance speed of the pinion [rpm] (Ω = 1; n_E1)"])
comparison["gearlib / ISO"] = comparison["gearlib"] / comparison["ISO 6336-1 method B"]
display(comparison.round(3))
print(f"contact ratio {gear.contact_ratio:.3f}, equivalent mass m_e = {gear.m_e:.4g} kg; operating point: "
      f"{phys['pinion_rpm']:.0f} rpm (Ω = {point.Omega:.3f}), {phys['pinion_torque_Nm']:.4g} N·m (line load "
      f"{cmp['iso6336_line_load_N_per_mm']:.0f} N/mm"
      f"{'' if cmp['iso6336_c_prime_valid'] else ', below the 100 N/mm of ISO c′'}), "
      f"backlash {phys['backlash_um']:.4g} µm, transmission error {phys['error_um']:.3g} µm")

# %% [markdown]
# ## A speed sweep in rpm, with the dynamic factor
#
# Every speed from rest, `transient` mesh periods discarded, `periods` recorded, at the file's torque,
# backlash and error. The dynamic factor is the largest dynamic mesh force $F_k = K(\tau) f(X)$ over the
# recorded periods divided by the static tooth force at the same torque, the largest force of the
# quasi-static limit (`analysis.dynamic_factor`, `model.static_load`): $K_v \to 1$ as the speed goes to zero.
# The dashed lines mark gearlib's resonance speed and ISO's $n_{E1}$.

# %%
lo, hi = rpm_range if rpm_range is not None else (0.05 * scales["rpm"], 1.6 * scales["rpm"])
rpm = np.linspace(lo, hi, n_speed)
ds = sweep(point, "Omega", physical_fields(gear, point.b_n, rpm=rpm)["Omega"], transient=transient,
           periods=periods, progress=False).assign_coords(rpm=("Omega", rpm))
resonances = {"Ω = 1 (gearlib)": scales["rpm"], "$n_{E1}$ (ISO 6336-1)": cmp["iso6336_n_E1_rpm"]}
fig = plots.dynamic_factor_curve(ds, x="rpm", max_kv=max_kv, title=f"{name}: dynamic factor over speed",
                                 resonances=resonances)
display(Image(plots.save(fig, f"{fig_dir}/{name}_dynamic_factor", formats=formats)[0], width=640))
fig = plots.bifurcation(ds.swap_dims(Omega="rpm"), param="rpm", color_by="impact")
with plots.style():
    fig.axes[0].set_title(f"{name}: Poincaré X over speed, coloured by impact state", loc="left")
display(Image(plots.save(fig, f"{fig_dir}/{name}_bifurcation", formats=formats)[0], width=640))
kv = ds.dynamic_factor.values
i = int(np.nanargmax(kv))
print(f"largest K_v = {kv[i]:.2f} at {rpm[i]:.0f} rpm (Ω = {float(ds.Omega[i]):.3f}, {ds.impact.values[i]} impact); "
      f"K_v at the lowest speed {kv[0]:.3f}; impact states: "
      + ", ".join(f"{k} {v}" for k, v in zip(*np.unique(ds.impact.values, return_counts=True))))

# %% [markdown]
# ## Operating maps: speed × backlash and speed × torque, the safe region outlined
#
# Every cell as `python -m gearlib state` computes it (motion by the labelling rule on the Poincaré points
# and the largest Lyapunov exponent, impact state from the extremes, dynamic factor), first over backlash at
# the file's torque, then over torque at the file's backlash. The black outline encloses the safe cells:
# periodic P1, no double-sided impact, $K_v$ below `max_kv`.

# %%
bl = backlash_range if backlash_range is not None else (phys["backlash_um"] / 4, 4 * phys["backlash_um"])
tq = torque_range if torque_range is not None else (phys["pinion_torque_Nm"] / 5, 2 * phys["pinion_torque_Nm"])
kw = dict(params=point, transient=transient, periods=periods, lle_transient=0, lle_periods=lle_periods,
          progress=False)
rpm_map = np.linspace(lo, hi, n_map_rpm)
maps = {"backlash": operating.operating_map(rpm_map, backlash_um=np.linspace(*bl, n_map_y), **kw),
        "torque": operating.operating_map(rpm_map, torque_Nm=np.linspace(*tq, n_map_y), **kw)}
for what, m in maps.items():
    fig = plots.operating_map_plot(m, max_kv=max_kv, title=f"{name}: motion and impact over speed × {what}")
    display(Image(plots.save(fig, f"{fig_dir}/{name}_map_{what}", formats=formats)[0], width=640))
    fig = plots.dynamic_factor_map_plot(m, max_kv=max_kv, title=f"{name}: dynamic factor over speed × {what}")
    display(Image(plots.save(fig, f"{fig_dir}/{name}_map_{what}_kv", formats=formats)[0], width=640))

# %% [markdown]
# ## The safe windows
#
# For every backlash (torque) row, the speed intervals of consecutive safe cells (`operating.safe_windows`,
# what `operating-map` prints), and the worst cell of each map (the largest dynamic factor).

# %%
for what, m in maps.items():
    report = operating.operating_report(m, max_kv)
    y = report["y"]
    unit = "µm" if y == "backlash_um" else "N·m"
    display(pd.DataFrame({f"{y.split('_')[0]} [{unit}]": [row[y] for row in report["safe"]],
                          "safe speeds [rpm]": [", ".join(f"{a:.0f}–{b:.0f}" for a, b in row["rpm"]) or "none"
                                                for row in report["safe"]]}))
    w = report["worst"]
    display(Markdown(f"**{what} map**: {report['safe_cells']} of {report['cells']} cells safe; worst cell "
                     f"{w['rpm']:.0f} rpm, {w[y]:.4g} {unit}: {w['motion']}, {w['impact']} impact, "
                     f"K_v = {w['dynamic_factor']:.2f} (largest mesh force {w['max_dynamic_force_N'] / 1e3:.3g} kN)"))

# %%
print(f"notebook computed in {time.perf_counter() - t_start:.0f} s")
