"""Write the tables and findings of README.md and results/studies/README.md from the committed results.

Every number in the blocks between ``<!-- eq5-findings:begin -->`` and
``<!-- eq5-findings:end -->`` comes from ``results/studies/eq5-bands`` (written by
``esail-ocp study eq5-bands``): the band table, how many cases it rests on, the
grid's resolution, how many cases the cross-solve and the monotonicity repair
improved.  Run it after the study::

    esail-ocp study eq5-bands && python scripts/explain_eq5_bands.py && python scripts/write_findings.py
"""

from __future__ import annotations

import re
from pathlib import Path

from esail_ocp.analysis.bands import band_rows, edge_text
from esail_ocp.analysis.maps import EQ5_TOLERANCE
from esail_ocp.mintime.record import eq5_holds
from esail_ocp.problems.studies import get_study
from esail_ocp.studies import read_summary
from esail_ocp.studies.refine import monotonicity_violations

REPO = Path(__file__).resolve().parents[1]
STUDY = REPO / "results" / "studies" / "eq5-bands"
BEGIN, END = "<!-- eq5-findings:begin -->", "<!-- eq5-findings:end -->"


def _repairs(records: list[dict]) -> tuple[list[dict], list[dict]]:
    """The cases a re-solve from a neighbour changed: (faster optima found, failures repaired)."""
    changed = [r for r in records if r.get("t_f_before_repair_days") is not None or r.get("status_before_repair")]
    rescued = [r for r in changed if r.get("status_before_repair") in ("failed", "unverified", "error")]
    return [r for r in changed if r not in rescued and r.get("t_f_before_repair_days") is not None], rescued


