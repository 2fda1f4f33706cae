"""Write the README's speed section from the benchmarks' records, so that no figure there is typed by hand.

Run the benchmarks with ``--record`` on an otherwise idle machine, then this script::

    python benchmarks/bench_foundation.py --record results/benchmarks/foundation.json
    python benchmarks/bench_mintime.py --profile --record results/benchmarks/mintime.json
    python benchmarks/bench_study.py --cold --record results/benchmarks/study.json
    python benchmarks/bench_continuation.py --record results/benchmarks/continuation.json
    python benchmarks/bench_continuation.py --radii 0.387 1.524 3.3 --ac 0.02 1 --points 35 \
        --record results/benchmarks/continuation.json
    python benchmarks/bench_revolutions.py --record results/benchmarks/revolutions.json
    python benchmarks/bench_revolutions.py --build --record results/benchmarks/build.json
    python scripts/write_speed_table.py

The study wall times come from ``results/studies/wall_times.jsonl`` (``benchmarks/bench_maps.py --record``),
the latest run of each study on a process pool.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BENCH = REPO / "results" / "benchmarks"
BEGIN, END = "<!-- speed-table:begin -->", "<!-- speed-table:end -->"


def _load(name: str) -> dict | None:
    path = BENCH / f"{name}.json"
    return json.loads(path.read_text()) if path.exists() else None


def _foundation_rows(data: dict) -> list[str]:
    rows = {r["case"]: r["wall_s"] for r in data["rows"]}
    grid = next(k for k in rows if k.startswith("Fig. 4 grid") and k.endswith("(cold)"))
    return [f"| {grid} | `python benchmarks/bench_foundation.py` | {rows[grid]:.2f} s |",
            f"| analytic trajectory, all of Eqs. (5)-(12), 10^6 times | same | "
            f"{rows['analytic_trajectory, all of Eqs. (5)-(12), 1e6 times']:.2f} s |"]


def _mintime_rows(data: dict) -> list[str]:
    best = data["best"]

    def split(key: str) -> str:
        r = best[key]
        rest = r["wall_s"] - r["build_s"] - r["ipopt_s"] - r["verify_s"]
        return (f"{r['wall_s']:.2f} s = {r['build_s']:.3f} + {r['ipopt_s']:.3f} + {r['verify_s']:.3f} + {rest:.3f}, "
                f"{r['iterations']} iterations, t_f {r['t_f_days']:.6f} d")

    cmd = "`python benchmarks/bench_mintime.py --profile`"
    after, second = best["after cold"], best["after second"]
    return [
        f"| Earth-Mars, fresh process, cold: wall = NLP build + Ipopt + verification + rest | {cmd} | "
        f"{split('after cold')} |",
        f"| the same, MX NLPs with CasADi's derivatives of the whole graph (this round's start) | same | "
        f"{split('graph cold')} |",
        f"| the same, SX NLPs built for every solve (before issue 9) | same | {split('before cold')} |",
        f"| Earth-Mars again in the same process (cached NLPs) | same | {second['wall_s']:.2f} s "
        f"(Ipopt {second['ipopt_s']:.3f} s), {second['hits']} cache hits, t_f "
        f"{abs(after['t_f_days'] - second['t_f_days']):.1e} d from the cold solve's; "
        f"{best['graph second']['wall_s']:.2f} s with CasADi's derivatives (best of {data['repeat']}, "
        f"{data['date']}) |",
    ]


def _study_rows(data: dict) -> list[str]:
    runs = {(r["label"], r["workers"]): r for r in data["runs"]}
    cont1, cont2 = runs[("continuation", 1)], runs[("continuation", 2)]
    cold1, cold2 = runs.get(("all cold", 1)), runs.get(("all cold", 2))
    cmd = f"`python benchmarks/{data['benchmark']}`"
    rows = [f"| {data['cases']}-case Earth-Mars a_c sweep, continuation ({data['chains']} chains cut by estimated "
            f"work), 1 / 2 workers | {cmd} | {cont1['wall']:.1f} s / {cont2['wall']:.1f} s "
            f"(two workers {cont1['wall'] / cont2['wall']:.2f} times faster), {cont1['iterations']} Ipopt iterations, "
            f"solver cache {cont1['hits']} hits / {cont1['misses']} misses |"]
    if cold1 and cold2:
        rows.append(f"| the same 20 cases all cold, 1 / 2 workers | same | {cold1['wall']:.1f} s / "
                    f"{cold2['wall']:.1f} s, {cold1['iterations']} Ipopt iterations; continuation on 2 workers is "
                    f"{cold2['wall'] / cont2['wall']:.2f} times as fast as all cold on 2 |")
    return rows


def _table(caption: str, header: list[str], rows: list[list[str]]) -> list[str]:
    """A captioned Markdown table, after a blank line."""
    return ["", caption, "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header),
            *("| " + " | ".join(row) + " |" for row in rows)]


def _revolution_table(data: dict) -> list[str]:
    rows = [[r["case"], f"{r['revolutions']:.1f}", f"{r['t_f_days']:.1f}", str(r["nodes"]), str(r["iterations"]),
             f"{r['wall_s']:.2f}", f"{r['build_s']:.2f}", f"{r['ipopt_s']:.2f}", f"{r['us_per_node_iteration']:.2f}",
             str(r["verified"])] for r in data["rows"] if " x 4" not in r["case"]]
    return _table(f"Seconds per case against revolutions (`python benchmarks/{data['benchmark']}`, {data['date']}; "
                  "each case cold, the default pipeline):",
                  ["case", "revolutions", "t_f [d]", "nodes", "Ipopt it", "wall [s]", "NLP build [s]", "Ipopt [s]",
                   "Ipopt us per node and iteration", "verified"], rows)


def _build_table(data: dict) -> list[str]:
    rows = [[str(r["intervals"]), str(r["nodes"]), f"{r['assembled_build_s']:.2f}",
             f"{r['assembled_first_iteration_s']:.2f}", f"{r['graph_build_s']:.2f}",
             f"{r['graph_first_iteration_s']:.2f}"] for r in data["rows"]]
    return _table(f"NLP construction against nodes (`python benchmarks/{data['benchmark']}`, {data['date']}; "
                  "Earth-Mars on one uniform N x 4 mesh, then one Ipopt iteration):",
                  ["intervals", "nodes", "build, assembled derivatives [s]", "first iteration [s]",
                   "build, CasADi's derivatives of the graph [s]", "first iteration [s]"], rows)


def _continuation_table(data: dict) -> list[str]:
    rows = []
    for run in data["runs"]:
        st = run["settings"]
        cont, cold = st.get("continuation"), st.get("cold")
        if cont is None or cold is None:
            continue
        extra = "; ".join(f"{name} {st[name]['wall']:.1f} s" for name in ("no-dual-limit", "skip-after-fallback")
                          if name in st)
        diff = cold.get("against_first", {})
        rows.append([f"{run['lines']} (`{run['command']}`, {run['date']})", f"{cont['wall']:.1f} s",
                     f"{cold['wall']:.1f} s", f"{cold['wall'] / cont['wall']:.2f}",
                     f"{cont['iterations']} / {cold['iterations']}",
                     f"{cont['kept']} kept, {cont['fell_back']} fell back, of {run['warm_cases']}",
                     extra or "(not run)",
                     f"{diff.get('over_1e-5_days', 0)} of {diff.get('verified_both', 0)}, up to "
                     f"{diff.get('largest_days', 0.0):.3g} d"])
    return _table("What continuation pays: each line one chain in one process, from the largest a_c down "
                  "(`benchmarks/bench_continuation.py`; no-dual-limit: without `Heuristics.continuation_dual_limit`; "
                  "skip-after-fallback: `Heuristics.continuation_after_fallback` off):",
                  ["lines", "continuation", "all cold", "cold / continuation", "Ipopt it (continuation / cold)",
                   "warm cases", "no-dual-limit; skip-after-fallback", "t_f differing from cold by > 1e-5 d"], rows)


def _study_walls() -> list[str]:
    path = REPO / "results" / "studies" / "wall_times.jsonl"
    if not path.exists():
        return []
    entries = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    pool: dict[str, list[dict]] = {}
    for e in entries:
        if e["executor"] == "process pool":
            pool.setdefault(e["study"], []).append(e)
    rows = []
    for name, runs in pool.items():
        last = runs[-1]
        earlier = f"{runs[-2]['wall_s']:.1f} s ({runs[-2]['date']})" if len(runs) > 1 else ""
        rows.append([name, str(last["cases"]), f"{last['wall_s']:.1f} s ({last['date']})", earlier,
                     f"{last['sum_of_case_solve_times_s']:.0f} s", last["comparison"] or "(none)"])
    return _table("Shipped studies on a process pool of 2 workers (`python benchmarks/bench_maps.py NAME --out DIR "
                  "--compare results/studies/NAME --record results/studies/wall_times.jsonl`; the earlier run is "
                  "the one before it in that file):",
                  ["study", "cases", "wall", "earlier wall", "sum of case solve times",
                   "against the table it replaced"], rows)


def speed_section() -> str:
    lines = [BEGIN, "*Written by `python scripts/write_speed_table.py` from `results/benchmarks/*.json` and "
             "`results/studies/wall_times.jsonl`: the 2-core development machine, shared, so compare ratios within "
             "one run.*", "", "| what | command | figure |", "|---|---|---|"]
    for name, rows in (("foundation", _foundation_rows), ("mintime", _mintime_rows), ("study", _study_rows)):
        data = _load(name)
        if data is not None:
            lines += rows(data)
    revolutions = _load("revolutions")
    if revolutions is not None:
        lines += _revolution_table(revolutions)
    build = _load("build")
    if build is not None:
        lines += _build_table(build)
    continuation = _load("continuation")
    if continuation is not None:
        lines += _continuation_table(continuation)
    lines += _study_walls()
    return "\n".join(lines + [END])


def main() -> int:
    readme = REPO / "README.md"
    text = readme.read_text()
    block = speed_section()
    pattern = re.compile(re.escape(BEGIN) + ".*?" + re.escape(END), re.S)
    if not pattern.search(text):
        raise SystemExit(f"README.md has no {BEGIN} ... {END} block")
    readme.write_text(pattern.sub(lambda _: block, text))
    print(block)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
