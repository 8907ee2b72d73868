"""Property-based checks (hypothesis) of the compiled models over their parameter ranges."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import runner

positive = st.floats(min_value=1.0, max_value=1e6, allow_nan=False)
damping = st.floats(min_value=0.0, max_value=2e4, allow_nan=False)
PARAMS = st.fixed_dictionaries({
    "Ms": st.floats(50, 2000), "Mu": st.floats(5, 200), "Ks": positive, "Kt": positive,
    "Cs": damping, "Csky": damping, "Cgnd": damping, "alpha": st.floats(0, 1),
    "cmin": st.floats(0, 1000), "cmax": st.floats(1000, 2e4),
    "Mh": st.floats(20, 200), "Kh": positive, "Ch": damping, "Mb": st.floats(100, 3000),
    "Iy": st.floats(100, 5000), "lf": st.floats(0.5, 2.0), "lr": st.floats(0.5, 2.0),
    "Muf": st.floats(5, 200), "Mur": st.floats(5, 200), "Ksf": positive, "Ksr": positive,
    "Csf": damping, "Csr": damping, "Ktf": positive, "Ktr": positive,
    "x_def_max": st.floats(0.01, 0.3), "Kbs": st.floats(0, 1e7), "g": st.floats(0.1, 100),
})
#: the models with the quarter car's states and its suspension damper
QUARTER_CARS = [m for m in runner.MODELS
                if runner.MANIFEST["models"][runner.MODELS.index(m)]["states"]
                == runner.MANIFEST["models"][0]["states"]]


@settings(max_examples=60, deadline=None)
@given(params=PARAMS, height=st.floats(-0.5, 0.5), model=st.sampled_from(runner.MODELS))
def test_a_level_car_on_a_level_road_stays_put(params, height, model):
    f = runner.rhs(model)
    info = runner.MANIFEST["models"][runner.MODELS.index(model)]
    p = [params[n] for n in f.parameter_names]
    heights = [height if s["unit"] == "m" else 0.0 for s in info["states"]]  # no pitch
    xdot = f(np.array(heights), np.full(len(info["inputs"]), height), p)
    np.testing.assert_allclose(xdot, 0.0, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(params=PARAMS, state=st.lists(st.floats(-2, 2), min_size=4, max_size=4),
       model=st.sampled_from(QUARTER_CARS))
def test_the_suspension_damper_never_supplies_energy(params, state, model):
    p = [params[n] for n in runner.rhs(model).parameter_names]
    y = runner.outputs(model)(np.array(state), np.zeros(1), p)
    damper_force = y[runner.OUTPUT_NAMES.index("damper_force")]
    assert damper_force * (state[2] - state[3]) <= 1e-9
