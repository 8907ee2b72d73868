"""The paper's claims, each tested against the studies' numbers.

Every claim of the abstract, section 3 and the conclusion is one
:class:`Claim`: where it is, what it says, and a function of the
:class:`~runner.report.studies.Studies` that returns the evidence (numbers
from our runs) and the verdict. Nothing here is typed in as a result.

Verdicts: ``holds``, ``does not hold``, ``holds only trivially`` (true,
but only because of a property of the model that makes it say nothing:
linearity, which makes every amplitude proportional to the road input, or a
peak that is just the final displacement of the step), or ``holds in part``
(a claim of several cases that holds in some of them, each case's verdict in
the evidence). Each claim states its criterion, with the thresholds below.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .studies import Scenario, Studies

HOLDS, FAILS, TRIVIAL, PARTLY = "holds", "does not hold", "holds only trivially", "holds in part"
#: every verdict, in the order the report counts them
VERDICTS = (HOLDS, PARTLY, TRIVIAL, FAILS)

#: relative change below which a curve counts as flat / two numbers as equal
FLAT = 1e-3
#: "dies out at the same time": settling times within this fraction of the longer
SAME_TIME = 0.2
#: "little effect": a relative improvement below this
LITTLE = 0.1
#: "smooth": an overshoot of the sprung mass below this fraction of the step
SMOOTH = 0.005


@dataclass(frozen=True)
class Claim:
    """One claim of the paper and how it is tested."""

    key: str
    where: str
    text: str
    test: str
    evaluate: Callable[[Studies], tuple[str, str]]
    criterion: str  # when it holds, with its thresholds


@dataclass(frozen=True)
class Verdict:
    """A claim with the evidence and verdict computed from the studies."""

    claim: Claim
    evidence: str
    verdict: str


def _trend(y: np.ndarray) -> str:
    """'increasing', 'decreasing', 'constant' or 'not monotonic' (beyond rounding)."""
    d = np.diff(y) / np.max(np.abs(y))
    if np.all(np.abs(d) <= 1e-9):
        return "constant"
    if np.all(d >= -1e-9):
        return "increasing"
    if np.all(d <= 1e-9):
        return "decreasing"
    return "not monotonic"


def _proportional(s: Scenario, metric: str) -> bool:
    ratio = s.metrics[metric] / s.values
    return bool(np.ptp(ratio) <= 1e-6 * np.abs(ratio).max())


def _at(s: Scenario, value: float, metric: str) -> float:
    (i,) = np.flatnonzero(np.isclose(s.values, value))
    return float(s.metrics[metric][i])


def _span(s: Scenario, metric: str, unit: str = "m") -> str:
    y = s.metrics[metric]
    return f"{y[0]:.4g} to {y[-1]:.4g} {unit} ({_trend(y)})"


def _model(scenarios: list[Scenario], model: str) -> Scenario:
    """The scenario of the paper's ``model`` (or of its ``*_limits`` version)."""
    return next(s for s in scenarios if s.family == model)


def _grows_with_height(studies: Studies, metric: str, want: str) -> tuple[str, str]:
    parts, trends, linear = [], [], []
    for s in studies.study1:
        parts.append(f"{s.model}: peak {metric[5:]} {_span(s, metric)}")
        trends.append(_trend(s.metrics[metric]))
        linear.append(_proportional(s, metric))
    evidence = "; ".join(parts) + (" - proportional to the height" if all(linear) else "")
    if all(t == want for t in trends):
        return evidence, TRIVIAL if all(linear) else HOLDS
    return evidence, FAILS


def _peaks_with_damping(studies: Studies, want: str) -> tuple[str, str]:
    parts, ok = [], True
    for s in studies.study2:
        for metric in ("peak_xs", "peak_xu"):
            trend = _trend(s.metrics[metric])
            ok &= trend == want
            parts.append(f"{s.model} {metric[5:]}: {trend}")
    lows = [f"{s.model} lowest peak xs at {s.varied} = "
            f"{s.values[np.argmin(s.metrics['peak_xs'])]:.0f}" for s in studies.study2]
    return "; ".join(parts + lows), HOLDS if ok else FAILS


