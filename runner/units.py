"""The unit of every named quantity of a result: states, inputs, outputs, parameters, road
fields, metrics and counters (for axis labels and data-variable attributes)."""

from __future__ import annotations

from ._library import MODEL_INFO, PARAMETER_INFO
from .roads import Road

#: the integration counters and status of a sweep's points (numbers, no unit)
COUNTERS = ("nfev", "naccept", "nreject", "nslide", "status")
_FIXED: dict[str, str] = {"travel_exceeded": "m", "lift_off": "-", "settling_time": "s",
                          **dict.fromkeys(COUNTERS, "-"), "t": "s"}
#: the prefixes of a sweep's grid name that say what it varies: a road field, a parameter
ROAD_PREFIX, PARAMS_PREFIX = "road.", "params."
#: metric prefixes whose unit is that of the quantity after them
_OF = ("peak_", "max_", "rms_")
#: metric prefixes of tyre loads [N]
_LOADS = ("rms_dynamic_tire_load", "min_tire_force", "static_load")


def _quantities() -> dict[str, str]:
    """Name -> unit of every model's states, inputs, outputs and parameters."""
    out = {name: p["unit"] for name, p in PARAMETER_INFO.items()}
    for info in MODEL_INFO.values():
        for key in ("states", "inputs", "outputs", "parameter_info"):
            out |= {entry["name"]: entry["unit"] for entry in info[key]}
    return out


def unit(name: str, road: Road | None = None) -> str:
    """The unit of ``name`` (a road field of ``road`` first, unless it is a grid name
    prefixed ``params.``); "" when it has none known."""
    fields = {} if road is None or isinstance(road, tuple) else type(road).units
    if name.startswith(ROAD_PREFIX):
        return fields.get(name.removeprefix(ROAD_PREFIX), "")
    if name.startswith(PARAMS_PREFIX):
        name = name.removeprefix(PARAMS_PREFIX)
    elif name in fields:
        return fields[name]
    if name in _FIXED:
        return _FIXED[name]
    if name.startswith(_LOADS):
        return "N"
    known = _quantities()
    if name in known:
        return known[name]
    for prefix in _OF:
        if name.startswith(prefix):
            return known.get(name.removeprefix(prefix).removesuffix("_wk"), "")
    return ""


def label(name: str, road: Road | None = None) -> str:
    """An axis label: ``name [unit]``."""
    u = unit(name, road)
    return f"{name} [{u}]" if u else name
