"""Progress bars (runner.progress): tqdm on stderr, on a terminal by default, and closed
whatever happens."""

import io
import re
import subprocess
import sys

import pytest

import runner
from runner import design, progress, simulation
from runner.report import builder
from runner.roads import ISO8608, Step

ROAD = ISO8608("C", 20.0, 1000.0)
GRID = {"Cs": [500.0, 1000.0, 1500.0, 2000.0, 2500.0, 3000.0]}
#: tqdm's counts and times: "3/6 [00:01<00:02" (done/total [elapsed<remaining)
COUNT_AND_ETA = re.compile(r"\d+/(\d+) \[\d\d:\d\d<(\d\d:\d\d|\?)")


class Terminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self) -> bool:
        return True


class NoTerminal(io.StringIO):
    def isatty(self) -> bool:
        return False


@pytest.fixture
def bars(monkeypatch):
    """Every bar made by runner.progress.bar, in order (the modules' own name for it
    patched)."""
    made = []

    def spy(*args, **kwargs):
        made.append(progress.bar(*args, **kwargs))
        return made[-1]

    for module in (simulation, design, builder):
        monkeypatch.setattr(module, "progress_bar", spy)
    return made


def small_sweep(**kwargs):
    return runner.sweep("passive", Step(0.05), 0.2, GRID, **kwargs)


def test_a_bar_on_stderr_shows_the_total_and_the_eta(monkeypatch):
    monkeypatch.setattr(sys, "stderr", NoTerminal())
    small_sweep(threads=2, batch_size=2, progress=True)
    text = sys.stderr.getvalue()
    assert text.startswith("\rsweep:")
    assert {m.group(1) for m in COUNT_AND_ETA.finditer(text)} == {"6"}
    assert "point" in text


def test_by_default_a_bar_only_on_a_terminal(monkeypatch):
    monkeypatch.setattr(sys, "stderr", NoTerminal())
    small_sweep()
    runner.optimize("passive", ROAD, objective="rms_body_acc_wk", bounds={"Cs": (500, 5000)})
    assert sys.stderr.getvalue() == ""
    monkeypatch.setattr(sys, "stderr", Terminal())
    small_sweep()
    assert COUNT_AND_ETA.search(sys.stderr.getvalue())


def test_false_writes_nothing_even_on_a_terminal(monkeypatch, capfd):
    monkeypatch.setattr(sys, "stderr", Terminal())
    small_sweep(progress=False)
    runner.optimize("passive", ROAD, objective="rms_body_acc_wk", bounds={"Cs": (500, 5000)},
                    progress=False)
    runner.pareto("passive", ROAD, objectives=("rms_body_acc_wk", "rms_dynamic_tire_load"),
                  bounds={"Cs": (500, 5000)}, n=5, progress=False)
    assert sys.stderr.getvalue() == ""
    assert capfd.readouterr().err == ""


@pytest.mark.parametrize("threads, batch_size", [(1, 2), (2, 2), (2, 8192)])
def test_a_sweeps_bar_reaches_its_total_and_closes(monkeypatch, bars, threads, batch_size):
    monkeypatch.setattr(sys, "stderr", NoTerminal())
    small_sweep(threads=threads, batch_size=batch_size, progress=True)
    (bar,) = bars
    assert bar.total == bar.n == len(GRID["Cs"])
    assert bar.disable  # (closed)


@pytest.mark.parametrize("error", [RuntimeError("a batch failed"), KeyboardInterrupt()])
@pytest.mark.parametrize("threads", [1, 2])
def test_a_failing_batch_or_ctrl_c_closes_the_bar(monkeypatch, bars, error, threads):
    monkeypatch.setattr(sys, "stderr", NoTerminal())
    calls = []
    batch = simulation._sweep_batch

    def fails_second(*args):
        calls.append(None)
        if len(calls) == 2:
            raise error
        return batch(*args)

    monkeypatch.setattr(simulation, "_sweep_batch", fails_second)
    with pytest.raises(type(error)) as raised:
        small_sweep(threads=threads, batch_size=2, progress=True)
    assert raised.value is error
    (bar,) = bars
    assert bar.disable and bar.n < bar.total


def test_optimize_and_pareto_count_the_candidates(monkeypatch, bars):
    monkeypatch.setattr(sys, "stderr", NoTerminal())
    result = runner.optimize("passive", ROAD, objective="rms_body_acc_wk",
                             bounds={"Cs": (500, 5000)}, progress=True)
    front = runner.pareto("skyhook", ROAD, objectives=("rms_body_acc_wk",
                                                       "rms_dynamic_tire_load"),
                          bounds={"Csky": (500, 5000), "alpha": (0, 1)}, n=4, progress=True)
    optimizing, searching = bars
    assert optimizing.total is None and optimizing.n == len(result.history)
    assert searching.total == searching.n == front.nsim == 16
    text = sys.stderr.getvalue()
    assert "optimize:" in text and "pareto:" in text and "candidate" in text
    assert optimizing.disable and searching.disable


def test_the_reports_stages_count_on_its_bar():
    bar = progress.bar(True, 3, "stage", "report")
    bar.fp = NoTerminal()
    for stage in ("running the studies", "drawing the figures", "compiling the PDF"):
        builder._say(bar, stage)
    assert bar.n == 2 and bar.postfix == "compiling the PDF"
    bar.close()
    silent = progress.bar(False, 3, "stage", "report")  # (a build with no terminal)
    for stage in ("running the studies", "drawing the figures"):
        builder._say(silent, stage)
    silent.close()


@pytest.mark.parametrize("value", ["yes", 1, 0.0])
def test_progress_is_none_true_or_false(value):
    with pytest.raises(ValueError, match=r"^progress: expected None .*, True or False"):
        small_sweep(progress=value)
    with pytest.raises(ValueError, match=r"^progress: expected"):
        runner.optimize("passive", ROAD, objective="rms_body_acc_wk",
                        bounds={"Cs": (500, 5000)}, progress=value)


def test_tqdm_is_imported_when_first_needed():
    code = ("import sys, runner; assert 'tqdm' not in sys.modules; "
            "runner.sweep('passive', runner.roads.Step(0.05), 0.1, {'Cs': [1e3, 2e3]}); "
            "assert 'tqdm' in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)
