"""The semi-active models: laws in [cmin, cmax], dissipative dampers, the passive limit."""

import numpy as np
import pytest
import sympy as sp

import runner
from derive import models
from runner.roads import ISO8608, Bump, Step

LAWS = ("skyhook_onoff", "skyhook_clipped", "groundhook", "hybrid")
# on-off switching needs the runner's switching support (not yet): the continuous-force
# laws are integrated here on the bump; the on-off law is checked on its law alone.
INTEGRABLE = ("skyhook_clipped", "groundhook", "hybrid")


@pytest.mark.parametrize("name", LAWS)
def test_the_law_stays_in_its_bounds_and_only_dissipates(name):
    law = sp.lambdify([models.vs, models.vu, models.cmin, models.cmax, models.Csky, models.Cgnd,
                       models.alpha], models.SWITCHING[name], "math")
    rng = np.random.default_rng(7)
    for vs, vu in rng.normal(0, 1, (2000, 2)):
        c = law(vs, vu, 300.0, 10000.0, 1500.0, 1500.0, 0.4)
        assert 300.0 <= c <= 10000.0
        force = -c * (vs - vu)  # on the sprung mass
        assert force * (vs - vu) <= 0.0


@pytest.mark.parametrize("name", INTEGRABLE)
@pytest.mark.parametrize("road", [Bump(0.05, 1.0, 10.0, t0=0.1), ISO8608("C", 20.0, 100.0)],
                         ids=["bump", "iso8608-C"])
def test_dissipativity_and_bounds_along_a_road(name, road):
    sol = runner.simulate(name, road, 2.0, t_eval=np.linspace(0, 2, 2001))
    assert sol.success
    v_rel = sol["vs"] - sol["vu"]
    force = sol.outputs["damper_force"]
    assert np.all(force * v_rel <= 1e-12)
    moving = np.abs(v_rel) > 1e-6
    c = -force[moving] / v_rel[moving]
    assert np.all(c >= 300.0 * (1 - 1e-9)) and np.all(c <= 10000.0 * (1 + 1e-9))


@pytest.mark.parametrize("name", LAWS)
def test_with_cmin_equal_to_cmax_the_model_is_the_passive_one(name):
    params = {"cmin": 2500.0, "cmax": 2500.0, "Cs": 2500.0}
    sol = runner.simulate(name, Bump(0.05, 1.0, 10.0, t0=0.1), 2.0, params=params,
                          t_eval=np.linspace(0.1, 2, 50), rtol=1e-10, atol=1e-13)
    ref = runner.simulate("passive", Bump(0.05, 1.0, 10.0, t0=0.1), 2.0, params=params,
                          t_eval=np.linspace(0.1, 2, 50), rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(sol.y, ref.y, rtol=0, atol=1e-9)


def test_cmin_above_cmax_is_refused():
    with pytest.raises(ValueError, match="cmin, cmax: expected cmin <= cmax"):
        runner.simulate("skyhook_onoff", Step(0.1), 1.0, params={"cmin": 5000.0, "cmax": 100.0})