def findings(link_prefix: str) -> str:
    """The Markdown block: what the refined study shows, with its resolution."""
    study = get_study("eq5-bands")
    refinement = study.refine
    records = read_summary(STUDY)
    ok = [r for r in records if r["status"] == "ok"]
    grid = [r for r in records if r["refinement_round"] == 0]
    values = sorted({r["a_c_mm_s2"] for r in grid})
    spacing = (values[-1] / values[0]) ** (1.0 / (len(values) - 1)) - 1.0
    repaired, rescued = _repairs(records)
    gain = max((r["t_f_before_repair_days"] - r["t_f_days"] for r in repaired), default=0.0)
    rows = band_rows(records, refinement)
    violations = monotonicity_violations(records)
    bad = [r for r in records if r["status"] != "ok"]
    bad_values = ", ".join(f"{r['a_c_mm_s2']:g} ({r['problem']})" for r in bad)
    lines = [
        BEGIN,
        f"*Written by `python scripts/write_findings.py` from `results/studies/eq5-bands` ({len(records)} cases, "
        f"{len(ok)} verified).*",
        "",
        f"Where the thrust time of the minimum-time optimum equals Eq. (5) (alpha_max = 30 deg, a_c from "
        f"{values[0]:g} to {values[-1]:g} mm/s^2): {len(values)} log-spaced a_c per target ({100 * spacing:.1f} % "
        f"apart), then every change of the thrust ratio (threshold {refinement.ratio_tolerance:g}, four orders "
        f"above the solver's 2e-8 noise on it) or of the number of coast arcs bisected to "
        f"{refinement.width / 1e-3:g} mm/s^2 ({len(records) - len(grid)} cases added). At every change both sides "
        f"were also solved from each other's solution and the faster kept (continuation follows one branch of "
        f"local optima), and every case whose t_f grew with a_c was re-solved from its neighbour: "
        f"{len(repaired)} cases improved, by up to {gain:.2f} d; {len(violations)} monotonicity violations "
        f"(beyond 1e-6 relative) are left."
        + (f" {len(rescued)} case(s) that failed or did not verify from their continuation start were solved "
           "and verified from a verified neighbour." if rescued else "")
        + (f" {len(bad)} case(s) failed verification and are drawn as such, not interpolated over "
           f"(a_c = {bad_values} mm/s^2)." if bad else ""),
        "",
        "| target | Eq. (5) fails from [mm/s^2] | to [mm/s^2] | cases inside | largest thrust / Eq. (5) "
        "| at a_c [mm/s^2] |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['problem']} | {edge_text(r['lower_edge_mm_s2'], r['lower_edge_pm_mm_s2'], '(below)')} | "
                     f"{edge_text(r['upper_edge_mm_s2'], r['upper_edge_pm_mm_s2'], '(1, the end of the range)')} | "
                     f"{r['cases_inside']} | {r['largest_ratio']:.4f} | {r['largest_ratio_at_mm_s2']:.4f} |")
    targets = sorted({r["problem"] for r in rows})
    lowest = {p: min(r["lower_edge_mm_s2"] for r in rows if r["problem"] == p) for p in targets}
    last = {p: min((r["lower_edge_mm_s2"] for r in rows if r["problem"] == p and r["upper_edge_mm_s2"] is None),
                   default=float("nan")) for p in targets}
    widths = [r["upper_edge_mm_s2"] - r["lower_edge_mm_s2"] for r in rows if r["upper_edge_mm_s2"] is not None]
    lines += [
        "",
        f"Eq. (5) does not fail at isolated points: it fails on {len(widths)} bounded bands of a_c "
        f"({min(widths):.4f} to {max(widths):.4f} mm/s^2 wide) and everywhere above "
        + " / ".join(f"{last[p]:.3f}" for p in targets) + f" mm/s^2 ({' / '.join(targets)}). Below "
        + " / ".join(f"{lowest[p]:.3f}" for p in targets)
        + " mm/s^2 it holds at every sampled a_c. Inside a band part of a thrust arc flies a pitch below "
        "alpha_max (a short dip on an early arc at the narrow bands, a sweep over tens of days where a coast arc "
        "disappears), so the optimum is no longer bang-coast at |alpha| = alpha_max and the thrust time exceeds "
        "Eq. (5), which is then a lower bound. The ratio leaves 1 continuously: an edge is where it crosses "
        f"1 + {refinement.ratio_tolerance:g}, and the pitch starts to leave the limit a little below it. "
        f"A band narrower than the grid spacing ({100 * spacing:.1f} % of a_c) "
        "that no sample falls into and that changes no coast arc can still be missed. Why the structure "
        f"changes, from the solutions on both sides of band edges: [{link_prefix}why/README.md]"
        f"({link_prefix}why/README.md). Band table as data: [{link_prefix}eq5_bands.csv]({link_prefix}eq5_bands.csv).",
        END,
    ]
    return "\n".join(lines)


MAP_BEGIN, MAP_END = "<!-- map-findings:begin -->", "<!-- map-findings:end -->"
CHATTER_COASTS = 10
"""An unverified case with this many coast arcs or more is counted as a chattering throttle (the bang-coast
optima of the maps have at most a few coast arcs per revolution)."""
MAPS = ("eq5-map-radius", "eq5-map-alpha")
WALL_TIMES = REPO / "results" / "studies" / "wall_times.jsonl"


def _wall_times(name: str) -> str:
    """The measured wall times of ``name`` (``benchmarks/bench_maps.py --record``), one clause each."""
    import json

    if not WALL_TIMES.exists():
        return "not measured"
    entries = [json.loads(line) for line in WALL_TIMES.read_text().splitlines() if line.strip()]
    parts = [f"{e['wall_s'] / 60:.1f} min on a {e['executor']} of {e['workers']} workers on {e['date']} "
             f"({e['solved_now']} solves{_agreement(e.get('comparison', ''))})"
             for e in reversed(entries) if e["study"] == name]  # newest first: the first wrote this table
    return "; ".join(parts) if parts else "not measured"


