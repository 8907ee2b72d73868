"""Beyond the paper: frequency responses, every model on standard roads, and the
comfort against road-holding trade-off of each semi-active law."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..frequency import OUTPUTS, frequency_response
from ..metrics import metrics
from ..params import merged
from ..roads import ISO8608, Bump, Road, Step
from ..simulation import simulate, sweep

#: (label, model, the parameter swept) of the trade-off figure
TRADE_OFF_LAWS = (
    ("ideal sky-hook", "skyhook", "Csky"),
    ("on-off sky-hook", "skyhook_onoff", "cmax"),
    ("clipped sky-hook", "skyhook_clipped", "Csky"),
    ("ground-hook", "groundhook", "Cgnd"),
    ("hybrid (alpha = 0.5, Cgnd = 1500)", "hybrid", "Csky"),
)
TABLE_METRICS = ("rms_body_acc_wk", "rms_deflection", "rms_dynamic_tire_load", "lift_off")


@dataclass(frozen=True)
class BeyondConfig:
    """Settings of the beyond-the-paper studies."""

    speed: float = 20.0  # m/s
    iso_length: float = 100.0  # m of profile: 5 s at 20 m/s
    iso_classes: tuple[str, ...] = ("B", "C", "D")
    trade_off_class: str = "C"
    trade_off_values: tuple[float, ...] = (500.0, 1000.0, 2000.0, 4000.0, 7000.0, 10000.0)
    freqs: tuple[float, ...] = tuple(np.geomspace(0.1, 30.0, 200))

    @classmethod
    def quick(cls) -> BeyondConfig:
        """Small, for tests."""
        return cls(iso_length=60.0, iso_classes=("C",), trade_off_values=(1000.0, 6000.0),
                   freqs=tuple(np.geomspace(0.1, 30.0, 40)))


@dataclass
class Beyond:
    """The numbers of the beyond-the-paper section."""

    config: BeyondConfig
    bode: dict[tuple[str, str], np.ndarray]  # (model, output) -> |H|
    roads: list[str]
    table: dict[tuple[str, str], dict[str, float]]  # (model, road) -> metrics
    trade_off: dict[str, dict[str, np.ndarray]]  # law label -> x, y, values


def _roads(c: BeyondConfig) -> dict[str, tuple[Road, float]]:
    roads = {
        "paper step 0.1 m": (Step(0.1), 3.0),
        f"bump 0.05 m x 2 m at {c.speed:g} m/s": (Bump(0.05, 2.0, c.speed, t0=0.1), 3.0),
    }
    for k in c.iso_classes:
        roads[f"ISO 8608 class {k} at {c.speed:g} m/s"] = (
            ISO8608(k, c.speed, c.iso_length, seed=1), c.iso_length / c.speed)
    return roads


def run_beyond(models: tuple[str, ...], config: BeyondConfig | None = None,
               params: dict | None = None) -> Beyond:
    """Frequency responses of the linear models, every model on every road, and the
    trade-off sweeps of the semi-active laws."""
    c = config or BeyondConfig()
    base = merged(params)
    freqs = np.asarray(c.freqs)
    bode = {(m, o): np.abs(frequency_response(m, freqs, params=base, output=o))
            for m in ("passive", "skyhook") for o in OUTPUTS}
    roads = _roads(c)
    table = {}
    for model in models:
        for name, (road, t_end) in roads.items():
            sol = simulate(model, road, t_end, params=base)
            if not sol.success:
                raise RuntimeError(f"{model} on {name}: {sol.message}")
            m = metrics(sol)
            table[(model, name)] = {k: m[k] for k in TABLE_METRICS} | {"nreject": sol.nreject}
    iso = ISO8608(c.trade_off_class, c.speed, c.iso_length, seed=1)
    t_end = c.iso_length / c.speed
    trade_off = {}
    for label, model, swept in TRADE_OFF_LAWS:
        res = sweep(model, iso, t_end, {swept: c.trade_off_values}, params=base, metrics=True,
                    progress=False)
        trade_off[label] = {"x": res["rms_body_acc_wk"], "y": res["rms_dynamic_tire_load"],
                            "values": np.asarray(c.trade_off_values), "swept": swept}
    return Beyond(c, bode, list(roads), table, trade_off)
