"""``esail-ocp study NAME``: run a shipped parameter study, resumable and parallel.

Examples
--------
::

    esail-ocp study --list
    esail-ocp study ac-sweep                         # both cores, results/studies/ac-sweep/
    esail-ocp study ac-sweep --ac 0.05:0.5:10 --out /tmp/coarse
    esail-ocp study alpha-max --workers 1
    esail-ocp study phased-mars --scheduler tcp://10.0.0.5:8786

A study that is stopped (Ctrl-C, kill -9, a lost machine) is started again
with the same command: finished cases are skipped.  Exit status: 0 if every
case is ok, 1 if some case failed or did not verify, 2 for a bad command line
or study definition, 3 if the executor itself failed, 130 if interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from esail_ocp.constants import AU, MM_PER_S2

__all__ = ["add_arguments", "main", "parse_values"]


def parse_values(tokens: list[str], field: str) -> tuple[float, ...]:
    """Numbers from the command line: each token a value or ``LOW:HIGH:N``.

    ``LOW:HIGH:N`` is ``N`` values from LOW to HIGH, log-spaced if both are
    positive and ``field`` is ``--ac``, evenly spaced otherwise.
    """
    values: list[float] = []
    for token in tokens:
        for part in token.replace(",", " ").split():
            if ":" in part:
                try:
                    low, high, n = part.split(":")
                    low, high, n = float(low), float(high), int(n)
                except ValueError:
                    raise ValueError(f"{field}: {part!r} is not LOW:HIGH:N") from None
                if n < 1:
                    raise ValueError(f"{field}: N must be >= 1 in {part!r}")
                logarithmic = field == "--ac" and low > 0 and high > 0
                grid = np.geomspace(low, high, n) if logarithmic else np.linspace(low, high, n)
                values += [float(f"{v:.6g}") for v in grid]
            else:
                try:
                    values.append(float(part))
                except ValueError:
                    raise ValueError(f"{field}: {part!r} is not a number") from None
    return tuple(values)


def _collocation_overrides(items: list[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep:
            raise ValueError(f"--collocation: expected KEY=VALUE, got {item!r}")
        low = text.strip().lower()
        if low in ("true", "false"):
            value: Any = low == "true"
        else:
            try:
                value = int(text)
            except ValueError:
                try:
                    value = float(text)
                except ValueError:
                    value = text
        out[key.strip()] = value
    return out


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``esail-ocp study`` to ``parser``."""
    parser.add_argument("name", nargs="?", help="study name (see --list)")
    parser.add_argument("--list", action="store_true", help="list the shipped studies and exit")
    grid = parser.add_argument_group("grid overrides (replace an axis of the study)")
    grid.add_argument("--ac", nargs="+", metavar="MM_S2", help="a_c values [mm/s^2], or LOW:HIGH:N (log-spaced)")
    grid.add_argument("--alpha-max", nargs="+", metavar="DEG", help="alpha_max values [deg], or LOW:HIGH:N")
    grid.add_argument("--target-radius", nargs="+", metavar="AU", help="target radii [AU], or LOW:HIGH:N")
    grid.add_argument("--phase", nargs="+", metavar="DEG", help="target initial phase angles [deg], or LOW:HIGH:N")
    grid.add_argument("--chain-length", type=int, metavar="N", help="largest number of cases in one continuation chain")
    grid.add_argument("--compare-cold", action="store_true",
                      help="also solve every warm-started case cold and keep the lower t_f")
    grid.add_argument("--collocation", action="append", default=[], metavar="KEY=VALUE",
                      help="numerical option of the solver, e.g. intervals=30 (repeatable)")
    run = parser.add_argument_group("execution")
    run.add_argument("--out", type=Path, metavar="DIR", help="output folder (default results/studies/NAME)")
    run.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: all cores)")
    run.add_argument("--serial", action="store_true", help="solve in this process, one case after another")
    run.add_argument("--scheduler", metavar="ADDRESS", help="run on a Dask cluster, e.g. tcp://HOST:8786")
    run.add_argument("--fresh", action="store_true", help="ignore stored results and solve every case again")
    run.add_argument("--retry-failed", action="store_true", help="solve again the stored cases that were not ok")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    run.add_argument("--no-plots", action="store_true", help="do not write the figures")
    run.add_argument("--solver", metavar="MODULE:NAME",
                     help="a picklable solve_case(problem, warm_start) to use instead of the Ipopt solver")


