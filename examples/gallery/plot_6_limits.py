"""
Bump stops and a wheel that flies
=================================

The paper's 0.3 m step lifts the wheel off the road and runs the suspension
past its 0.1 m travel limit, which its linear model cannot show. The model
``passive_limits`` is the paper's passive quarter car with bump stops (stiffness
``Kbs``) beyond +-``x_def_max`` and a tyre that only pushes: where the linear
tyre would pull, the wheel flies. It is integrated mode by mode, each contact and
lift-off located on the dense output; ``tire_contact`` and ``bump_stop_force``
are among its outputs.
"""

import matplotlib.pyplot as plt
import numpy as np

import runner
from runner.roads import Step

road = Step(0.3)
t = np.linspace(0.0, 3.0, 3001)
linear = runner.simulate("passive", road, 3.0, t_eval=t)
limits = runner.simulate("passive_limits", road, 3.0, t_eval=t)

fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True, layout="constrained")
for sol, label, style in ((linear, "passive (linear)", "-"),
                          (limits, "passive_limits", "--")):
    axes[0].plot(sol.t, sol["xs"], style, label=f"xs, {label}")
    axes[0].plot(sol.t, sol["xu"], style, label=f"xu, {label}")
    axes[1].plot(sol.t, sol.outputs["deflection"], style, label=label)
axes[0].set_ylabel("displacement [m]")
axes[0].legend(fontsize=8, ncol=2)
x_def_max = runner.default_params("passive_limits")["x_def_max"]
for limit in (x_def_max, -x_def_max):
    axes[1].axhline(limit, color="0.5", lw=0.8, ls=":")
axes[1].set_ylabel("deflection xs - xu [m]")
axes[1].legend(fontsize=8)
axes[2].plot(limits.t, limits.outputs["bump_stop_force"] / 1000, label="bump-stop force [kN]")
axes[2].fill_between(limits.t, 0, 50 * (1 - limits.outputs["tire_contact"]), color="tab:orange",
                     alpha=0.3, step="mid", label="wheel airborne")
axes[2].set_ylabel("force [kN]")
axes[2].set_xlabel("time t [s]")
axes[2].legend(fontsize=8)

# %%
# Its metrics add the airborne time, the bump-stop impacts and the largest
# stop force:

m = runner.metrics(runner.simulate("passive_limits", road, 3.0))
print(f"airborne for {m['airborne_time']:.3f} s, {m['bump_stop_impacts']:.0f} bump-stop "
      f"impacts, up to {m['peak_bump_stop_force'] / 1000:.1f} kN")

plt.show()
