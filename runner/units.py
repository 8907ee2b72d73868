"""The unit of every named quantity of a result: states, outputs, parameters, road fields,
metrics and counters (for axis labels and data-variable attributes)."""

from __future__ import annotations

from ._library import MANIFEST, PARAMETER_INFO
from .roads import Road

#: the metrics of runner.metrics and of sweeps, and their units
METRIC_UNITS: dict[str, str] = {
    "peak_xs": "m", "peak_xu": "m", "max_deflection": "m",
    "rms_body_acc": "m/s^2", "rms_body_acc_wk": "m/s^2", "rms_deflection": "m",
    "rms_tire_deflection": "m", "rms_dynamic_tire_load": "N", "travel_exceeded": "m",
    "lift_off": "-", "min_tire_force": "N", "static_load": "N", "settling_time": "s",
}
#: the integration counters and status of a sweep's points (numbers, no unit)
COUNTERS = ("nfev", "naccept", "nreject", "nslide", "status")
_UNITS: dict[str, str] = {
    **{s["name"]: s["unit"] for s in MANIFEST["states"]},
    **{s["name"]: s["unit"] for s in MANIFEST["inputs"]},
    **{o["name"]: o["unit"] for o in MANIFEST["outputs"]},
    **{name: p["unit"] for name, p in PARAMETER_INFO.items()},
    **METRIC_UNITS,
    **dict.fromkeys(COUNTERS, "-"),
    "t": "s",
}


def unit(name: str, road: Road | None = None) -> str:
    """The unit of ``name`` (a road field of ``road`` first); "" when it has none known."""
    if road is not None and name in type(road).units:
        return type(road).units[name]
    return _UNITS.get(name, "")


def label(name: str, road: Road | None = None) -> str:
    """An axis label: ``name [unit]``."""
    u = unit(name, road)
    return f"{name} [{u}]" if u else name
