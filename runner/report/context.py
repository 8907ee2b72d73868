"""The one context both report templates (Markdown and LaTeX) are rendered from.

The equations are ``sympy.latex`` of the very expressions that
``make derive`` turned into C (:func:`derive.models.derived`), so the report
and the code cannot drift apart.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import sympy as sp

from derive import models, parameters
from derive.freebody import FreeBodyModel, LinearDamper, force_on, generalized_force
from derive.tableau import HAIRER

from .beyond import Beyond
from .claims import FAILS, HOLDS, PARTLY, TRIVIAL, VERDICTS, Verdict
from .design_study import DesignStudy, bound_gap
from .figures import Figure
from .studies import SETTLING_BAND, Studies


def _accented(accent: str, latex: str) -> str:
    """``\\dot{x}_{s}`` (``accent`` "dot") of the symbol ``x_s``: the accent on its base."""
    base, _, index = latex.partition("_")
    return rf"\{accent}{{{base}}}" + (f"_{{{index.strip('{}')}}}" if index else "")


_NAMES = {
    **{p.symbol: p.tex for p in parameters.PARAMETERS},
    **{c.position: c.latex[0] for m in models.MODELS for c in m.mechanics.coordinates},
    **{c.velocity: _accented("dot", c.latex[0]) for m in models.MODELS
       for c in m.mechanics.coordinates},
    **{i.symbol: sp.latex(sp.Symbol(i.name[0] + "_" + i.name[1:])) for m in models.MODELS
       for i in m.inputs},
}


def tex(expr: sp.Expr) -> str:
    """LaTeX of a SymPy expression with the report's symbol names."""
    return sp.latex(expr, symbol_names=_NAMES)


@dataclass(frozen=True)
class Row:
    """A table row: cells as plain text."""

    cells: tuple[str, ...]


def _acceleration(coordinate: object) -> str:
    """The coordinate's second derivative: ``\\ddot{x}_{s}`` for ``x_s``."""
    return _accented("ddot", coordinate.latex[0])


def _grouped(expr: sp.Expr, symbols: tuple[sp.Symbol, ...]) -> sp.Expr:
    """``expr`` expanded, collected by the parameters and each coefficient factored."""
    terms = sp.collect(sp.expand(expr), list(symbols), evaluate=False)
    return sp.Add(*(k * sp.factor(v) for k, v in terms.items()))


@dataclass(frozen=True)
class ModelEquations:
    """A model's equations as the report shows them.

    A damper whose coefficient is a law of the state (a ``Piecewise``) is shown
    as a symbol (``c``) in the element table, the forces and the equations of
    motion, and the law once, as its own definitions: ``c`` first, then each
    piecewise term nested in it as ``q_1``, ``q_2``, ... (so that no display
    runs off the page).

    Attributes
    ----------
    elements : tuple
        The model's elements, each law replaced by its symbol.
    definitions : tuple of (sympy.Symbol, sympy.Expr)
        In display order; substituting them back in that order gives the law.
    equations : dict of body -> sympy.Expr
        ``M a`` of each body, with the laws' symbols.
    """

    elements: tuple
    definitions: tuple[tuple[sp.Symbol, sp.Expr], ...]
    equations: dict


def _law_definitions(symbol: sp.Symbol, law: sp.Expr, first: int) -> list:
    """``symbol = law``, the Piecewise terms nested in the law split off as q_first, ..."""
    nested = sorted((p for p in law.atoms(sp.Piecewise) if p != law), key=sp.count_ops)
    terms, outer = [], law
    for k, piece in enumerate(nested, start=first):
        q = sp.Symbol(f"q_{k}")
        outer = outer.xreplace({piece: q})
        terms = [(s, e.xreplace({piece: q})) for s, e in terms] + [(q, piece)]
    return [(symbol, outer), *terms]


def model_equations(name: str) -> ModelEquations:
    """The equations of model ``name`` as the report shows them (:class:`ModelEquations`)."""
    m = models.BY_NAME[name].mechanics
    laws = [e for e in m.elements
            if isinstance(e, LinearDamper) and e.coefficient.has(sp.Piecewise)]
    symbols = [sp.Symbol("c")] if len(laws) == 1 else \
        [sp.Symbol(f"c_{k}") for k in range(1, len(laws) + 1)]
    shown = {e: dataclasses.replace(e, coefficient=c) for e, c in zip(laws, symbols)}
    elements = tuple(shown.get(e, e) for e in m.elements)
    definitions = []
    for e, c in zip(laws, symbols):  # (the q_k are numbered across the laws)
        terms = sum(s.name.startswith("q_") for s, _ in definitions)
        definitions += _law_definitions(c, e.coefficient, terms + 1)
    shown_model = FreeBodyModel(m.name, m.bodies, m.frames, elements)
    equations = {c: generalized_force(shown_model, c) for c in m.coordinates}
    return ModelEquations(elements, tuple(definitions), equations)


