"""A model defined as a user would: the quarter car with a seat, registered and checked.

Run ``python examples/user_model.py``. It writes the 3-DOF quarter car with a
seat-and-driver mass with the public derive API, registers it as
``my_quarter_seat`` (derived, generated and compiled once; cached by hash in
the user cache), simulates it, and compares it with the shipped ``quarter_seat``.
"""

from __future__ import annotations

import numpy as np

import runner
from derive.freebody import Body, Frame, LinearDamper, LinearSpring, force_on
from derive.parameters import Parameter
from derive.spec import Input, ModelDefinition, Output, acceleration


def definition(name: str = "my_quarter_seat") -> ModelDefinition:
    """The quarter car with a seat: sprung, unsprung and seat masses (states xs, xu, xh)."""
    params = {p.name: p for p in (
        Parameter("Ms", "kg", "sprung mass", 315.0),
        Parameter("Mu", "kg", "unsprung mass", 37.5),
        Parameter("Mh", "kg", "seat-and-driver mass", 80.0),
        Parameter("Ks", "N/m", "suspension stiffness", 29500.0),
        Parameter("Cs", "N s/m", "suspension damping", 1500.0, minimum_inclusive=True),
        Parameter("Kt", "N/m", "tyre stiffness", 210000.0),
        Parameter("Kh", "N/m", "seat stiffness", 50000.0),
        Parameter("Ch", "N s/m", "seat damping", 1200.0, minimum_inclusive=True),
    )}
    s = {n: p.symbol for n, p in params.items()}
    sprung = Body("sprung mass", s["Ms"], "xs", "vs")
    unsprung = Body("unsprung mass", s["Mu"], "xu", "vu")
    seat = Body("seat", s["Mh"], "xh", "vh")
    road_input = Input("xr", "m", "road under the tyre")
    road = Frame("road", road_input.symbol, None)
    tyre = LinearSpring("tyre", s["Kt"], unsprung, road)
    return ModelDefinition(
        name=name, description="quarter car with a seat, defined by a user",
        bodies=(sprung, unsprung, seat), frames=(road,),
        elements=(LinearSpring("suspension spring", s["Ks"], sprung, unsprung),
                  LinearDamper("suspension damper", s["Cs"], sprung, unsprung), tyre,
                  LinearSpring("seat spring", s["Kh"], seat, sprung),
                  LinearDamper("seat damper", s["Ch"], seat, sprung)),
        inputs=(road_input,), parameters=tuple(params.values()),
        outputs=(Output("seat_acc", "m/s^2", "seat acceleration", acceleration(seat), "comfort"),
                 Output("body_acc", "m/s^2", "body acceleration", acceleration(sprung),
                        "comfort"),
                 Output("deflection", "m", "suspension deflection",
                        sprung.position - unsprung.position, "deflection"),
                 Output("tire_force", "N", "dynamic tyre force", force_on(tyre, unsprung),
                        "tire_force")))


def main() -> float:
    """Register, simulate, compare with ``quarter_seat``; returns the largest difference [m]."""
    name = runner.register(definition())
    road = runner.roads.Bump(0.05, 2.0, 10.0)
    mine = runner.simulate(name, road, 3.0, rtol=1e-10, atol=1e-12)
    shipped = runner.simulate("quarter_seat", road, 3.0, rtol=1e-10, atol=1e-12)
    t = np.linspace(0.0, 3.0, 301)
    worst = float(np.max(np.abs(mine.sol(t) - shipped.sol(t))))
    print(f"{name}: {mine.naccept} steps; largest difference from quarter_seat "
          f"{worst:.2e} m; seat Wk RMS {runner.metrics(mine)['rms_seat_acc_wk']:.4f} m/s^2")
    return worst


if __name__ == "__main__":
    main()