def _relaxation(name: str) -> str:
    """What the relaxation of ``name`` did, read off its folder (every run that built the table, resumes
    included): the neighbour re-solves tried (``neighbour_attempts.txt``, one result pair each) and the cases
    whose kept optimum a relaxation start found (their ``optima``), or ""."""
    import json

    folder = REPO / "results" / "studies" / name
    attempts = folder / "neighbour_attempts.txt"
    if not attempts.exists():
        return ""
    tried = sum("@" in line for line in attempts.read_text().splitlines())
    if not tried:
        return ""
    rules = ("bump", "changed", "two steps", "edge")
    gains = []
    for path in (folder / "cases").glob("*.json"):
        record = json.loads(path.read_text())
        optima = record.get("optima") or []
        if optima and str(optima[0].get("from", "")).startswith(rules) and record.get("t_f_before_repair_days"):
            gains.append(record["t_f_before_repair_days"] - record["t_f_days"])
    return (f". Relaxation (Refinement.relax, re-solves from verified neighbours): {tried} result pairs tried; "
            f"{len(gains)} cases keep an optimum a relaxation start found"
            + (f", shorter by up to {max(gains):.4g} d" if gains else "")
            + "; a further pass has no candidate left (its fixed point)")


def _singular(records: list[dict], what: str, y_column: str, unit: str) -> str:
    """The verified cases with a singular arc, or ""."""
    singular = [r for r in records if r["status"] == "ok" and (r.get("singular_arcs") or 0) > 0]
    if not singular:
        return ""
    return (f" {len(singular)} verified cases carry a singular arc (an interior throttle, a departure from "
            f"bang-coast: Eq. (5) fails there), at {what} from {min(r[y_column] for r in singular):g} to "
            f"{max(r[y_column] for r in singular):g} {unit} and a_c from {min(r['a_c_mm_s2'] for r in singular):.3g} "
            f"to {max(r['a_c_mm_s2'] for r in singular):.3g} mm/s^2, "
            f"{sum(r['singular_time_days'] for r in singular) / len(singular):.0f} days of singular arc on average.")


def _other_optima(name: str, link_prefix: str) -> str:
    """What ``scripts/compare_runs.py`` found against earlier runs (``other_optima.csv``), or ""."""
    import csv

    path = REPO / "results" / "studies" / name / "other_optima.csv"
    if not path.exists():
        return ""
    rows = list(csv.DictReader(path.open()))
    revs = [k[len("t_f_"):-len("_days")] for k in (rows[0] if rows else {}) if k.startswith("t_f_")
            and k not in ("t_f_now_days", "t_f_shortest_days")]
    runs = " and ".join(revs) or "earlier runs"
    if not rows:
        return f". Against the runs of {runs}, no verified case's t_f differs by more than 0.01 d"
    flips = [r for r in rows if r["verdicts_differ"] == "True"]
    doubtful = [r for r in rows if r["holds_rests_on_longer"] == "True"]
    radii = sorted(float(r["target_radius_au"]) for r in rows if r["target_radius_au"])
    span = "" if not radii else f"{radii[0]:g} AU" if radii[0] == radii[-1] else f"{radii[0]:g} to {radii[-1]:g} AU"
    where = f" (target radius {span})" if span else ""
    cases = "case" if len(rows) == 1 else "cases"
    now = sum(r["shortest_in"] == "now" for r in rows)
    then = len(rows) - now
    return (f". Local optima: against the earlier solvers' runs ({runs}), {len(rows)} verified {cases}{where} "
            f"{'has' if len(rows) == 1 else 'have'} a t_f that differs from one of them by more than 0.01 d, by up "
            f"to {max(abs(float(r['largest_difference_days'])) for r in rows):.0f} d: "
            f"{now} {'is' if now == 1 else 'are'} shortest now and {then} {'was' if then == 1 else 'were'} shorter "
            f"in an earlier run; the Eq. (5) verdict "
            f"differs between the runs in {len(flips)}, and in {len(doubtful)} the verdict shown is not that of the "
            f"shortest optimum known ([other_optima.csv]({link_prefix}{name}/other_optima.csv), "
            f"`scripts/compare_runs.py`): there the map shows a local optimum, and the verdict is uncertain")