def _load_solver(spec: str):
    module_name, sep, attr = spec.partition(":")
    if not sep or not module_name or not attr:
        raise ValueError(f"--solver: expected MODULE:NAME, got {spec!r}")
    return getattr(importlib.import_module(module_name), attr)


def _study_from_args(args: argparse.Namespace):
    from esail_ocp.registry import get_study

    study = get_study(args.name)
    changes: dict[str, Any] = {}
    if args.ac:
        changes["characteristic_acceleration"] = tuple(v * MM_PER_S2 for v in parse_values(args.ac, "--ac"))
    if args.alpha_max:
        changes["alpha_max"] = tuple(math.radians(v) for v in parse_values(args.alpha_max, "--alpha-max"))
    if args.target_radius:
        changes["target_radius"] = tuple(v * AU for v in parse_values(args.target_radius, "--target-radius"))
    if args.phase:
        changes["target_phase"] = tuple(math.radians(v) for v in parse_values(args.phase, "--phase"))
    if args.chain_length is not None:
        changes["chain_length"] = args.chain_length
    if args.compare_cold:
        changes["compare_cold"] = True
    if args.collocation:
        from esail_ocp.mintime.problem import Collocation

        base = study.options if study.options is not None else Collocation()
        changes["options"] = base.with_overrides(**_collocation_overrides(args.collocation))
    if any(k in ("characteristic_acceleration", "alpha_max", "target_radius", "target_phase") for k in changes) \
            and study.product == "zip":
        changes["product"] = "grid"
    return study.with_overrides(**changes) if changes else study


def main(args: argparse.Namespace) -> int:
    """Run ``esail-ocp study`` with parsed ``args``; returns the exit status."""
    from esail_ocp.studies.run import StudyExecutionError, run_study

    if args.list or not args.name:
        from esail_ocp.registry import named_studies

        for name, study in named_studies().items():
            print(f"{name:14s} {len(study.cases()):4d} cases  {study.description}")
        return 0 if args.list else 2
    try:
        study = _study_from_args(args)
        solver = _load_solver(args.solver) if args.solver else None
        if sum(bool(x) for x in (args.serial, args.scheduler)) > 1:
            raise ValueError("--serial and --scheduler exclude each other")
        if args.workers is not None and args.workers < 1:
            raise ValueError(f"--workers must be >= 1, got {args.workers}")
    except (ValueError, ImportError, AttributeError) as exc:
        print(f"esail-ocp study: error: {exc}", file=sys.stderr)
        return 2
    executor = "serial" if args.serial else args.scheduler
    print(f"study {study.name}: {len(study.cases())} cases in {len(study.chains())} continuation chains",
          file=sys.stderr)
    try:
        result = run_study(study, args.out, solve_case=solver, executor=executor, workers=args.workers,
                           resume=not args.fresh, retry_failed=args.retry_failed, progress=not args.no_progress,
                           plots=not args.no_plots)
    except StudyExecutionError as exc:
        print(f"esail-ocp study: {exc}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("\nesail-ocp study: interrupted; finished cases are stored, run the same command to resume",
              file=sys.stderr)
        return 130
    print(result.summary())
    return 0 if result.count("ok") == len(result.records) == len(study.cases()) else 1


if __name__ == "__main__":  # python -m esail_ocp.cli.study NAME ...
    _parser = argparse.ArgumentParser(prog="esail-ocp study", description=__doc__.split("\n")[0])
    add_arguments(_parser)
    sys.exit(main(_parser.parse_args()))
