"""Issue 22, item 3: registered models by name, in any process (the cache's index).

A model registered in one process (the README's oscillator) is simulated by
name in another, from Python and from the command line; ``--model-file``
registers the model of a Python file; a library that no longer matches its
entry is refused by name, never loaded.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import runner
from runner import registry
from runner.roads import Step
from tests.conftest import registry_kept
from tests.hostile.test_register import oscillator

ROOT = Path(__file__).resolve().parents[1]
NAME = "my_oscillator"
#: the run compared between processes
RUN = "runner.simulate('my_oscillator', Step(0.1), 2.0, params={'c': 2000.0})"

#: a model file for --model-file: the README's oscillator, named file_oscillator
MODEL_FILE = '''
from derive.freebody import Body, Frame, LinearDamper, LinearSpring, force_on
from derive.parameters import Parameter
from derive.spec import Input, ModelDefinition, Output, acceleration


def definition():
    m, k, c = (Parameter("m", "kg", "mass", 300.0), Parameter("k", "N/m", "stiffness", 2e4),
               Parameter("c", "N s/m", "damping", 1e3, minimum_inclusive=True))
    mass, road_input = Body("mass", m.symbol, "z", "v"), Input("zr")
    road, sky = Frame("road", road_input.symbol, None), Frame("sky", 0, 0)
    spring = LinearSpring("spring", k.symbol, mass, road)
    return ModelDefinition(
        "file_oscillator", "a mass on a spring on the road", bodies=(mass,),
        frames=(road, sky), elements=(spring, LinearDamper("damper", c.symbol, mass, sky)),
        inputs=(road_input,), parameters=(m, k, c),
        outputs=(Output("acc", "m/s^2", "acceleration", acceleration(mass), "comfort"),
                 Output("force", "N", "spring force", force_on(spring, mass))))
'''


def _private_cache(root: Path) -> Path:
    (root / "models").mkdir(parents=True, mode=0o700)
    root.chmod(0o700)
    return root


@pytest.fixture(scope="module")
def registered(tmp_path_factory):
    """A private cache holding the registered oscillator (registered by this process)."""
    cache = _private_cache(tmp_path_factory.mktemp("index") / "cache")
    with pytest.MonkeyPatch.context() as patch, registry_kept():
        patch.setenv("QUARTERCAR_CACHE", str(cache))
        assert runner.register(oscillator()) == NAME
        yield cache


def _python(cache: Path, script: str) -> subprocess.CompletedProcess:
    """``script`` run by a new Python process using the cache ``cache``."""
    return subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True,
                          text=True, env=os.environ | {"QUARTERCAR_CACHE": str(cache)})


def _cli(cache: Path, *args: str) -> subprocess.CompletedProcess:
    """``python -m runner args`` in a new process using the cache ``cache``."""
    return subprocess.run([sys.executable, "-m", "runner", *args], cwd=ROOT,
                          capture_output=True, text=True,
                          env=os.environ | {"QUARTERCAR_CACHE": str(cache)})


def _columns(csv: str) -> tuple[list[str], np.ndarray]:
    header, *rows = csv.splitlines()
    return header.split(","), np.array([[float(v) for v in r.split(",")] for r in rows])


def test_the_index_names_the_model_and_its_entry(registered):
    index = json.loads((registered / "index.json").read_text())
    key = registry.cache_key(oscillator())
    assert index == {NAME: {"key": key, "folder": key[:32]}}
    assert (registered / "models" / key[:32] / "model.so").is_file()


def test_a_new_process_simulates_the_model_by_name(registered):
    here = eval(RUN, {"runner": runner, "Step": Step})
    script = ("import json, sys, runner; from runner.roads import Step; "
              f"sol = {RUN}; "
              "print(json.dumps([runner.models(), runner.MODELS, sol.t.tolist(), "
              "sol.y.tolist(), sol.outputs['acc'].tolist(), "
              "'derive.codegen' in sys.modules]))")
    done = _python(registered, script)
    assert done.returncode == 0, done.stderr[-2000:]
    models, shipped, t, y, acc, generated = json.loads(done.stdout)
    assert models == [*runner.MODELS, NAME] and tuple(shipped) == runner.MODELS
    assert NAME not in runner.MODELS
    # the same library, the same arithmetic: the same numbers, to the bit
    np.testing.assert_array_equal(t, here.t)
    np.testing.assert_array_equal(y, here.y)
    np.testing.assert_array_equal(acc, here.outputs["acc"])
    assert not generated  # the cached library is loaded: nothing derived, nothing generated


def test_the_cli_simulates_the_model_by_name(registered):
    here = runner.simulate(NAME, Step(0.1), 1.0, params={"c": 2000.0})
    done = _cli(registered, "simulate", "--model", NAME, "--road", "step", "--height", "0.1",
                "--t-end", "1", "--set", "c=2000", "-o", "-")
    assert done.returncode == 0, done.stderr
    header, rows = _columns(done.stdout)
    assert header == ["t", "z", "v", "zr", "acc", "force"]
    np.testing.assert_array_equal(rows[:, 0], here.t)
    np.testing.assert_array_equal(rows[:, 1:3].T, here.y)
    np.testing.assert_array_equal(rows[:, 4], here.outputs["acc"])


def test_models_lists_the_shipped_then_the_registered_sorted(registered, tmp_path,
                                                             monkeypatch):
    assert runner.models() == (*runner.MODELS, NAME)
    cache = tmp_path / "cache"
    shutil.copytree(registered, cache)  # (modes kept: a private copy of the cache)
    monkeypatch.setenv("QUARTERCAR_CACHE", str(cache))
    with registry_kept():
        assert runner.register(oscillator("an_oscillator")) == "an_oscillator"
        assert runner.models() == (*runner.MODELS, "an_oscillator", NAME)
    # forgotten by this process, still in the index: listed, and found by name
    assert "an_oscillator" not in runner.MODELS
    assert runner.models() == (*runner.MODELS, "an_oscillator", NAME)
    assert runner.rhs("an_oscillator").parameter_names == ("m", "k", "c")


@pytest.mark.parametrize("call", [
    lambda: runner.simulate("nosuch", Step(0.1), 1.0),
    lambda: runner.rhs("nosuch"),
    lambda: runner.default_params("nosuch"),
])
def test_an_unknown_name_lists_both_kinds_and_how_to_register(registered, call):
    with pytest.raises(ValueError) as error:
        call()
    message = str(error.value)
    assert message.startswith(f"model: expected one of {', '.join(runner.MODELS)}, got "
                              "'nosuch'; nor is it a registered model (")
    assert NAME in message and "runner.register(definition)" in message
    assert "--model-file PATH.py" in message


def test_the_cli_says_the_same_of_an_unknown_name(registered):
    done = _cli(registered, "simulate", "--model", "nosuch", "--road", "step", "--height",
                "0.1", "--t-end", "1", "-o", "-")
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1, done.stderr
    assert done.stderr.startswith("python -m runner: error: --model: expected one of passive, ")
    assert f"registered model ({NAME}; register one with runner.register" in done.stderr


def test_model_file_registers_and_simulates_then_the_name_serves(registered, tmp_path):
    path = tmp_path / "model.py"
    path.write_text(MODEL_FILE)
    done = _cli(registered, "simulate", "--model-file", str(path), "--road", "step",
                "--height", "0.1", "--t-end", "1", "--dt", "0.5", "-o", "-")
    assert done.returncode == 0, done.stderr
    header, rows = _columns(done.stdout)
    assert header == ["t", "z", "v", "zr", "acc", "force"]
    np.testing.assert_allclose(rows[:, 0], [0.0, 0.5, 1.0])
    np.testing.assert_allclose(rows[0, 4], 2e4 * 0.1 / 300.0, rtol=1e-12)  # k zr / m at rest
    again = _cli(registered, "simulate", "--model", "file_oscillator", "--road", "step",
                 "--height", "0.1", "--t-end", "1", "--dt", "0.5", "-o", "-")
    assert again.returncode == 0, again.stderr
    assert again.stdout == done.stdout


@pytest.mark.parametrize(("text", "message"), [
    (None, r"--model-file '\S*missing.py': no such file$"),
    ("", r"--model-file '\S*model.txt': expected a Python file \(.py\)$"),
    ("x = 1\n", "--model-file '.*': expected a function definition\\(\\) returning a "
                "derive.spec.ModelDefinition; the file defines none"),
    ("def definition(:\n", "--model-file '.*': SyntaxError: "),
    ("import no_such_module_here\n", "--model-file '.*': ModuleNotFoundError: No module named"),
    ("def definition():\n    raise ValueError('a\\nb')\n", "--model-file '.*': ValueError: a$"),
    ("def definition():\n    return 3\n", "--model-file '.*': definition: expected a "
                                            "derive.spec.ModelDefinition, got 3$"),
])
def test_model_file_errors_are_one_line_usage_errors(registered, tmp_path, text, message):
    path = tmp_path / {None: "missing.py", "": "model.txt"}.get(text, "model.py")
    if text is not None:
        path.write_text(text)
    done = _cli(registered, "simulate", "--model-file", str(path), "--road", "step",
                "--height", "0.1", "--t-end", "1", "-o", "-")
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1, done.stderr
    assert re.match(f"python -m runner: error: {message}", done.stderr.strip()), \
        done.stderr


def test_model_and_model_file_are_one_choice(registered, tmp_path):
    done = _cli(registered, "simulate", "--model", NAME, "--model-file", "x.py", "--road",
                "step", "--height", "0.1", "--t-end", "1", "-o", "-")
    assert done.returncode == 2
    assert "not allowed with argument" in done.stderr and done.stderr.count("\n") == 1


@pytest.mark.parametrize("how", ["replaced", "removed", "entry gone"])
def test_a_tampered_library_is_refused_by_name_not_loaded(registered, tmp_path, planted, how):
    library, marker = planted
    cache = tmp_path / "cache"
    shutil.copytree(registered, cache)  # (modes kept: a private copy of the cache)
    folder = cache / "models" / registry.cache_key(oscillator())[:32]
    if how == "replaced":  # a new file renamed over the library (never truncate a mapped one)
        shutil.copy(library, folder / "new.so")
        os.replace(folder / "new.so", folder / "model.so")
    elif how == "removed":
        (folder / "model.so").unlink()
    else:
        shutil.rmtree(folder)
    done = _python(cache, f"import runner; runner.rhs({NAME!r})")
    assert done.returncode == 1
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith(f"ValueError: model: {NAME!r} is in the index of {cache} but its "
                           f"library in {folder} is missing or fails its check; register it "
                           "again (runner.register(definition), or --model-file)"), last
    assert not marker.exists()
    cli = _cli(cache, "simulate", "--model", NAME, "--road", "step", "--height", "0.1",
               "--t-end", "1", "-o", "-")
    assert cli.returncode == 2 and cli.stderr.count("\n") == 1
    assert "register it again" in cli.stderr
    assert not marker.exists()


def test_processes_registering_at_once_keep_every_name(tmp_path):
    cache = _private_cache(tmp_path / "cache")
    key = "0" * 64
    script = ("import sys; from pathlib import Path; from runner import registry\n"
              "for i in range(40):\n"
              "    registry._record(Path(sys.argv[1]), f'{sys.argv[2]}_{i}', sys.argv[3])\n")
    writers = [subprocess.Popen([sys.executable, "-c", script, str(cache), f"m{w}", key],
                                cwd=ROOT) for w in range(4)]
    assert [w.wait() for w in writers] == [0] * 4
    index = json.loads((cache / "index.json").read_text())
    assert sorted(index) == sorted(f"m{w}_{i}" for w in range(4) for i in range(40))


def test_what_needs_the_equations_reads_them_from_the_entry_in_a_new_process(cache, tmp_path):
    """An FMU, the C export and the definition of a model registered by another process:
    its definition is read from its cache entry, after the entry's checks."""
    assert runner.register(oscillator("my_equations")) == "my_equations"
    script = (f"import runner; from runner import registry; "
              f"d = registry.definition('my_equations'); print(d.fingerprint()); "
              f"runner.fmu.build('my_equations', {str(tmp_path / 'fmu')!r}); "
              f"runner.export_c('my_equations', {str(tmp_path / 'c')!r})")
    done = _python(cache, script)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == [oscillator("my_equations").fingerprint()]
    assert (tmp_path / "fmu" / "my_equations.fmu").is_file()
    assert (tmp_path / "c" / "quartercar.h").is_file()


def test_a_tampered_definition_is_refused_not_unpickled(cache, tmp_path):
    assert runner.register(oscillator("my_tampered")) == "my_tampered"
    (folder,) = (p for p in (cache / "models").iterdir() if (p / "definition.pickle").exists())
    marker = tmp_path / "UNPICKLED"
    evil = tmp_path / "evil.pickle"  # unpickling it would write the marker
    subprocess.run([sys.executable, "-c",
                    "import pickle, sys\n"
                    "class E:\n"
                    "    def __reduce__(self):\n"
                    f"        return (open, ({str(marker)!r}, 'w'))\n"
                    f"open({str(evil)!r}, 'wb').write(pickle.dumps(E()))"], check=True)
    os.replace(evil, folder / "definition.pickle")
    done = _python(cache, "from runner import registry; registry.definition('my_tampered')")
    assert done.returncode == 1 and not marker.exists()
    assert re.search(r"ValueError: model: 'my_tampered' was registered in another process and "
                     r"its cache entry holds no definition that passes its checks", done.stderr)