def _ends_on(element: object, body: object) -> list:
    """The ends of ``element`` on ``body`` (its centre of mass or a point of it)."""
    return [end for end in (element.a, element.b)
            if end is body or getattr(end, "body", None) is body]


#: an equation longer than this much LaTeX is set one element per line
_LONG_EQUATION = 160


def _equation(c: object, shown: ModelEquations, collect: tuple) -> str:
    """The equation of motion of coordinate ``c`` in LaTeX: one line, or when that is long,
    one line per element's force (times its lever arm, for pitch) in an ``aligned`` block."""
    left = f"{tex(c.inertia)} {_acceleration(c)}"
    line = f"{left} = {tex(_grouped(shown.equations[c], collect))}"
    if len(line) <= _LONG_EQUATION:
        return line
    pieces = []
    for e in shown.elements:
        for end in (e.a, e.b):
            lever = sp.diff(end.height, c.position)
            if lever == 0:
                continue
            force = tex(_grouped(force_on(e, end), collect))
            piece = force if lever == 1 else rf"{tex(lever)} \left({force}\right)"
            sign = "" if not pieces else " - " if piece.startswith("-") else " + "
            pieces.append(sign + (piece.removeprefix("-").lstrip() if sign == " - " else piece))
    body = " \\\\ &\\quad".join(pieces)
    return rf"\begin{{aligned}} {left} &= {body} \end{{aligned}}"


def _kind(element: object) -> str:
    return "damper" if isinstance(element, LinearDamper) else "spring"


def _model_context(name: str) -> dict:
    definition = models.BY_NAME[name]
    m = definition.mechanics
    shown = model_equations(name)
    collect = (*definition.parameter_symbols, *(c for c, _ in shown.definitions))
    bodies = [{
        "name": body.name,
        "mass": tex(body.mass),
        "forces": [{"element": e.name, "kind": _kind(e), "force": tex(force_on(e, end))}
                   for e in shown.elements for end in _ends_on(e, body)],
        "equations": [_equation(c, shown, collect) for c in body.coordinates],
    } for body in m.bodies]
    elements = [{"name": e.name, "kind": _kind(e), "between": f"{e.a.name} and {e.b.name}",
                 "coefficient": tex(e.coefficient if isinstance(e, LinearDamper) else
                                    e.stiffness)}
                for e in shown.elements]
    return {"name": name, "description": definition.description, "bodies": bodies,
            "elements": elements,
            "definitions": [{"symbol": tex(c), "law": tex(law)} for c, law in shown.definitions],
            "parameters": ", ".join(p.name for p in definition.parameters)}


def _fmt(value: float, digits: int = 4) -> str:
    """A number for people: ``digits`` significant digits, five digits and more grouped in
    threes by a space (10 000, not 1e+04; 1500 stays), powers of ten only for the very
    small or large."""
    if not np.isfinite(value):
        return "inf" if value > 0 else "-inf" if value < 0 else "nan"
    magnitude = abs(value)
    if magnitude != 0 and (magnitude < 1e-4 or magnitude >= 1e9):
        return f"{value:.{digits}g}"
    rounded = float(f"{value:.{digits}g}")
    exponent = int(np.floor(np.log10(abs(rounded)))) if rounded else 0
    text = f"{rounded:,.{max(digits - exponent - 1, 0)}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return text.replace(",", " " if abs(rounded) >= 1e4 else "")


def validity_rows(studies: Studies) -> list[dict]:
    """Every scenario's check against the travel limit and lift-off (the CSV's rows)."""
    rows = []
    for s in studies.all():
        fixed = "".join(f", {k} = {_fmt(x)}" for k, x in s.fixed.items())
        for i, v in enumerate(s.values):
            m = {k: a[i] for k, a in s.metrics.items()}
            rows.append({"study": s.study, "model": s.model,
                         "point": f"{s.varied} = {_fmt(v)}{fixed}",
                         "height": v if s.varied == "height" else s.height, **m})
    return rows