def _agreement(comparison: str) -> str:
    """What ``bench_maps.py --compare`` found, in a few words ("" if it did not compare)."""
    found = re.search(r"(\d+) in one table only, (\d+) of another status; largest \|dt_f\| (\S+) d, "
                      r"\|d ratio\| (\S+), (\d+) with other coast arcs", comparison)
    if not found:
        return ""
    only, status, d_tf, d_ratio, arcs = found.groups()
    if (only, status, d_tf, d_ratio, arcs) == ("0", "0", "0", "0", "0"):
        return (", the same status, t_f, thrust ratio and coast arcs in every case as the table then committed, "
                "bit for bit")
    return (f"; against the table it replaced: {status} of another status, largest |dt_f| {d_tf} d, "
            f"{arcs} with other coast arcs")


def _beyond_critical(record: dict) -> bool:
    """Whether a circle-to-circle case's sqrt(mu r_f) lies above h* of Eq. (13) at +alpha_max."""
    import math

    from esail_ocp.constants import AU, MM_PER_S2, MU_SUN
    from esail_ocp.dynamics.analytic import critical_angular_momentum

    alpha = math.radians(record["alpha_max_deg"])
    h_star = critical_angular_momentum(record["a_c_mm_s2"] * MM_PER_S2, alpha, alpha_max=alpha)
    return math.sqrt(MU_SUN * record["target_radius_au"] * AU) > h_star


def _where_text(rows: list[dict], y_column: str, unit: str) -> str:
    """Where Eq. (5) holds at every verified sample, from the rows of the maps (``eq5_rows``)."""
    if y_column == "alpha_max_deg":
        parts = []
        for problem in sorted({r["problem"] for r in rows}):
            mine = sorted((r for r in rows if r["problem"] == problem), key=lambda r: r["y"])
            clean = [r["y"] for r in mine if r["holds_below_mm_s2"] is None]
            upto = next((r["y"] for r in mine if r["holds_below_mm_s2"] is not None), None)
            first = clean[-1] if upto is None else max((v for v in clean if v < upto), default=None)
            if first is not None:
                parts.append(f"{problem}: every alpha_max up to {first:g} deg"
                             + ("" if upto is None else f" (it first fails at {upto:g} deg)"))
        return (" It holds at every verified a_c for " + "; ".join(parts) + ".") if parts else ""
    failing = [r for r in rows if r["holds_below_mm_s2"] is not None]
    everywhere = [r for r in rows if r["holds_below_mm_s2"] is None]
    if not failing:
        return " It holds at every verified sample."
    low = min(failing, key=lambda r: r["holds_below_mm_s2"])
    return (f" Along every row it holds at each verified a_c below {low['holds_below_mm_s2']:.3g} mm/s^2 (the "
            f"lowest first failure, at r_f = {low['y']:g} {unit}); {len(everywhere)} of the {len(rows)} rows hold it "
            "at every verified sample.")


def _critical_text(records: list[dict]) -> str:
    """A sentence on the raising cases whose target lies beyond h* of Eq. (13), from their records."""
    beyond = [r for r in records if r["target_radius_au"] > r["initial_radius_au"] and r["status"] != "error"
              and _beyond_critical(r)]
    if not beyond:
        return ""
    ok = [r for r in beyond if r["status"] == "ok"]
    holds = sum(bool(eq5_holds(r, EQ5_TOLERANCE)) for r in ok)
    arcs = max((r["coast_arcs"] for r in ok), default=0)
    verified = (f"{len(ok)} of them verify (Eq. (5) holds in {holds}, with up to {arcs} coast arcs)" if ok
                else "none of them verifies")
    many = " the optimum breaks the thrust into many arcs:" if arcs >= CHATTER_COASTS else ":"
    return (f" Beyond the critical angular momentum of Eq. (13) (sqrt(mu r_f) > h*, where the constant-pitch "
            f"spiral at alpha_max escapes before it reaches r_f: {len(beyond)} cases, far targets at large a_c)"
            f"{many} {verified}, {len(beyond) - len(ok)} are unverified.")


