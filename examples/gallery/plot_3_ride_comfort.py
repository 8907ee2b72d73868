"""
Ride comfort and road holding of every law on an ISO 8608 road
==============================================================

Each model on the same random road, an ISO 8608 class C road driven at 20 m/s
(1200 m of it: 60 s before it repeats), its damping gain swept: the passive
``Cs``, the sky-hook's and the clipped sky-hook's ``Csky``, the ground-hook's
``Cgnd``, the on-off law's ``cmax``, and the hybrid law's blend ``alpha``
between sky-hook and ground-hook. ``sweep(..., metrics=True)`` reduces each
point to the metrics of :func:`runner.metrics` (from ``t_start = 5`` s, after
the start-up transient): comfort is the ISO 2631-1 Wk-weighted RMS body
acceleration, road holding the RMS dynamic tyre load. Lower is better for
both, so the lower left is the better corner.

For the two linear models :func:`runner.stationary_metrics` gives the exact
stationary values on the continuous ISO 8608 spectrum (the lines through their
markers), which the 60-second runs approach.
"""

import matplotlib.pyplot as plt
import numpy as np

import runner
from runner.roads import ISO8608

road = ISO8608("C", speed=20.0, length=1200.0, seed=1)
gains = np.geomspace(300.0, 10000.0, 8)
sweeps = {  # model -> its swept gain and values
    "passive": ("Cs", gains),
    "skyhook": ("Csky", gains),
    "skyhook_onoff": ("cmax", np.geomspace(500.0, 10000.0, 8)),  # cmax > cmin = 300
    "skyhook_clipped": ("Csky", gains),
    "groundhook": ("Cgnd", gains),
    "hybrid": ("alpha", np.linspace(0.0, 1.0, 8)),
}

fig, ax = plt.subplots(figsize=(7, 5), layout="constrained")
for model, (name, values) in sweeps.items():
    res = runner.sweep(model, road, 60.0, {name: values}, metrics=True, t_start=5.0)
    x, y = res["rms_body_acc_wk"], res["rms_dynamic_tire_load"]
    linear = model in ("passive", "skyhook")
    (line,) = ax.plot(x, y, "o-" if not linear else "o", lw=0.8, ms=4,
                      label=f"{model}: {name} {values[0]:g} to {values[-1]:g}")
    ax.plot(x[0], y[0], "o", ms=9, mfc="none", color=line.get_color())  # the lowest value
    if linear:
        exact = [runner.stationary_metrics(model, road, params={name: v}) for v in values]
        ax.plot([e["rms_body_acc_wk"] for e in exact],
                [e["rms_dynamic_tire_load"] for e in exact], "-", color=line.get_color())
ax.set_xlabel("rms_body_acc_wk [m/s^2] (comfort)")
ax.set_ylabel("rms_dynamic_tire_load [N] (road holding)")
ax.set_title("ISO 8608 class C at 20 m/s; a circle marks each gain's lowest value",
             fontsize=9)
ax.grid(alpha=0.3)
ax.legend(fontsize=8)

# %%
# At the paper's values (``runner.PAPER_PARAMS``), one run of each quarter-car model:

QUARTER_CARS = ("passive", "skyhook", "skyhook_onoff", "skyhook_clipped", "groundhook", "hybrid")
for model in QUARTER_CARS:
    m = runner.metrics(runner.simulate(model, road, 60.0), t_start=5.0)
    line = (f"{model:16s} Wk-weighted body acc. {m['rms_body_acc_wk']:.3f} m/s^2, "
            f"tyre load {m['rms_dynamic_tire_load']:4.0f} N")
    if model in ("passive", "skyhook"):
        exact = runner.stationary_metrics(model, road)
        line += f" (stationary: {exact['rms_body_acc_wk']:.3f})"
    print(line)

plt.show()