def _validity(studies: Studies) -> tuple[list[Row], dict]:
    """The validity summary by study: counts and the worst scenario of each."""
    rows = validity_rows(studies)
    summary_rows = []
    for study in dict.fromkeys(r["study"] for r in rows):
        mine = [r for r in rows if r["study"] == study]
        deepest = max(mine, key=lambda r: r["max_deflection"])
        lowest = min(mine, key=lambda r: r["min_tire_force"])
        summary_rows.append(Row((
            study, str(len(mine)), str(sum(bool(r["travel_exceeded"]) for r in mine)),
            str(sum(bool(r["lift_off"]) for r in mine)),
            f"{_fmt(deepest['max_deflection'])} ({deepest['model']}, {deepest['point']})",
            f"{_fmt(lowest['min_tire_force'], 5)} ({lowest['model']}, {lowest['point']})"),
        ))
    summary = {"total": len(rows), "exceeded": sum(bool(r["travel_exceeded"]) for r in rows),
               "lifted": sum(bool(r["lift_off"]) for r in rows),
               "x_def_max": _fmt(studies.params["x_def_max"]),
               "static_load": _fmt(float(rows[0]["static_load"]), 5) if rows else "-"}
    return summary_rows, summary


def _limits_validity(limits: Studies) -> tuple[list[Row], dict]:
    """What the limit models do in the studies' scenarios, by study: how many lift the
    wheel (and the longest airborne time), how many hit the bump stops (and the most
    impacts, the largest stop force)."""
    rows = validity_rows(limits)
    out = []

    def where(r: dict) -> str:
        return f"{r['model']}, {r['point']}"

    for study in dict.fromkeys(r["study"] for r in rows):
        mine = [r for r in rows if r["study"] == study]
        longest = max(mine, key=lambda r: r["airborne_time"])
        most = max(mine, key=lambda r: r["bump_stop_impacts"])
        hardest = max(mine, key=lambda r: r["peak_bump_stop_force"])
        out.append(Row((
            study, str(len(mine)), str(sum(r["airborne_time"] > 0 for r in mine)),
            f"{_fmt(longest['airborne_time'], 3)} ({where(longest)})",
            str(sum(r["bump_stop_impacts"] > 0 for r in mine)),
            f"{int(most['bump_stop_impacts'])} ({where(most)})",
            f"{_fmt(hardest['peak_bump_stop_force'], 4)} ({where(hardest)})")))
    summary = {"total": len(rows), "airborne": sum(r["airborne_time"] > 0 for r in rows),
               "stops": sum(r["bump_stop_impacts"] > 0 for r in rows),
               "longest": _fmt(max(r["airborne_time"] for r in rows), 3),
               "most_impacts": str(int(max(r["bump_stop_impacts"] for r in rows))),
               "kbs": _fmt(limits.params["Kbs"]), "g": _fmt(limits.params["g"])}
    return out, summary


def _survival(verdicts: list[Verdict], limits: list[Verdict]) -> dict:
    """Which of the paper's claims survive the limits: the ids of those that hold (or hold
    in part) in both, that held and fail with limits, that fail or hold only trivially in
    the linear model and hold with limits, and that fail in both."""
    true = (HOLDS, PARTLY)
    groups: dict[str, list[str]] = {"survive": [], "fall": [], "gain": [], "still_fail": [],
                                    "other": []}
    for v, w in zip(verdicts, limits, strict=True):
        key = ("survive" if v.verdict in true and w.verdict in true else
               "fall" if v.verdict != FAILS and w.verdict == FAILS else
               "gain" if v.verdict in (FAILS, TRIVIAL) and w.verdict in true else
               "still_fail" if v.verdict == w.verdict == FAILS else "other")
        groups[key].append(v.claim.key)
    return {k: ", ".join(ids) if ids else "none" for k, ids in groups.items()} | {
        f"n_{k}": len(ids) for k, ids in groups.items()}


def _figures(figures: list[Figure], first: int) -> list[dict]:
    """Figures as the templates show them: name, number (in document order, as LaTeX
    numbers them) and the whole caption."""
    return [{"name": f.name, "number": first + k, "text": f.text}
            for k, f in enumerate(figures)]