def _near_whole(triple: tuple) -> bool:
    """Whether a revolution count of the triple (a, b, c, change) lies within 0.15 of a whole number."""
    return any(abs(r["revolutions"] - round(r["revolutions"])) < 0.15 for r in triple[:3])


def _display_table(rows: list[dict], y_column: str) -> list[list[str]]:
    """The rows of ``eq5_rows.csv`` rounded for reading, header first: the docs' CSV and the README's table."""
    head = "r_f [AU]" if y_column == "target_radius_au" else "alpha_max [deg]"
    table = [["target", head, "verified", "Eq. (5) holds", "holds below a_c [mm/s^2]",
              "sampled a_c where it fails [mm/s^2]", "largest ratio at a_c [mm/s^2]", "unverified", "not solved"]]
    for r in rows:
        below = "every sample" if r["holds_below_mm_s2"] is None else f"{r['holds_below_mm_s2']:.4g}"
        ratio = "" if r["largest_ratio"] is None else f"{r['largest_ratio']:.4f} at {r['largest_ratio_at_mm_s2']:.4g}"
        table.append([r["problem"], f"{r['y']:g}", str(r["ok"]), str(r["eq5_holds"]), below,
                      r["fails_at_mm_s2"] or "nowhere", ratio, str(r["unverified"]), str(r["failed"])])
    return table


def _write_csv(path: Path, table: list[list[str]]) -> None:
    import csv
    import io

    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(table)
    path.write_text(out.getvalue())


