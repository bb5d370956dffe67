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
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %%
# %matplotlib widget

# %% [markdown]
# # gearlib explorer
#
# Move a slider and the gear pair's motion is recomputed at once (fast compiled kernel): the four panels
# show the time-domain waveform, the spectrum, the phase diagram with the Poincaré points and the dynamic
# load; the line above them gives the motion state (period-*n*, chaos, quasi-periodic), the impact state
# and the largest Lyapunov exponent. Sliders update when released; a focused slider also takes the arrow
# keys, and its number can be typed over.
#
# Below the response: the bifurcation diagram for a chosen parameter and range (press **compute**).
# **Click on the diagram** to pick a value: the marker line moves there and the panels above show that
# point's response (the parameter's own slider moves the marker too). **Reproduce this** gives the exact
# `gearlib` calls and the command line for the state on screen.
#
# The figures are live matplotlib canvases (ipympl, enabled by `%matplotlib widget` above). Everything
# lives in `gearlib.explore` (`Explorer`); this notebook only starts it.

# %% tags=["parameters"]
import os

quick = os.environ.get("GEARLIB_QUICK") == "1"  # reduced resolution (make test)
load = "light"                                 # "light" (Fm/Fa = 0.5) or "heavy" (Fm/Fa = 2)
bifurcation_param = "Omega"                    # one of Omega, zeta, b, mu, Fm, Fa, phi
bifurcation_points = 41 if quick else 201

# %%
from gearlib.explore import Explorer

explorer = Explorer(load=load, bifurcation_param=bifurcation_param, bifurcation_points=bifurcation_points)
explorer.compute_bifurcation()
explorer

# %% [markdown]
# The state on screen, as code (the same text as **Reproduce this** in the app, at the time this cell
# runs):

# %%
print(explorer.reproduce())
explorer.timing
