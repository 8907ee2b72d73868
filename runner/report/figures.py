"""The report's figures: matplotlib, saved as PNG (Markdown) and PDF (LaTeX).

Files are reproducible byte for byte: no creation dates or software
versions in their metadata, a fixed hash salt, the Agg backend.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from .._library import STATE_NAMES
from ..plotting import metric_line, time_history
from .beyond import CONVERGENCE, LINEAR_MODELS, Beyond
from .studies import Scenario, Studies

_STYLE = {"passive": ("tab:red", "passive"), "skyhook": ("black", "sky-hook")}
_METADATA = {
    "png": {"Software": None},
    "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
}


@dataclass(frozen=True)
class Figure:
    """A figure written to ``figures/<name>.png`` and ``.pdf``."""

    name: str
    caption: str


def _save(fig: plt.Figure, folder: Path, name: str) -> None:
    for ext, metadata in _METADATA.items():
        fig.savefig(folder / f"{name}.{ext}", dpi=120, metadata=metadata)
    plt.close(fig)


def _time_series(studies: Studies, damping: float, state: int, folder: Path, name: str) -> None:
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    label = "sprung" if state == 0 else "unsprung"
    for s in studies.figures:
        i = int((abs(s.values - damping)).argmin())
        color, text = _STYLE[s.model]
        time_history(ax, s.t, s.y[i, state], STATE_NAMES[state], color=color, label=text)
    height = studies.config.figure_height
    ax.axhline(height, color="0.6", lw=0.8, ls="--", label="road step")
    ax.set_ylabel(f"{label} displacement x{'s' if state == 0 else 'u'} [m]")
    ax.set_title(f"{label} mass, Cs = Csky = {damping:.0f} N s/m, alpha = "
                 f"{studies.config.figure_alpha}, Xr = {height} m")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    _save(fig, folder, name)


def _peaks(scenarios: list[Scenario], xlabel: str, title: str, folder: Path, name: str,
           labels: list[str] | None = None) -> None:
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.4), sharex=True)
    for k, s in enumerate(scenarios):
        color, text = _STYLE[s.model]
        if labels:
            color, text = f"C{k}", labels[k]
        for ax, metric, mass in zip(axes, ("peak_xs", "peak_xu"), ("sprung", "unsprung")):
            metric_line(ax, s.values, s.metrics[metric], s.varied, metric, marker="o", ms=3,
                        color=color, label=text)
            ax.set_title(f"{mass} mass")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(f"peak |x{'s' if mass == 'sprung' else 'u'}| [m]")
    axes[0].legend()
    fig.suptitle(title)
    fig.tight_layout()
    _save(fig, folder, name)


_CONVERGENCE_LABELS = {"rms_body_acc": "RMS body acceleration",
                       "rms_deflection": "RMS suspension deflection",
                       "rms_dynamic_tire_load": "RMS dynamic tyre load"}
_OUTPUT_LABELS = {"body_acc": "body acceleration |xs''/xr| [1/s^2]",
                  "deflection": "suspension deflection |(xs - xu)/xr| [-]",
                  "tire_deflection": "tyre deflection |(xu - xr)/xr| [-]"}


def draw_beyond(beyond: Beyond, folder: Path) -> list[Figure]:
    """The frequency responses and the trade-off figure; returns them."""
    freqs = np.asarray(beyond.config.freqs)
    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.4))
    for ax, output in zip(axes, _OUTPUT_LABELS):
        for model in ("passive", "skyhook"):
            color, text = _STYLE[model]
            ax.loglog(freqs, beyond.bode[(model, output)], color=color, label=text)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(_OUTPUT_LABELS[output])
        ax.grid(alpha=0.3, which="both")
    axes[0].legend()
    fig.suptitle("Frequency responses to the road displacement (paper parameters)")
    fig.tight_layout()
    _save(fig, folder, "bode")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, (label, data) in enumerate(beyond.trade_off.items()):
        ax.plot(data["x"], data["y"], "o-", ms=3, color=f"C{k}",
                label=f"{label}: {data['swept']} {data['values'][0]:g}-{data['values'][-1]:g}")
    ax.set_xlabel("ISO 2631-1 Wk weighted RMS body acceleration [m/s^2]")
    ax.set_ylabel("RMS dynamic tyre load [N]")
    ax.set_title(f"Comfort against road holding, ISO 8608 class {beyond.config.trade_off_class} "
                 f"at {beyond.config.speed:g} m/s")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, folder, "trade_off")
    conv = beyond.convergence
    fig, axes = plt.subplots(1, len(CONVERGENCE), figsize=(10.5, 3.2), sharey=True)
    for ax, (metric, _) in zip(axes, CONVERGENCE):
        for model in LINEAR_MODELS:
            color, text = _STYLE[model]
            ax.plot(conv.t, conv.ratio[(model, metric)], color=color, label=text)
        ax.axhspan(0.99, 1.01, color="0.85", label="within 1 %")
        ax.set_ylim(0.8, 1.2)
        ax.set_xlabel("end of the window t [s]")
        ax.set_title(_CONVERGENCE_LABELS[metric], fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("RMS from t_start to t / stationary [-]")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Time-domain RMS over the exact stationary value, {conv.road}", fontsize=10)
    fig.tight_layout()
    _save(fig, folder, "convergence")
    return [Figure("bode", "Frequency responses of the passive and ideal sky-hook models: "
                           "body acceleration, suspension deflection, tyre deflection."),
            Figure("trade_off", "Comfort (Wk-weighted RMS body acceleration) against road "
                                "holding (RMS dynamic tyre load) over a sweep of each law's "
                                "gain; lower left is better."),
            Figure("convergence", f"The RMS of a long run on {conv.road}, from "
                                  f"t_start = {conv.t_start:g} s to t, over the exact "
                                  "stationary value of the continuous ISO 8608 spectrum.")]


def draw(studies: Studies, folder: Path) -> list[Figure]:
    """Draw every figure into ``folder``; returns them in report order."""
    folder.mkdir(parents=True, exist_ok=True)
    plt.rcParams["svg.hashsalt"] = "quartercar"
    c = studies.config
    figures = []
    for number, damping, state in ((4, 1500.0, 0), (5, 1500.0, 1), (6, 10000.0, 0),
                                   (8, 10000.0, 1)):
        mass = "sprung" if state == 0 else "unsprung"
        name = f"fig{number}_{mass}_{damping:.0f}"
        _time_series(studies, damping, state, folder, name)
        figures.append(Figure(name, f"Paper figure {number}: {mass} displacement, passive "
                                    f"against sky-hook, Cs = Csky = {damping:.0f} N s/m."))
    _peaks(studies.study1, "road step height Xr [m]", "Study 1: road displacement", folder,
           "study1_height")
    figures.append(Figure("study1_height", "Study 1: peak displacements against the step "
                                           "height, both models."))
    _peaks(studies.study2, "damping Cs = Csky [N s/m]",
           f"Study 2: damping coefficient (Xr = {c.study2_height} m)", folder, "study2_damping")
    figures.append(Figure("study2_damping", "Study 2: peak displacements against the damping "
                                            "coefficient, both models."))
    _peaks([studies.study3_csky], "sky-hook damping Csky [N s/m]",
           f"Study 3: Xr = {c.study3_height} m, alpha = {c.study3_alpha}", folder,
           "fig7_study3_csky", labels=[f"alpha = {c.study3_alpha}"])
    figures.append(Figure("fig7_study3_csky", "Paper figure 7 (study 3): peak displacements "
                                              "of the sky-hook against Csky."))
    _peaks(studies.study3_alpha, "sky-hook constant alpha [-]",
           f"Study 3: Xr = {c.study3_height} m", folder, "study3_alpha",
           labels=[f"Csky = {s.fixed['Csky']:.0f} N s/m" for s in studies.study3_alpha])
    figures.append(Figure("study3_alpha", "Study 3: peak displacements of the sky-hook "
                                          "against alpha."))
    return figures