def map_findings(link_prefix: str, tables: bool) -> str:
    """The Markdown block on the two 2-D maps: sampling, outcome, repairs, where Eq. (5) holds (per row if
    ``tables``)."""

    from esail_ocp.analysis.bands import continuity_jumps
    from esail_ocp.analysis.maps import eq5_rows, map_grids

    out = [MAP_BEGIN]
    total = 0
    paragraphs, row_tables = [], []
    for name in MAPS:
        folder = REPO / "results" / "studies" / name
        if not (folder / "summary.csv").exists():
            continue
        records = read_summary(folder)
        total += len(records)
        y_column = "target_radius_au" if name.endswith("radius") else "alpha_max_deg"
        grids = map_grids(records, y_column)
        rows = eq5_rows(grids)
        ok = [r for r in records if r["status"] == "ok"]
        unverified = [r for r in records if r["status"] == "unverified"]
        chattering = [r for r in unverified if (r["coast_arcs"] or 0) >= CHATTER_COASTS]
        failed = [r for r in records if r["status"] not in ("ok", "unverified")]
        budget = [r for r in failed if "MAX_" in (r["reason"] or "")]
        repaired, rescued = _repairs(records)
        gain = max((r["t_f_before_repair_days"] - r["t_f_days"] for r in repaired), default=0.0)
        left = len(monotonicity_violations(records)) + len(monotonicity_violations(records, axis="alpha_max"))
        jumps = continuity_jumps(records)
        holds = sum(r["eq5_holds"] for r in rows)
        values = sorted({r["a_c_mm_s2"] for r in records})
        spacing = (values[-1] / values[0]) ** (1.0 / (len(values) - 1)) - 1.0
        ys = sorted({r[y_column] for r in records})
        what = ("target radius" if y_column == "target_radius_au" else "alpha_max")
        unit = "AU" if y_column == "target_radius_au" else "deg"
        problems = sorted({r["problem"] for r in records})
        paragraphs.append(
            f"**`{name}`** ({', '.join(problems)}): {len(values)} a_c from {values[0]:g} to {values[-1]:g} mm/s^2 "
            f"({100 * spacing:.1f} % apart) against {len(ys)} values of {what} from {ys[0]:g} to {ys[-1]:g} {unit}, "
            f"{len(records)} cases: {len(ok)} verified, {len(unverified)} unverified"
            + (f" ({len(chattering)} of them with {CHATTER_COASTS} to {max(r['coast_arcs'] for r in chattering)} "
               f"coast arcs, all at {what} from {min(r[y_column] for r in chattering):g} to "
               f"{max(r[y_column] for r in chattering):g} {unit} and a_c >= "
               f"{min(r['a_c_mm_s2'] for r in chattering):.3g} mm/s^2: the single-phase solution's throttle chatters "
               "from mesh interval to mesh interval and neither its re-solve as singular arcs nor the bang-coast one "
               "verified, so t_f there is approximate, not a verified optimum)" if chattering and len(unverified) > 5
               else "")
            + (" (" + "; ".join(f"{r['problem']} at a_c = {r['a_c_mm_s2']:g} mm/s^2, {what} = {r[y_column]:g} {unit}: "
                                 f"{r['coast_arcs']} coast and {r.get('singular_arcs') or 0} singular arcs, "
                                 + (r["reason"] or "").split(";")[0].replace(" (CVODES Adams, 1e-12", " (1e-12")
                                 for r in unverified) + ")"
               if 0 < len(unverified) <= 5 else "")
            + f", {len(failed)} not solved"
            + (f" ({len(budget)} refused by the budget before any solve: an Eq. (5) thrust time beyond "
               "MAX_FLIGHT_TIME or more than MAX_REVOLUTIONS)" if budget else "")
            + f". Eq. (5) holds (|ratio - 1| <= {EQ5_TOLERANCE:g}) in {holds} of the {len(ok)} verified cases "
            f"({100 * holds / max(len(ok), 1):.0f} %)." + _singular(records, what, y_column, unit)
            + _where_text(rows, y_column, unit) + _critical_text(records)
            + f" Monotonicity (t_f cannot grow with a_c{' or alpha_max' if y_column == 'alpha_max_deg' else ''}): "
            + (f"{len(repaired)} cases whose t_f grew against a neighbour were re-solved from it and improved, by up "
               f"to {gain:.2f} d" if repaired else "no verified case's t_f grew against its neighbour (beyond 1e-6 "
                                                   "relative), so none needed a re-solve")
            + f"; {left} violations are left"
            + (f"; {len(rescued)} cases that failed or did not verify from their continuation start were solved and "
               "verified from a verified neighbour along a_c" if rescued else "")
            + ". Continuity: "
            + (f"{len(jumps)} triples of neighbours with one structure (coast arcs, whole revolutions, Eq. (5) "
               "verdict) have log-log slopes of t_f that differ by more than 50 % ("
               + "; ".join(f"{b['problem']} at a_c = {b['a_c_mm_s2']:.4g} mm/s^2, {what} = {b[y_column]:g} {unit}: "
                           f"{change:.2f}, revolutions {a['revolutions']:.2f} to {c['revolutions']:.2f}"
                           for a, b, c, change in jumps[:4]) + ")"
               + ("; in each the revolutions come within 0.15 of a whole number, where the arrival moves into the "
                  "next revolution" if all(_near_whole(j) for j in jumps) else "")
               if jumps else "t_f is smooth (log-log secant slopes within 50 %) wherever the structure "
                             "(coast arcs, whole revolutions, Eq. (5) verdict) does not change")
            + _other_optima(name, link_prefix) + _relaxation(name)
            + f". Wall time: {_wall_times(name)}. Figures: [design chart]({link_prefix}{name}/map_flight_time.png), "
            f"[thrust ratio]({link_prefix}{name}/map_thrust_ratio.png), "
            f"[coast fraction]({link_prefix}{name}/map_coast_fraction.png), "
            f"[revolutions]({link_prefix}{name}/map_revolutions.png); data: [map.csv]({link_prefix}{name}/map.csv), "
            f"[eq5_rows.csv]({link_prefix}{name}/eq5_rows.csv).")
        table = _display_table(rows, y_column)
        _write_csv(folder / "eq5_rows_display.csv", table)
        if tables:
            lines = ["| " + " | ".join(table[0]) + " |", "|---|---:|---:|---:|---:|---|---|---:|---:|"]
            row_tables.append("\n".join(lines + ["| " + " | ".join(r) + " |" for r in table[1:]]))
    out.insert(1, f"*Written by `python scripts/write_findings.py` from `results/studies/eq5-map-radius` and "
                  f"`eq5-map-alpha` ({total} cases).*")
    out += ["", *sum(([p, ""] for p in paragraphs), []), *sum(([t, ""] for t in row_tables), []), MAP_END]
    return "\n".join(out)