def _by_case(cases: list[tuple[str, str, str]]) -> tuple[str, str]:
    """One verdict of a claim of several cases (label, evidence, verdict): the common one,
    or ``holds in part`` with each case's."""
    verdicts = {v for _, _, v in cases}
    if len(verdicts) == 1:
        return "; ".join(f"{label}: {e}" for label, e, _ in cases), verdicts.pop()
    return "; ".join(f"{label}: {e} - {v}" for label, e, v in cases), PARTLY


def _alpha_trends(studies: Studies) -> tuple[str, str]:
    cases = []
    for s in studies.study3_alpha:
        xs, xu = _trend(s.metrics["peak_xs"]), _trend(s.metrics["peak_xu"])
        cases.append((f"Csky = {s.fixed['Csky']:.0f}",
                      f"peak xs {_span(s, 'peak_xs')}, peak xu {_span(s, 'peak_xu')}",
                      HOLDS if xs == "increasing" and xu == "decreasing" else FAILS))
    return _by_case(cases)


def _figure(studies: Studies, model: str, damping: float, metric: str) -> float:
    return _at(_model(studies.figures, model), damping, metric)


def _compare(studies: Studies, metric: str, damping: float, larger: str) -> tuple[str, str]:
    p, s = (_figure(studies, m, damping, metric) for m in ("passive", "skyhook"))
    unit = "s" if metric.startswith("settling") else "m"
    evidence = (f"{metric.replace('_', ' ')} at {damping:.0f} N s/m: passive {p:.4g} {unit}, "
                f"sky-hook {s:.4g} {unit}")
    holds = p > s if larger == "passive" else s > p
    return evidence, HOLDS if holds else FAILS


def _same_settling(studies: Studies) -> tuple[str, str]:
    p, s = (_figure(studies, m, 1500.0, "settling_xu") for m in ("passive", "skyhook"))
    evidence = f"xu settles after: passive {p:.3f} s, sky-hook {s:.3f} s"
    return evidence, HOLDS if abs(p - s) <= SAME_TIME * max(p, s) else FAILS


def _skyhook_better_at_high_damping(studies: Studies) -> tuple[str, str]:
    a, b = (_figure(studies, "skyhook", c, "peak_xs") for c in (1500.0, 10000.0))
    return f"sky-hook peak xs: {a:.4g} m at 1500, {b:.4g} m at 10000 N s/m", \
        HOLDS if b < a else FAILS


def _smooth_vs_sharp(studies: Studies) -> tuple[str, str]:
    s = _figure(studies, "skyhook", 10000.0, "overshoot_xs")
    p = _figure(studies, "passive", 10000.0, "overshoot_xs")
    evidence = (f"overshoot of xs over the 0.3 m step at 10000 N s/m: sky-hook "
                f"{max(s, 0.0):.2%}, passive {max(p, 0.0):.1%}")
    return evidence, HOLDS if s < SMOOTH < p else FAILS


def _csky_decrease(studies: Studies) -> tuple[str, str]:
    s = studies.study3_csky
    xs, xu = _trend(s.metrics["peak_xs"]), _trend(s.metrics["peak_xu"])
    evidence = f"peak xs {_span(s, 'peak_xs')}, peak xu {_span(s, 'peak_xu')}"
    return evidence, HOLDS if xs == xu == "decreasing" else FAILS


def _sprung_below_unsprung(studies: Studies) -> tuple[str, str]:
    s = studies.study3_csky
    below = s.metrics["peak_xs"] < s.metrics["peak_xu"]
    if not below[-1]:
        return "peak xs stays above peak xu at the largest Csky", FAILS
    first = s.values[np.argmax(below)]
    evidence = (f"peak xs < peak xu from Csky = {first:.0f} N s/m on "
                f"({'over the whole range' if below.all() else 'not at the low end'})")
    return evidence, HOLDS if below[np.argmax(below):].all() else FAILS


