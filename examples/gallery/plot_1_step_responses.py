"""
The paper's step responses: passive against sky-hook
=====================================================

The paper's figures 4 to 8 drive both quarter cars from rest over a road step of
0.3 m: the passive suspension (eqs. 1-2, damping ``Cs``) and the ideal sky-hook
(eqs. 3-4, ``Csky`` with ``alpha = 0.5``), first with ``Cs = Csky = 1500`` N s/m,
then with 10000 N s/m. Each run is one :func:`runner.simulate`, plotted with
:meth:`runner.Solution.plot`.
"""

import matplotlib.pyplot as plt
import numpy as np

import runner
from runner.roads import Step

road = Step(0.3)
t = np.linspace(0.0, 3.0, 1501)  # the dense output at these times

fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True, layout="constrained")
for column, damping in enumerate((1500.0, 10000.0)):
    params = {"Cs": damping, "Csky": damping, "alpha": 0.5}
    for model, style in (("passive", {"color": "tab:red"}), ("skyhook", {"color": "black"})):
        sol = runner.simulate(model, road, 3.0, params=params, strict=False, t_eval=t)
        for row, name in enumerate(("xs", "xu")):
            ax = sol.plot([name], ax=axes[row, column])
            ax.lines[-1].set(label=model, **style)
    for row, mass in enumerate(("sprung", "unsprung")):
        axes[row, column].set_title(f"{mass} mass, Cs = Csky = {damping:.0f} N s/m", fontsize=9)
        axes[row, column].legend()
    axes[0, column].set_xlabel("")

# %%
# The peaks, as the paper compares them (figures 4, 5, 6 and 8):

for damping in (1500.0, 10000.0):
    params = {"Cs": damping, "Csky": damping, "alpha": 0.5}
    for model in ("passive", "skyhook"):
        m = runner.metrics(runner.simulate(model, road, 3.0, params=params, strict=False))
        print(f"{model:8s} at {damping:5.0f} N s/m: peak xs {m['peak_xs']:.4f} m, "
              f"peak xu {m['peak_xu']:.4f} m, settles after {m['settling_time']:.2f} s")

plt.show()
