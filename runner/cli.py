"""Command line: ``python -m runner simulate ...`` and ``python -m runner report``.

Bad input (argparse's usage errors included) exits with status 2 and one
line on stderr, and writes no output file.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from . import MODELS, OUTPUT_NAMES, STATE_NAMES, roads
from .csvfile import write_csv
from .simulation import simulate


class UsageError(Exception):
    """A user error: reported in one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's usage errors, in one line
        raise UsageError(message)


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def _assignment(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    return name.strip(), _number(value)


#: road name -> (CLI options it takes, in the road's field order)
_ROAD_OPTIONS = {
    "step": ("height", "t0"),
    "pothole": ("depth", "length", "speed", "t0"),
    "bump": ("height", "length", "speed", "t0"),
    "sine": ("amplitude", "frequency", "t0"),
}


def _parser() -> _Parser:
    parser = _Parser(prog="python -m runner", description="Quarter-car simulations.")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = commands.add_parser("simulate", help="simulate one model over one road, write CSV")
    sim.add_argument("--model", required=True, choices=MODELS)
    sim.add_argument("--road", required=True, choices=tuple(_ROAD_OPTIONS))
    for name, unit in (("height", "m"), ("depth", "m"), ("length", "m"), ("speed", "m/s"),
                       ("amplitude", "m"), ("frequency", "Hz"), ("t0", "s")):
        sim.add_argument(f"--{name.replace('_', '-')}", type=_number, help=f"road {name} [{unit}]")
    sim.add_argument("--t-end", required=True, type=_number, help="end time [s]")
    sim.add_argument("--set", action="append", type=_assignment, default=[], metavar="NAME=VALUE",
                     help="override a parameter of runner.PAPER_PARAMS (repeatable)")
    sim.add_argument("--rtol", type=_number, default=1e-6)
    sim.add_argument("--atol", type=_number, default=1e-9)
    sim.add_argument("--dt", type=_number,
                     help="output interval [s] (default: every accepted step)")
    sim.add_argument("-o", "--output", required=True, help="CSV file to write")
    rep = commands.add_parser("report", help="run the paper's studies, write the report folder")
    rep.add_argument("-o", "--output", default="report", help="folder to write (default: report)")
    rep.add_argument("--quick", action="store_true", help="small grids (a fast preview)")
    rep.add_argument("--no-pdf", action="store_true", help="do not compile report.tex")
    return parser


def _road(args: argparse.Namespace) -> roads.Road:
    fields = _ROAD_OPTIONS[args.road]
    given = {f: getattr(args, f) for f in fields if getattr(args, f) is not None}
    missing = [f for f in fields if f != "t0" and f not in given]
    if missing:
        raise UsageError(f"--road {args.road} needs --{' --'.join(missing)}")
    extra = [f for f in ("height", "depth", "length", "speed", "amplitude", "frequency")
             if f not in fields and getattr(args, f) is not None]
    if extra:
        raise UsageError(f"--road {args.road} does not take --{' --'.join(extra)}")
    return roads.ROADS[args.road](**given)


def _simulate(args: argparse.Namespace) -> None:
    if not Path(args.output).resolve().parent.is_dir():
        raise UsageError(f"-o: the folder of {args.output!r} does not exist")
    road = _road(args)
    if args.t_end <= 0:
        raise UsageError(f"--t-end: expected a value > 0 [s], got {args.t_end:g}")
    t_eval = None
    if args.dt is not None:
        if args.dt <= 0:
            raise UsageError(f"--dt: expected a value > 0 [s], got {args.dt:g}")
        t_eval = np.linspace(0.0, args.t_end, round(args.t_end / args.dt) + 1)
    sol = simulate(args.model, road, args.t_end, params=dict(args.set), rtol=args.rtol,
                   atol=args.atol, t_eval=t_eval)
    if not sol.success:
        raise RuntimeError(sol.message)
    header = ("t", *STATE_NAMES, "xr", *OUTPUT_NAMES)
    columns = [sol.t, *sol.y, road.displacement(sol.t), *(sol.outputs[n] for n in OUTPUT_NAMES)]
    write_csv(args.output, header, np.column_stack(columns))


def _report(args: argparse.Namespace) -> None:
    from .report import BeyondConfig, StudyConfig, build  # matplotlib, SymPy: only here

    result = build(args.output, config=StudyConfig.quick() if args.quick else None,
                   beyond=BeyondConfig.quick() if args.quick else None, pdf=not args.no_pdf)
    print(f"report: wrote {result.folder} in {result.seconds:.1f} s; {result.pdf_note}")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    try:
        args = _parser().parse_args(argv)
        if args.command == "simulate":
            _simulate(args)
        elif args.command == "report":
            _report(args)
    except (UsageError, ValueError) as error:
        print(f"python -m runner: error: {error}", file=sys.stderr)
        return 2
    except (RuntimeError, OSError) as error:
        print(f"python -m runner: failed: {error}", file=sys.stderr)
        return 1
    return 0
