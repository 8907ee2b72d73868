"""
An FMU simulated with FMPy
==========================

:func:`runner.fmu.build` writes an FMI 2.0 Model Exchange FMU of a model, a
registered one included (``make fmu`` writes one of each shipped model to
``fmu/``). Any FMI tool can simulate it; here FMPy's CVode integrates the on-off
sky-hook FMU, whose three event indicators let the solver locate the law's
switches, over a 0.1 m road step given as the FMU's input ``xr``. The runner's
:func:`runner.simulate` of the same model gives the same trajectory.
"""

import tempfile

import fmpy
import matplotlib.pyplot as plt
import numpy as np

import runner
from runner.roads import Step

model = "skyhook_onoff"
signal = np.array([(0.0, 0.1), (3.0, 0.1)], dtype=[("time", float), ("xr", float)])
with tempfile.TemporaryDirectory() as folder:
    fmu = runner.fmu.build(model, folder)
    description = fmpy.read_model_description(str(fmu))  # what the FMU declares
    res = fmpy.simulate_fmu(str(fmu), stop_time=3.0, input=signal, output=["xs", "xu"],
                            solver="CVode", relative_tolerance=1e-8,
                            output_interval=0.005)

print(f"{description.modelName}: {description.description}")
print(f"{description.numberOfContinuousStates} continuous states, "
      f"{description.numberOfEventIndicators} event indicators")
for variable in description.modelVariables:
    if variable.causality in ("input", "output"):
        print(f"  {variable.causality:6s} {variable.name:10s} [{variable.unit}] "
              f"{variable.description}")

# %%
# The runner's simulation of the same model on the same road, at FMPy's output times.
# FMPy reports an event time twice (before and after the event): the dense output's
# value is the same at both.

sol = runner.simulate(model, Step(0.1), 3.0, t_eval=res["time"], rtol=1e-8, atol=1e-11)

fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True, layout="constrained")
for name, color in (("xs", "tab:blue"), ("xu", "tab:orange")):
    top.plot(res["time"], res[name], color=color, lw=3, alpha=0.4, label=f"{name}, FMPy")
    top.plot(sol.t, sol[name], color=color, ls="--", label=f"{name}, runner.simulate")
    bottom.plot(sol.t, res[name] - sol[name], color=color, label=name)
top.set_ylabel("displacement [m]")
top.set_title(f"{model} FMU on a 0.1 m step", fontsize=9)
top.legend(fontsize=8)
bottom.set_xlabel("time t [s]")
bottom.set_ylabel("FMPy - runner [m]")
bottom.legend(fontsize=8)
for ax in (top, bottom):
    ax.grid(alpha=0.3)
print(f"largest difference: {np.max(np.abs(res['xs'] - sol['xs'])):.2e} m (xs), "
      f"{np.max(np.abs(res['xu'] - sol['xu'])):.2e} m (xu)")

plt.show()