def studies_table() -> str:
    """The table of the committed study folders: cases, outcome, solve time, solver version."""
    lines = [TABLE_BEGIN, "| study | cases | ok | not ok | sum of case solve times | package | solver source |",
             "|---|---:|---:|---:|---:|---|---|"]
    for folder in sorted(p.parent for p in (REPO / "results" / "studies").glob("*/summary.csv")):
        rows = read_summary(folder)
        ok = sum(r["status"] == "ok" for r in rows)
        wall = sum(r["wall_time_s"] or 0.0 for r in rows)
        versions = sorted({str(r.get("package_version")) for r in rows})
        hashes = sorted({str(r.get("solver_source_hash"))[:10] for r in rows})
        lines.append(f"| `{folder.name}` | {len(rows)} | {ok} | {len(rows) - ok} | {wall:.1f} s | "
                     f"{', '.join(versions)} | {', '.join(hashes)} |")
    return "\n".join(lines + [TABLE_END])


TABLE_BEGIN, TABLE_END = "<!-- studies-table:begin -->", "<!-- studies-table:end -->"


def _pct(value: float | None) -> str:
    return "" if value is None else f"{100 * value:.1f}%"


def _signed_pct(value: float | None) -> str:
    return "" if value is None else f"{100 * value:+.1f}%"


def _num(value: float | None, digits: int) -> str:
    return "" if value is None else f"{value:.{digits}f}"


STUDY_TABLES = {
    "ac-sweep": (
        ("target", "a_c [mm/s²]", "t_f [d]", "thrust [d]", "thrust / Eq. 5", "coast", "coast arcs", "revs",
         "const. pitch, Eqs. 5-6 [d]", "const. pitch, propagated [d]", "error", "Ipopt it"),
        lambda r: (r["problem"].replace("earth-", ""), f"{r['a_c_mm_s2']:g}", _num(r["t_f_days"], 1),
                   _num(r["thrust_time_days"], 1), _num(r["thrust_ratio_eq5"], 4), _pct(r["coast_fraction"]),
                   r["coast_arcs"], _num(r["revolutions"], 2), _num(r["t_constant_pitch_analytic_days"], 1),
                   _num(r["t_constant_pitch_numerical_days"], 1), _signed_pct(r["constant_pitch_relative_error"]),
                   r["iterations"])),
    "alpha-max": (
        ("target", "alpha_max [deg]", "t_f [d]", "thrust [d]", "thrust / Eq. 5", "coast", "coast arcs",
         "const. pitch error", "Ipopt it"),
        lambda r: (r["problem"].replace("earth-", ""), f"{r['alpha_max_deg']:g}", _num(r["t_f_days"], 1),
                   _num(r["thrust_time_days"], 1), _num(r["thrust_ratio_eq5"], 4), _pct(r["coast_fraction"]),
                   r["coast_arcs"], _signed_pct(r["constant_pitch_relative_error"]), r["iterations"])),
    "phased-mars": (
        ("Mars phase [deg]", "kept", "t_f [d]", "other solve t_f [d]", "thrust [d]", "thrust / Eq. 5", "coast arcs",
         "revs", "Ipopt it (both)"),
        lambda r: (f"{r['target_phase_deg']:g}", r["start"], _num(r["t_f_days"], 1), _num(r["t_f_other_days"], 1),
                   _num(r["thrust_time_days"], 1), _num(r["thrust_ratio_eq5"], 4), r["coast_arcs"],
                   _num(r["revolutions"], 2), r["iterations"])),
}
"""The per-case tables of results/studies/README.md: header and row of each study's summary.csv."""


