"""
A sweep: the sky-hook's peaks over Csky and alpha
=================================================

:func:`runner.sweep` integrates every point of a grid (the full Cartesian
product) as lanes of one batched Dormand-Prince run, and finds each point's
peaks on the dense output. Here the sky-hook (eqs. 3-4) on a 0.1 m step, the
paper's study 3 widened to a grid: 40 values of ``Csky`` times 21 of ``alpha``.
:meth:`runner.SweepResult.plot` draws a metric over two grid names as a heat
map.
"""

import matplotlib.pyplot as plt
import numpy as np

import runner
from runner.roads import Step

grid = {"Csky": np.linspace(500.0, 10000.0, 40), "alpha": np.linspace(0.0, 1.0, 21)}
res = runner.sweep("skyhook", Step(0.1), 3.0, grid)
print(res)

fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
res.plot("peak_xs", ax=left)
res.plot("peak_xu", ax=right)

# %%
# The same numbers shaped like the grid, one axis per grid name
# (:meth:`runner.SweepResult.grid`): where is the sprung mass's peak lowest?

peak = res.grid("peak_xs")
i, j = np.unravel_index(np.argmin(peak), peak.shape)
print(f"lowest peak xs {peak[i, j]:.4f} m at Csky = {res.axes['Csky'][i]:.0f} N s/m, "
      f"alpha = {res.axes['alpha'][j]:.2f}")

plt.show()
