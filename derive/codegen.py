"""Write ``generated/``: CasADi C code, the Jinja-templated wrappers, the manifest.

Everything written is a pure function of the sources in ``derive/`` and the
pinned tool versions: no timestamps, no random or hash-derived names, files
in a fixed order. Files whose content is unchanged are not touched, so their
modification times stay put.
"""

from __future__ import annotations

import hashlib
import json
import math
import tempfile
from pathlib import Path

import casadi as ca
import jinja2
import sympy as sp

from . import blocks, kernels, models, parameters
from .tableau import DOPRI5, HAIRER
from .to_casadi import casadi_functions, dp5_stages_function, reciprocal_parameters

#: The tool versions that write ``generated/``; ``make derive`` refuses others.
PINNED_TOOLS = {"sympy": "1.14.0", "casadi": "3.8.2"}

CASADI_BASENAME = "quartercar_casadi"
HEADER = "quartercar.h"
WRAPPERS = "quartercar_wrappers.c"
KERNELS = "quartercar_dopri5.c"
MANIFEST = "manifest.json"

_HERE = Path(__file__).resolve().parent
_TEMPLATES = _HERE / "templates"


def check_tool_versions() -> None:
    """Raise RuntimeError unless the installed SymPy and CasADi are the pinned ones."""
    found = {"sympy": sp.__version__, "casadi": ca.__version__}
    if found != PINNED_TOOLS:
        raise RuntimeError(
            f"generated/ is written with {PINNED_TOOLS}, found {found}; "
            "install the pinned versions (make venv) before make derive"
        )


def inputs_sha256() -> str:
    """SHA-256 over the derive sources and templates (paths and contents, newline-normalised)."""
    digest = hashlib.sha256()
    files = sorted(p for p in _HERE.rglob("*") if p.is_file() and p.suffix in {".py", ".j2"})
    for path in files:
        digest.update(path.relative_to(_HERE).as_posix().encode() + b"\0")
        digest.update(path.read_bytes().replace(b"\r\n", b"\n") + b"\0")
    return digest.hexdigest()


def _finite_or_none(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _functions(model: str) -> tuple[str, ...]:
    """The functions of ``model`` with plain and batched C wrappers."""
    return ("rhs", "outputs", "jac") + (("outputs_sliding",) if model in models.SLIDING else ())


def _branch_parameters(model: str) -> list[str]:
    """The parameters that are the law's coefficient below and above the switching surface."""
    branches = models.sliding(model).branches
    names = {s: s.name for s in models.BY_NAME[model].parameters}
    if not all(b in names for b in branches):
        raise ValueError(f"{model}: the law's branch coefficients {branches} must be parameters")
    return [names[b] for b in branches]


def manifest() -> dict:
    """The manifest: models, names, units, orders, tool versions and input hash."""
    return {
        "format": 1,
        "tools": dict(PINNED_TOOLS),
        "inputs_sha256": inputs_sha256(),
        "states": [
            {"name": n, "unit": u} for n, u in zip(models.STATE_NAMES, models.STATE_UNITS)
        ],
        "inputs": [
            {"name": n, "unit": u} for n, u in zip(models.INPUT_NAMES, models.INPUT_UNITS)
        ],
        "outputs": [
            {"name": o.name, "unit": o.unit, "description": o.description} for o in models.OUTPUTS
        ],
        "parameters": [
            {
                "name": p.name,
                "unit": p.unit,
                "description": p.description,
                "paper_value": p.paper_value,
                "minimum": p.minimum,
                "minimum_inclusive": p.minimum_inclusive,
                "maximum": _finite_or_none(p.maximum),
            }
            for p in parameters.PARAMETERS
        ],
        "models": [
            {
                "name": m.name,
                "description": m.description,
                "parameters": [s.name for s in m.parameters],
                "sliding": m.name in models.SLIDING,
                **({"branches": _branch_parameters(m.name)} if m.name in models.SLIDING else {}),
                "reciprocals": [s.name for s in reciprocal_parameters(m.name)],
                "functions": {f: f"{m.name}_{f}" for f in _functions(m.name)},
                "c_eval": {f: f"{m.name}_{f}_eval" for f in _functions(m.name)},
                "c_batch": {f: f"{m.name}_{f}_batch" for f in _functions(m.name)},
            }
            for m in models.MODELS
        ],
    }


def _stage_blocks() -> dict[str, str]:
    """Model -> the lane-blocked C of its stage function, for the models that have one.

    (Not the models integrated mode by mode: their lanes need different functions.)
    """
    out = {}
    for m in models.MODELS:
        stages = dp5_stages_function(m.name)
        if m.name not in models.SLIDING and blocks.supported(stages):
            out[m.name] = blocks.lane_block_c(stages, f"{m.name}_dp5_stages_block", "QC_DP5_BLOCK",
                                              "QC_DP5_CLONES ")
    return out


def _byte_rows(text: str, per_row: int = 16) -> list[list[int]]:
    data = text.encode()
    return [list(data[i:i + per_row]) for i in range(0, len(data), per_row)]


def render_sources() -> dict[str, str]:
    """All files of ``generated/``, by file name, as text."""
    check_tool_versions()
    meta = manifest()
    manifest_text = json.dumps(meta, indent=2, sort_keys=False) + "\n"
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(_TEMPLATES),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
    )
    context = {
        "tools": ", ".join(f"{k} {v}" for k, v in PINNED_TOOLS.items()),
        "models": meta["models"],
        "n_states": len(models.STATE_NAMES),
        "n_inputs": len(models.INPUT_NAMES),
        "n_outputs": len(models.OUTPUTS),
        "manifest_bytes": _byte_rows(manifest_text),
        "stages": DOPRI5.stages,
        "c": [repr(float(v)) for v in DOPRI5.c],
        "e": [repr(float(v)) for v in DOPRI5.e],
        "d": [repr(float(v)) for v in DOPRI5.d],
        "ctl": HAIRER,
        "lanes_fields": kernels.LANES_FIELDS,
        "events": kernels.EVENTS,
        "block_lanes": kernels.BLOCK_LANES,
        "blocks": _stage_blocks(),
        "modes": kernels.MODES,
        "n_indicators": kernels.N_INDICATORS,
    }
    files = {
        HEADER: env.get_template(HEADER + ".j2").render(context),
        WRAPPERS: env.get_template(WRAPPERS + ".j2").render(context),
        KERNELS: env.get_template(KERNELS + ".j2").render(context),
        MANIFEST: manifest_text,
    }
    generator = ca.CodeGenerator(CASADI_BASENAME + ".c", {"with_header": True})
    for m in models.MODELS:
        for function in casadi_functions(m.name).values():
            generator.add(function)
        # a switching model is integrated mode by mode (see derive.models.Sliding)
        variants = ("rhs_damper", "rhs_sliding") if m.name in models.SLIDING else ("rhs",)
        for rhs in variants:
            generator.add(dp5_stages_function(m.name, rhs))
    with tempfile.TemporaryDirectory() as tmp:
        generator.generate(tmp + "/")
        for suffix in (".c", ".h"):
            name = CASADI_BASENAME + suffix
            files[name] = (Path(tmp) / name).read_text()
    return dict(sorted(files.items()))


def write(outdir: Path) -> list[Path]:
    """Write the generated files into ``outdir``; return the paths that changed."""
    outdir.mkdir(parents=True, exist_ok=True)
    changed = []
    for name, text in render_sources().items():
        path = outdir / name
        if not path.exists() or path.read_text() != text:
            tmp = path.with_name(path.name + ".tmp")
            tmp.write_text(text)
            tmp.replace(path)
            changed.append(path)
    return changed