def study_table(name: str) -> str:
    """The Markdown table of one study, in its table order, between its markers."""
    header, row = STUDY_TABLES[name]
    lines = [f"<!-- table:{name}:begin -->", "| " + " | ".join(header) + " |",
             "|" + "---:|" * len(header)]
    for r in read_summary(REPO / "results" / "studies" / name):
        lines.append("| " + " | ".join(str(v) for v in row(r)) + " |")
    return "\n".join(lines + [f"<!-- table:{name}:end -->"])


SOLVE_BEGIN, SOLVE_END = "<!-- solve-table:begin -->", "<!-- solve-table:end -->"


def solve_table() -> str:
    """The README's table of the two reference rendezvous, from ``results/solve`` (``esail-ocp solve NAME``)."""
    from esail_ocp.mintime import MinTimeResult

    lines = [SOLVE_BEGIN,
             "| case (a_c = 0.1 mm/s^2, alpha_max = 30 deg) | t_f | thrust time | Eq. (5) | pitch on thrust arcs "
             "| final miss in r | Ipopt iterations | wall |", "|---|---|---|---|---|---|---|---|"]
    for name, label in (("earth-mars", "Earth-Mars (paper: 1782 d, 1617 d thrusting)"), ("earth-venus", "Earth-Venus")):
        r = MinTimeResult.load(REPO / "results" / "solve" / f"{name}.json")
        pitches = [a.pitch_angle for a in r.arcs if a.kind == "thrust"]
        mean = sum(pitches) / len(pitches)
        lines.append(f"| {label} | {r.flight_time / 86400:.2f} d | {r.thrust_time / 86400:.2f} d | "
                     f"{r.thrust_time_eq5 / 86400:.2f} d | {mean * 180 / 3.141592653589793:+.4f} deg "
                     f"({len(pitches)} arcs, {r.coast_arcs} coasts) | {r.verification.miss_radius:.0f} m | "
                     f"{r.iterations} | {r.wall_time:.1f} s |")
    return "\n".join(lines + [SOLVE_END])


def _replace(path: Path, block: str, begin: str = BEGIN, end: str = END) -> None:
    text = path.read_text()
    if begin not in text:
        raise SystemExit(f"{path}: no {begin} marker; add one where the block belongs")
    text = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: block, text, flags=re.S)
    path.write_text(text)


def main() -> int:
    _replace(REPO / "README.md", findings("results/studies/eq5-bands/"))
    _replace(REPO / "README.md", solve_table(), SOLVE_BEGIN, SOLVE_END)
    _replace(REPO / "results" / "studies" / "README.md", findings("eq5-bands/"))
    _replace(REPO / "results" / "studies" / "README.md", studies_table(), TABLE_BEGIN, TABLE_END)
    _replace(REPO / "README.md", map_findings("results/studies/", tables=False), MAP_BEGIN, MAP_END)
    _replace(REPO / "results" / "studies" / "README.md", map_findings("", tables=True), MAP_BEGIN, MAP_END)
    for name in STUDY_TABLES:
        _replace(REPO / "results" / "studies" / "README.md", study_table(name), f"<!-- table:{name}:begin -->",
                 f"<!-- table:{name}:end -->")
    print(findings("results/studies/eq5-bands/"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