def _beyond_context(extra: Beyond, figures: list[dict]) -> dict:
    order = [m.name for m in models.MODELS]
    models_in = sorted({m for m, _ in extra.table}, key=order.index)
    rows = []
    for road in extra.roads:
        for m in models_in:
            v = extra.table[(m, road)]
            exact = extra.stationary.get((m, road))
            stationary = ("-", "-", "-") if exact is None else (
                _fmt(exact["rms_body_acc_wk"], 3), _fmt(exact["rms_deflection"] * 1000, 3),
                _fmt(exact["rms_dynamic_tire_load"], 4))
            rows.append(Row((road, m, _fmt(v["rms_body_acc_wk"], 3), stationary[0],
                             _fmt(v["rms_deflection"] * 1000, 3), stationary[1],
                             _fmt(v["rms_dynamic_tire_load"], 4), stationary[2],
                             "yes" if v["lift_off"] else "no", str(int(v["nreject"])))))
    conv = extra.convergence
    final = ", ".join(f"{m} {metric.removeprefix('rms_').replace('_', ' ')} "
                      f"{(ratio - 1) * 100:+.2f} %" for (m, metric), ratio in conv.final.items())
    c = extra.config
    seat, half = extra.seat, extra.half_car
    best = int(np.argmin(seat.metrics["rms_seat_acc_wk"]))
    seat_context = {
        "road": seat.road, "dampings": ", ".join(_fmt(v) for v in seat.dampings),
        "best": _fmt(seat.dampings[best]),
        "best_seat": _fmt(seat.metrics["rms_seat_acc_wk"][best], 3),
        "best_body": _fmt(seat.metrics["rms_body_acc_wk"][best], 3),
        "softest": _fmt(seat.dampings[0]),
        "softest_above": bool(seat.metrics["rms_seat_acc_wk"][0]
                              > seat.metrics["rms_body_acc_wk"][0]),
        "rows": [Row((_fmt(ch), _fmt(seat.metrics["rms_seat_acc_wk"][k], 3),
                      _fmt(seat.metrics["rms_body_acc_wk"][k], 3)))
                 for k, ch in enumerate(seat.dampings)]}
    pitch = half.metrics["peak_theta"]
    half_context = {
        "road": half.road,
        "pitch_first": _fmt(pitch[0] * 1000, 3), "pitch_last": _fmt(pitch[-1] * 1000, 3),
        "speed_first": _fmt(half.speeds[0]), "speed_last": _fmt(half.speeds[-1]),
        "pitch_falls": bool(np.all(np.diff(pitch) < 0)),
        "rows": [Row((_fmt(v), _fmt(half.delays[k], 3),
                      _fmt(half.metrics["peak_zb"][k] * 1000, 3),
                      _fmt(half.metrics["peak_theta"][k] * 1000, 3),
                      _fmt(half.metrics["max_deflection_front"][k] * 1000, 3),
                      _fmt(half.metrics["max_deflection_rear"][k] * 1000, 3)))
                 for k, v in enumerate(half.speeds)]}
    return {"rows": rows, "figures": {f["name"]: f for f in figures},
            "seat": seat_context, "half_car": half_context,
            "speed": _fmt(c.speed), "iso_length": _fmt(c.iso_length),
            "iso_t_start": _fmt(c.iso_t_start), "iso_duration": _fmt(c.iso_length / c.speed),
            "convergence_road": conv.road, "convergence_final": final,
            "convergence_duration": _fmt(conv.t[-1]),
            "trade_off_class": c.trade_off_class,
            "gains": ", ".join(_fmt(v) for v in c.trade_off_values)}


def _design_context(study: DesignStudy, figures: list[dict]) -> dict:
    """The design section: the optimal designs' table, and where the paper's choices sit
    against the LQR bound."""
    rows = [Row((r["label"], r["domain"],
                 ", ".join(f"{k} = {_fmt(v, 4)}" for k, v in r["x"].items()),
                 _fmt(r["metrics"]["rms_body_acc_wk"], 3), _fmt(r["metrics"]["rms_body_acc"], 3),
                 _fmt(r["metrics"]["rms_deflection"] * 1000, 3),
                 _fmt(r["metrics"]["rms_dynamic_tire_load"], 4),
                 "yes" if r["success"] else "no", str(r["nsim"])))
            for r in study.designs]
    paper = []
    for label, (x, y) in study.paper.items():
        gap = bound_gap(study, x, y)
        paper.append({"label": label.removeprefix("paper: "), "comfort": _fmt(x, 3),
                      "holding": _fmt(y, 4),
                      "gap": "outside the bound's range" if not np.isfinite(gap) else
                      f"{abs(gap):.0%} {'more' if gap >= 0 else 'less'} RMS acceleration "
                      "than the bound at its tyre load"})
    infeasible = [r["label"] for r in study.designs if not r["success"]]
    c = study.config
    return {"road": study.road, "limit_mm": _fmt(c.travel_limit * 1000),
            "length": _fmt(c.length), "duration": _fmt(c.length / c.speed), "rows": rows,
            "paper": paper, "infeasible": ", ".join(infeasible),
            "figures": {f["name"]: f for f in figures}}