def _plateau(s: Scenario) -> tuple[str, str]:
    """Sprung peak flattens at the high end; trivial if the plateau is the step itself."""
    y = s.metrics["peak_xs"]
    tail = y[len(y) * 2 // 3:]
    flat = np.ptp(tail) <= FLAT * tail.max()
    at_step = abs(tail[-1] - s.height) <= FLAT * s.height
    evidence = (f"peak xs over the last third of the range ({s.varied} >= "
                f"{s.values[len(y) * 2 // 3]:.0f}): {tail.min():.5g} to {tail.max():.5g} m; "
                f"the road step is {s.height:g} m")
    if not flat:
        return evidence, FAILS
    return evidence + (" - the peak is just the final displacement" if at_step else ""), \
        TRIVIAL if at_step else HOLDS


def _smooth_from_6000(studies: Studies) -> tuple[str, str]:
    s = _model(studies.study2, "skyhook")
    smooth = s.metrics["overshoot_xs"] < SMOOTH
    first = s.values[np.argmax(smooth)] if smooth.any() else np.inf
    evidence = (f"sky-hook, alpha = 0.5, 0.3 m step: overshoot of xs below {SMOOTH:.1%} from "
                f"Csky = {first:.0f} N s/m on")
    return evidence, HOLDS if smooth.any() and smooth[np.argmax(smooth):].all() and \
        first <= 6000 else FAILS


def _unsprung_trend(studies: Studies, model: str, want: str) -> tuple[str, str]:
    a, b = (_figure(studies, model, c, "peak_xu") for c in (1500.0, 10000.0))
    evidence = f"{model} peak xu: {a:.4g} m at 1500, {b:.4g} m at 10000 N s/m"
    return evidence, HOLDS if (b < a if want == "down" else b > a) else FAILS


def _alpha_half_balance(studies: Studies) -> tuple[str, str]:
    s = studies.study3_alpha[-1]
    xs, xu = s.metrics["peak_xs"], s.metrics["peak_xu"]
    balance = xs / xs.min() + xu / xu.min()
    best = float(s.values[np.argmin(balance)])
    evidence = (f"Csky = {s.fixed['Csky']:.0f}: peak xs/min + peak xu/min is smallest at "
                f"alpha = {best:.2f}")
    return evidence, HOLDS if 0.4 <= best <= 0.6 else FAILS


def _passive_little_effect(studies: Studies) -> tuple[str, str]:
    a, b = (_figure(studies, "passive", c, "peak_xs") for c in (1500.0, 10000.0))
    gain = (a - b) / a
    evidence = (f"passive peak xs: {a:.4g} m at 1500, {b:.4g} m at 10000 N s/m "
                f"({gain:.1%} lower; little: below {LITTLE:.0%})")
    return evidence, HOLDS if gain < LITTLE else FAILS


def _both_improved(studies: Studies) -> tuple[str, str]:
    s = _model(studies.study2, "skyhook")
    ref_xs, ref_xu = (_figure(studies, "passive", 1500.0, m) for m in ("peak_xs", "peak_xu"))
    better = (s.metrics["peak_xs"] < ref_xs) & (s.metrics["peak_xu"] < ref_xu)
    evidence = (f"against the passive at Cs = 1500 (peak xs {ref_xs:.4g}, xu {ref_xu:.4g} m), "
                f"sky-hook lowers both for Csky in "
                + (f"[{s.values[better].min():.0f}, {s.values[better].max():.0f}] N s/m"
                   if better.any() else "none of the grid"))
    return evidence, HOLDS if better.any() else FAILS


CLAIMS: tuple[Claim, ...] = (
    Claim("A1", "Abstract", "the maximum amplitude of the sprung mass ... increases ... with "
          "increasing depth of pothole", "study 1: peak xs against step height, both models",
          lambda s: _grows_with_height(s, "peak_xs", "increasing"),
          criterion="peak xs increases with the height, both models (only trivially if in "
                    "proportion)"),
    Claim("A2", "Abstract", "while those of unsprung masses ... decreases with increasing depth "
          "of pothole", "study 1: peak xu against step height, both models",
          lambda s: _grows_with_height(s, "peak_xu", "decreasing"),
          criterion="peak xu decreases with the height, both models"),
    Claim("A3", "Abstract", "displacements for both sprung and unsprung masses varied directly "
          "with damping coefficient", "study 2: peaks against Cs = Csky, both models",
          lambda s: _peaks_with_damping(s, "increasing"),
          criterion="peaks xs and xu increase with Cs = Csky, both models"),
    Claim("A4", "Abstract", "as the sky-hook constant ... increases, values of amplitudes of "
          "unsprung masses decreases while those of sprung masses increases",
          "study 3: peaks against alpha at 0.1 m", _alpha_trends,
          criterion="for each Csky: peak xs increases and peak xu decreases with alpha"),
    Claim("A5", "Abstract, conclusion", "the sky-hook semi-active suspension system model gave "
          "a better result compared to the passive", "figs. 4, 6: peak xs, 0.3 m step",
          lambda s: _by_case([(f"{c:.0f} N s/m", *_compare(s, "peak_xs", c, "passive"))
                              for c in (1500.0, 10000.0)]),
          criterion="passive peak xs above the sky-hook's, at 1500 and at 10000 N s/m"),
    Claim("F4", "Sec. 3, fig. 4", "the amplitude of the passive suspension system is a little "
          "bit higher compared to semi-active (Cs = Csky = 1500, alpha = 0.5, Xr = 0.3)",
          "peak xs", lambda s: _compare(s, "peak_xs", 1500.0, "passive"),
          criterion="passive peak xs above the sky-hook's"),
    Claim("F5a", "Sec. 3, fig. 5", "the unsprung mass of the semi-active system is thrown into "
          "higher amplitude when compared with the passive system", "peak xu at 1500",
          lambda s: _compare(s, "peak_xu", 1500.0, "skyhook"),
          criterion="sky-hook peak xu above the passive's"),
    Claim("F5b", "Sec. 3, fig. 5", "both oscillations tend to die out at the same time",
          "settling time of xu at 1500", _same_settling,
          criterion=f"settling times within {SAME_TIME:.0%} of the longer"),
    Claim("F6a", "Sec. 3, fig. 6", "with an increase in the damping coefficient (10000), the "
          "semi-active system gave a better response than the passive system", "peak xs",
          lambda s: _compare(s, "peak_xs", 10000.0, "passive"),
          criterion="passive peak xs above the sky-hook's"),
    Claim("F6b", "Sec. 3, fig. 6", "... and better than the semi-active system with a damping "
          "coefficient of 1500", "peak xs of the sky-hook", _skyhook_better_at_high_damping,
          criterion="peak xs lower at 10000 than at 1500 N s/m"),
    Claim("F6c", "Sec. 3, fig. 6", "the semi-active system showed a smooth and gradual move "
          "till the road displacement, the passive a sharp displacement", "overshoot of xs",
          _smooth_vs_sharp,
          criterion=f"overshoot: sky-hook below {SMOOTH:.1%}, passive above"),
    Claim("F6d", "Sec. 3", "from a damping coefficient of 6000 N s/m the optimal comfort was "
          "achieved: smoothly displaced to the road displacement", "study 2: overshoot of xs",
          _smooth_from_6000,
          criterion=f"overshoot below {SMOOTH:.1%} from some Csky <= 6000 N s/m on"),
    Claim("F7a", "Sec. 3, fig. 7", "the amplitude of both masses decreases as the skyhook "
          "damping coefficient increases (Xr = 0.1, alpha = 0.3)", "study 3: peaks against Csky",
          _csky_decrease,
          criterion="peaks xs and xu decrease with Csky"),
    Claim("F7b", "Sec. 3, fig. 7", "... making the amplitude of the sprung mass lower than that "
          "of the unsprung mass", "study 3: peak xs against peak xu", _sprung_below_unsprung,
          criterion="peak xs below peak xu from some Csky to the end of the range"),
    Claim("F7c", "Sec. 3, fig. 7", "the amplitude of the sprung mass decreases till it gets to "
          "a point where it becomes constant", "study 3: peak xs at high Csky",
          lambda s: _plateau(s.study3_csky),
          criterion=f"peak xs flat within {FLAT:.1%} over the last third (only trivially if "
                    "at the step)"),
    Claim("F8a", "Sec. 3, fig. 8", "the amplitude of the (unsprung) semi-active system was "
          "reduced as the damping coefficient was increased", "peak xu, 1500 -> 10000",
          lambda s: _unsprung_trend(s, "skyhook", "down"),
          criterion="peak xu lower at 10000 than at 1500 N s/m"),
    Claim("F8b", "Sec. 3, fig. 8", "the amplitude of the (unsprung) passive system was "
          "increased as the damping coefficient was increased from 1500 to 10000",
          "peak xu, 1500 -> 10000", lambda s: _unsprung_trend(s, "passive", "up"),
          criterion="peak xu higher at 10000 than at 1500 N s/m"),
    Claim("F8c", "Sec. 3, fig. 8", "the oscillation (of the semi-active unsprung mass) dampened "
          "out more quickly", "settling time of xu at 10000",
          lambda s: _compare(s, "settling_xu", 10000.0, "passive"),
          criterion="sky-hook settles before the passive"),
    Claim("S1", "Sec. 3", "the damping coefficient has to be increased and alpha kept at 0.5 "
          "for an optimal result ... between comfort and road holding",
          "study 3: balance of the peaks against alpha at Csky = 10000", _alpha_half_balance,
          criterion="0.4 <= the best alpha <= 0.6"),
    Claim("S2", "Sec. 3", "there is a limit to the damping coefficient of the skyhook damper, "
          "exceeding it will yield no further improvement in comfort",
          "study 2: sky-hook peak xs at high Csky",
          lambda s: _plateau(_model(s.study2, "skyhook")),
          criterion=f"peak xs flat within {FLAT:.1%} over the last third (only trivially if "
                    "at the step)"),
    Claim("S3", "Sec. 3", "an increase in the road displacement leads to the increase in the "
          "amplitude ... both of the sprung mass and the unsprung mass",
          "study 1: peaks against height",
          lambda s: (lambda a, b: (a[0] + "; " + b[0], a[1] if a[1] == b[1] else FAILS))(
              _grows_with_height(s, "peak_xs", "increasing"),
              _grows_with_height(s, "peak_xu", "increasing")),
          criterion="peaks xs and xu increase with the height, both models"),
    Claim("S4", "Sec. 3", "an increase in the damping coefficient reduces the amplitude of both "
          "sprung and unsprung masses", "study 2: peaks against damping",
          lambda s: _peaks_with_damping(s, "decreasing"),
          criterion="peaks xs and xu decrease with Cs = Csky, both models"),
    Claim("S5", "Sec. 3", "when a very high damping coefficient (10000) is applied to the "
          "passive system, it has very little effect in improving the comfortability",
          "peak xs of the passive, 1500 -> 10000", _passive_little_effect,
          criterion=f"passive peak xs lower at 10000 by less than {LITTLE:.0%}"),
    Claim("C1", "Conclusion", "the problems of comfortability and road holding ability of the "
          "passive suspension system can be improved by the application of the skyhook control",
          "study 2: peaks of the sky-hook against the passive at Cs = 1500", _both_improved,
          criterion="sky-hook lowers both peaks below the passive's at 1500 for some Csky"),
)


def evaluate(studies: Studies) -> list[Verdict]:
    """Every claim with its evidence and verdict."""
    return [Verdict(c, *c.evaluate(studies)) for c in CLAIMS]
