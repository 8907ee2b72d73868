"""
A C program that reuses generated/
==================================

``generated/`` is plain C99: a program includes ``quartercar.h`` and compiles
``quartercar_casadi.c`` and ``quartercar_wrappers.c`` with its own code, with
no Python and no CasADi. ``examples/c/step_response.c`` (``make example``)
integrates the passive model with fixed-step RK4 over a road step and prints
its response as CSV:

.. literalinclude:: ../../examples/c/step_response.c
   :language: c

Where a C compiler is found, this example compiles it, runs it and plots its
output against :func:`runner.simulate` (adaptive Dormand-Prince, tight
tolerances).
"""

import io
import shutil
import subprocess
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import runner
from runner.roads import Step

ROOT = Path(runner.__file__).resolve().parents[1]  # the repository (installed in place)
compiler = shutil.which("cc") or shutil.which("gcc")
data = None  # the program's output, where it runs
if compiler is None:
    print("no C compiler (cc or gcc): the program is not run")
else:
    generated = ROOT / "generated"
    with tempfile.TemporaryDirectory() as folder:
        exe = Path(folder) / "step_response"
        subprocess.run([compiler, "-std=c99", "-O2", f"-I{generated}",
                        str(ROOT / "examples" / "c" / "step_response.c"),
                        str(generated / "quartercar_casadi.c"),
                        str(generated / "quartercar_wrappers.c"), "-lm", "-o", str(exe)],
                       check=True)
        out = subprocess.run([str(exe), "0.1", "3"], check=True, capture_output=True,
                             text=True).stdout
    print(out[:out.index("\n", 200)] + "\n...")
    data = np.genfromtxt(io.StringIO(out), delimiter=",", names=True)

# %%
# The same step in :func:`runner.simulate`, with the program's response over it:

sol = runner.simulate("passive", Step(0.1), 3.0, t_eval=np.linspace(0.0, 3.0, 301),
                      rtol=1e-10, atol=1e-13)
fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
for name in ("xs", "xu"):
    ax.plot(sol.t, sol[name], lw=3, alpha=0.4, label=f"{name}, runner.simulate")
if data is not None:
    for name in ("xs", "xu"):
        ax.plot(data["t"], data[name], "k--", lw=1)
    ax.lines[-1].set_label("the C program (RK4, h = 1e-4 s)")
    print("largest difference from runner.simulate: "
          f"{np.max(np.abs(data['xs'] - sol['xs'])):.1e} m (xs)")
ax.set_xlabel("time t [s]")
ax.set_ylabel("xs, xu [m]")
ax.set_title("passive on a 0.1 m step", fontsize=9)
ax.grid(alpha=0.3)
ax.legend(fontsize=8)

plt.show()