def build_context(studies: Studies, verdicts: list[Verdict], figures: list[Figure],
                  extra: Beyond, extra_figures: list[Figure], limits: Studies,
                  verdicts_limits: list[Verdict], design: DesignStudy,
                  design_figures: list[Figure]) -> dict:
    """Everything the templates print, as plain strings and lists (``limits``: the studies
    with the limit models, ``verdicts_limits`` the claims on them; ``design``: the design
    section's study)."""
    c = studies.config
    validity_rows, validity = _validity(studies)
    limits_rows, limits_validity = _limits_validity(limits)
    shown = _figures(figures, 1)
    counts = {k: sum(v.verdict == k for v in verdicts) for k in VERDICTS}
    return {
        "models": [_model_context(m.name) for m in models.MODELS],
        "parameters": [
            {"name": p.name, "symbol": p.tex, "unit": p.unit, "description": p.description,
             "value": _fmt(studies.params.get(p.name, p.default), 6),
             "paper": _fmt(p.default, 6) if p.paper else "-"}
            for p in parameters.PARAMETERS
        ],
        "solver": {"rtol": _fmt(c.rtol), "atol": _fmt(c.atol), "t_end": _fmt(c.t_end),
                   "samples": c.samples, "safety": HAIRER.safety, "beta": HAIRER.beta,
                   "fac_min": HAIRER.fac_min, "fac_max": HAIRER.fac_max,
                   "settling_band": f"{SETTLING_BAND:.0%}"},
        "config": {"figure_height": _fmt(c.figure_height), "figure_alpha": _fmt(c.figure_alpha),
                   "figure_damping": ", ".join(_fmt(d) for d in c.figure_damping),
                   "heights": f"{_fmt(min(c.heights))} to {_fmt(max(c.heights))} m "
                              f"({len(c.heights)} values)",
                   "damping": f"{_fmt(min(c.damping))} to {_fmt(max(c.damping))} N s/m "
                              f"({len(c.damping)} values)",
                   "study2_height": _fmt(c.study2_height), "study3_height": _fmt(c.study3_height),
                   "study3_alpha": _fmt(c.study3_alpha),
                   "study3_csky": f"{_fmt(min(c.study3_csky))} to {_fmt(max(c.study3_csky))} "
                                  f"N s/m ({len(c.study3_csky)} values)",
                   "alphas": f"{_fmt(min(c.alphas))} to {_fmt(max(c.alphas))} "
                             f"({len(c.alphas)} values)",
                   "alpha_csky": ", ".join(_fmt(x) for x in c.alpha_csky)},
        "figures": shown,
        "figure": {f["name"]: f for f in shown},
        "claims": [{"key": v.claim.key, "where": v.claim.where, "text": v.claim.text,
                    "test": v.claim.test, "criterion": v.claim.criterion,
                    "evidence": v.evidence, "verdict": v.verdict,
                    "evidence_with_limits": w.evidence, "verdict_with_limits": w.verdict}
                   for v, w in zip(verdicts, verdicts_limits, strict=True)],
        "claim_counts": counts,
        "claim_counts_limits": {k: sum(v.verdict == k for v in verdicts_limits)
                                for k in VERDICTS},
        "survival": _survival(verdicts, verdicts_limits),
        "limits_rows": limits_rows,
        "limits": limits_validity,
        "validity_rows": validity_rows,
        "validity": validity,
        "beyond": _beyond_context(extra, _figures(extra_figures, len(shown) + 1)),
        "design": _design_context(design, _figures(design_figures, len(shown)
                                                   + len(extra_figures) + 1)),
    }
