"""Issue 24, items 27-29: CSV cells as the values are, plots that overlay results say whose
each line is, and the report's prose (agreement, section references, the bound's legend)."""

import csv
import re
from types import SimpleNamespace

import jinja2
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import runner
from runner.design import DesignTable
from runner.files import write_csv
from runner.report import builder, figures
from runner.report.design_study import BOUND, DESIGN_METRICS
from runner.roads import Step


def test_27_csv_cells_are_what_the_values_are(tmp_path):
    out = tmp_path / "cells.csv"
    rows = np.array([[-0.0, True, np.bool_(False), 3, np.int64(7), 1.5, np.float64(-0.0),
                      "a,b"]], dtype=object)
    write_csv(out, list("abcdefgh"), rows)
    assert out.read_text().splitlines()[1] == '0.0,True,False,3,7,1.5,0.0,"a,b"'
    write_csv(out, ["x"], np.array([[-0.0], [2.0]]))
    assert out.read_text() == "x\n0.0\n2.0\n"


def test_27_sweep_and_design_tables_keep_their_columns_types(tmp_path):
    res = runner.sweep("passive", Step(0.1), 0.5, {"Cs": [1000.0, 2000.0]})
    out = tmp_path / "sweep.csv"
    res.to_csv(out)
    with open(out, newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [r["nfev"] for r in rows] == [str(int(n)) for n in res["nfev"]]
    assert [r["status"] for r in rows] == ["0", "0"]
    assert [float(r["peak_xs"]) for r in rows] == res["peak_xs"].tolist()
    table = DesignTable(("x", "n", "ok"), {"x": np.array([-0.0, 0.5]), "n": np.array([1, 2]),
                                           "ok": np.array([True, False])})
    table.to_csv(out)
    assert out.read_text() == "x,n,ok\n0.0,1,True\n0.5,2,False\n"


def test_27_the_reports_flags_and_counts_are_written_as_such(tmp_path):
    metrics = dict.fromkeys(DESIGN_METRICS, -0.0)
    study = SimpleNamespace(
        designs=[{"label": "passive", "model": "passive", "domain": "stationary",
                  "x": {"Cs": 1500.0}, "success": True, "nsim": 24.0, "metrics": metrics},
                 {"label": "on-off", "model": "skyhook_onoff", "domain": "time",
                  "x": {"cmax": 3000.0}, "success": np.bool_(False), "nsim": 9,
                  "metrics": metrics}],
        fronts={}, paper={})
    builder._write_design(study, tmp_path)
    with open(tmp_path / "optimal_designs.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["feasible"], r["evaluations"]) for r in rows] == [("True", "24"),
                                                                 ("False", "9")]
    assert {r[k] for r in rows for k in DESIGN_METRICS} == {"0.0"}
    assert [builder._typed(k, 1.0) for k in ("lift_off", "travel_exceeded", "nreject",
                                             "max_deflection")] == [True, True, 1, 1.0]


def _labels(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_28_overlaid_solutions_are_labelled_by_model():
    road = Step(0.1)
    passive = runner.simulate("passive", road, 1.0)
    skyhook = runner.simulate("skyhook", road, 1.0)
    ax = passive.plot(["xs"])
    skyhook.plot(["xs"], ax=ax)
    assert _labels(ax) == ["passive: xs", "skyhook: xs"]
    assert ax.get_title() == f"passive, skyhook on {road!r}"
    ax = passive.plot()
    skyhook.plot(ax=ax)
    assert _labels(ax) == ["passive: xs", "passive: xu", "skyhook: xs", "skyhook: xu"]
    ax = passive.plot()  # one result: as before
    assert _labels(ax) == ["xs", "xu"] and ax.get_title() == f"passive on {road!r}"
    plt.close("all")


def test_28_overlaid_sweeps_are_labelled_by_model():
    road = Step(0.1)
    passive = runner.sweep("passive", road, 0.5, {"Cs": [1000.0, 2000.0]})
    skyhook = runner.sweep("skyhook", road, 0.5, {"Csky": [1000.0, 2000.0]})
    ax = passive.plot("peak_xs")
    assert ax.get_legend() is None and ax.get_title() == "peak_xs of passive"
    skyhook.plot("peak_xs", ax=ax)
    assert _labels(ax) == ["passive", "skyhook"]
    assert ax.get_title() == "peak_xs of passive, skyhook"
    assert ax.get_xlabel() == "Cs, Csky [N s/m]"
    plt.close("all")


COUNTS = {"holds": 1, "holds in part": 1, "holds only trivially": 1, "does not hold": 1}


def _render(name, flat=True):
    """A template rendered with one claim of each verdict, the rest of the context empty;
    with ``flat``, on one line (each run of white space one space)."""
    env = builder._environment()
    env.undefined = jinja2.ChainableUndefined
    survival = {"n_survive": 1, "n_fall": 1, "n_gain": 1, "n_still_fail": 1}
    text = env.get_template(f"{name}.j2").render(
        claims=[0] * 4, claim_counts=COUNTS, claim_counts_limits=COUNTS, survival=survival)
    return " ".join(text.split()) if flat else text


@pytest.mark.parametrize("name", ["report.md", "report.tex"])
def test_29_counts_agree_with_their_verbs(name):
    text = _render(name)
    for phrase in ("1 holds in its linear model and 1 holds in part",
                   "1 claim holds, 1 holds in part (in some of",
                   "1 holds only trivially", "1 does not hold. Each verdict",
                   "1 holds, 1 in part, 1 only trivially, 1 does not)",
                   "There, 1 claim survives", "1 no longer holds", "now holds",
                   "1 fails in both"):
        assert phrase in text, phrase
    assert not re.search(r"\b1 (hold|claims|do|fail|survive)\b", text)


def test_29_section_references_point_at_their_sections():
    headings = dict(re.findall(r"^## (\d+)\. (.+)$", _render("report.md", flat=False), re.M))
    assert headings["1"] == "The models" and headings["7"] == "Validity of the linear model"
    md = _render("report.md")
    for reference, title in ((r"free bodies \(section (\d+)\): `quarter_seat`", "The models"),
                             (r"hybrid; see section (\d+)\)", "The models"),
                             (r"travel limit \(section (\d+)\)", "Validity"),
                             (r"unilateral tyre \(section (\d+)\:", "Validity"),
                             (r"the rest \(\) are in section (\d+)", "The paper's claims"),
                             (r"figures of sections (\d+) to", "The paper's figures")):
        assert headings[re.search(reference, md).group(1)].startswith(title), reference
    tex = _render("report.tex")
    assert r"\section{The models} \label{sec:models}" in tex
    assert r"free bodies (section~\ref{sec:models}): \texttt{quarter\_seat}" in tex
    assert r"sections~\ref{sec:figures} to~\ref{sec:study3}" in tex


def test_29_the_design_legend_names_the_bounds_class(tmp_path, monkeypatch):
    assert BOUND == "LQR active: the bound of suspensions whose force acts between the masses"
    drawn = []
    monkeypatch.setattr(figures, "_save", lambda fig, folder, name: drawn.append(fig))
    front = {"x": np.array([1.0, 2.0]), "y": np.array([900.0, 800.0]), "values": {}}
    study = SimpleNamespace(fronts={"passive": front, "ideal sky-hook": front, BOUND: front},
                            paper={"paper: passive Cs = 1500": (1.5, 850.0)},
                            road="ISO 8608 class C at 20 m/s")
    figures.draw_design(study, tmp_path)
    legend = [t.get_text() for t in drawn[0].legends[0].get_texts()]
    assert BOUND in legend and not any("(the bound)" in t for t in legend)
    plt.close("all")
    for name in ("report.md", "report.tex"):
        text = _render(name)
        assert "Below all of them" not in text
        assert "the fronts of every suspension whose force acts between the masses" in text
