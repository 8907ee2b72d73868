"""Shared helpers: the exact solution of the linear models; the hypothesis profiles; a
private model cache and a planted library for the tests that register models."""

import contextlib
import os
import shutil
import subprocess

import numpy as np
import pytest
from hypothesis import settings
from scipy.linalg import expm

import runner
from derive import ctext
from runner import _library, registry

# Bounded example counts: "ci" (derandomised: a CI run is repeatable), "dev" (new
# examples each run), "fuzz" (HYPOTHESIS_PROFILE=fuzz, for a long hunt).
settings.register_profile("dev", max_examples=25, deadline=None)
settings.register_profile("ci", max_examples=25, deadline=None, derandomize=True)
settings.register_profile("fuzz", max_examples=2000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))


@contextlib.contextmanager
def registry_kept():
    """The models registered inside the block are forgotten after it."""
    known = [(d, dict(d)) for d in (_library.MODEL_INFO, _library._LIBRARIES,
                                    registry._DEFINITIONS)]
    try:
        yield
    finally:
        for d, before in known:
            d.clear()
            d.update(before)


@pytest.fixture(autouse=True, scope="module")
def _registered_models_forgotten():
    """Each test module starts with the models that were known before it."""
    with registry_kept():
        yield


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A private, empty cache folder; the models registered meanwhile are forgotten after."""
    root = tmp_path / "cache"
    (root / "models").mkdir(parents=True, mode=0o700)
    root.chmod(0o700)
    monkeypatch.setenv("QUARTERCAR_CACHE", str(root))
    with registry_kept():
        yield root


@pytest.fixture
def planted(tmp_path):
    """A library whose constructor writes the marker file ``tmp_path / "PLANTED"``."""
    if shutil.which("cc") is None:
        pytest.skip("no C compiler")
    marker = tmp_path / "PLANTED"
    source = tmp_path / "planted.c"
    source.write_text("#include <stdio.h>\n"
                      "__attribute__((constructor)) static void planted(void) {\n"
                      f"    FILE *f = fopen({ctext.c_string(marker)}, \"w\");\n"
                      "    if (f) fclose(f);\n"
                      "}\n")
    library = tmp_path / "planted.so"
    subprocess.run(["cc", "-shared", "-fPIC", "-o", str(library), str(source)], check=True)
    return library, marker


def paper_vector(model, params=None):
    """The p argument of ``model`` at the paper values (with overrides)."""
    values = {**runner.default_params(model), **runner.PAPER_PARAMS, **(params or {})}
    return np.array([values[n] for n in runner.rhs(model).parameter_names])


def exact_step_response(model, height, t, params=None):
    """x(t) from rest under xr = height for t >= 0: the models are linear,
    x' = A x + b xr, so x(t) = A^-1 (e^{A t} - I) b height (matrix exponential)."""
    p = paper_vector(model, params)
    A = runner.jacobian(model)(np.zeros(4), np.zeros(1), p)
    b = runner.rhs(model)(np.zeros(4), np.ones(1), p)
    A_inv = np.linalg.inv(A)
    return np.array([A_inv @ (expm(A * ti) - np.eye(4)) @ b * height for ti in t]).T


@pytest.fixture
def exact():
    return exact_step_response
