"""``esail-ocp reproduce``: the paper's figures and numbers (:mod:`esail_ocp.paper.reproduce`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from esail_ocp.cli.checks import check_output_dir
from esail_ocp.paper.reproduce import DEFAULT_OUT, reproduce

__all__ = ["add_arguments", "main"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``esail-ocp reproduce``."""
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output folder (default {DEFAULT_OUT})")
    parser.add_argument("--no-minimum-time", action="store_true",
                        help="skip the minimum-time rows (no Ipopt solves)")


def main(args: argparse.Namespace) -> int:
    """Run the reproduction; print the table; exit 1 if a paper number is not matched."""
    try:
        check_output_dir(args.out, "--out")
    except ValueError as exc:
        print(f"esail-ocp reproduce: error: {exc}", file=sys.stderr)
        return 2
    rows = reproduce(args.out, with_minimum_time=not args.no_minimum_time)
    print((args.out / "paper_numbers.md").read_text())
    missing = [r.key for r in rows if r.paper is not None and r.agrees is not True]
    if missing:
        print(f"NOT reproduced: {', '.join(missing)}", file=sys.stderr)
        return 1
    return 0
