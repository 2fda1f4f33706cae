"""The adaptive part of a study run: bisection rounds, cross-solves at structure changes, monotonicity repair.

:class:`AdaptiveRounds` is mixed into the run of :func:`esail_ocp.studies.run.run_study`
(which owns the cases, chains, records, store and executor); it adds the cases that
:attr:`Study.refine <esail_ocp.studies.definition.Study.refine>` asks for and re-solves
cases from their neighbours where that finds a faster optimum.  Every plan is made
from the records in axis order and every future is read in submission order, so the
outcome does not depend on the executor.
"""

from __future__ import annotations

from typing import Any

from esail_ocp.studies.definition import Case
from esail_ocp.studies.executors import resolve_executor
from esail_ocp.studies.tasks import _run_case

__all__ = ["AdaptiveRounds"]


class AdaptiveRounds:
    """Methods of a study run for :class:`~esail_ocp.studies.refine.Refinement` (a mixin)."""

    cases: list
    chains: list
    position: list
    warm: list
    records: dict
    store: Any
    study: Any
    solver: Any
    provenance: Any
    attempted: set
    adopted_stale: int = 0
    """Stale records among the refined cases taken back on resume (added to ``StudyResult.stale``)."""
    neighbour_solves: int = 0
    """Re-solves from a neighbour made by this run (counted in ``StudyResult.solved_now``)."""
    """``"source>target"`` pairs already re-solved from a neighbour (kept in the store across restarts)."""

    def refine(self, executor: Any, workers: int | None, known: dict[str, dict[str, Any]], retry_failed: bool,
               resume_stale: bool) -> int:
        """Rounds of :attr:`Study.refine`: bisect disagreeing neighbours until none is wider than its width.

        Each planned case is a chain of its own, warm-started from the stored
        solution of its left neighbour; the plan depends on the records only,
        so the cases and numbers do not depend on the executor.
        """
        from esail_ocp.studies.definition import _case_key
        from esail_ocp.studies.refine import plan_round

        refinement = self.study.refine
        by_id = {c.case_id: c for c in self.cases}
        solved = 0
        for round_ in range(1, refinement.max_rounds + 1):
            added = 0
            for neighbour, value in plan_round(self.ordered(), refinement):
                left = by_id[neighbour["case_id"]]
                problem = left.problem.with_overrides(**{refinement.axis: value})
                case_id = _case_key(problem, self.study.options)
                if case_id in by_id:
                    continue
                case = Case(index=max(c.index for c in self.cases) + 1, case_id=case_id, problem=problem,
                            chain=len(self.chains), chain_position=1, refinement_round=round_)
                self.cases.append(case)
                self.chains.append((case,))
                self.position.append(0)
                self.warm.append((left.case_id, self.store.load_solution(left.case_id)))
                by_id[case_id] = case
                self._reuse(case, known, retry_failed, resume_stale)
                added += 1
            if not added:
                break
            solved += self.solve_pending(executor, workers)
        return solved

    def adopt_refined(self, known: dict[str, dict[str, Any]], retry_failed: bool, resume_stale: bool) -> None:
        """Take back, as cases, the refined cases a previous run of this study stored, in their old places.

        The plan of a resumed run starts from records that earlier cross-solves
        may have changed, so it need not reach every case the first run added;
        without this those records would drop out of the table.
        """
        from esail_ocp.studies.definition import _case_key
        from esail_ocp.studies.refine import AXIS_COLUMNS

        column, unit = AXIS_COLUMNS[self.study.refine.axis]
        bases = {b.name: b for b in self.study.base_problems}
        have = {c.case_id for c in self.cases}
        for record in sorted(known.values(), key=lambda r: r.get("index") or 0):
            base = bases.get(record.get("problem"))
            if (record.get("study") != self.study.name or not record.get("refinement_round") or base is None
                    or record["case_id"] in have or record.get(column) is None):
                continue
            problem = base.with_overrides(**{self.study.refine.axis: float(f"{record[column] * unit:.9g}")})
            if _case_key(problem, self.study.options) != record["case_id"]:
                continue  # not this study's numerics: another definition wrote it
            case = Case(index=int(record["index"]), case_id=record["case_id"], problem=problem,
                        chain=len(self.chains), chain_position=1, refinement_round=int(record["refinement_round"]))
            if any(c.index == case.index for c in self.cases):
                case = Case(index=max(c.index for c in self.cases) + 1, case_id=case.case_id, problem=problem,
                            chain=case.chain, chain_position=1, refinement_round=case.refinement_round)
            self.cases.append(case)
            self.chains.append((case,))
            self.position.append(0)
            self.warm.append(("", None))
            have.add(case.case_id)
            self.adopted_stale += self._reuse(case, known, retry_failed, resume_stale)
        self.cases.sort(key=lambda c: c.index)
        self.store.write_summary(self.ordered())

    def improve(self, executor: Any, workers: int | None, pairs: list[tuple[dict, dict]]) -> int:
        """Re-solve each ``target`` of ``(source, target)`` from ``source``'s solution; returns how many improved.

        A re-solve is kept only if it is verified and faster (its record then
        says ``t_f_before_repair_days``).  Futures are read in submission
        order, so the outcome does not depend on the executor.
        """
        by_id = {c.case_id: c for c in self.cases}
        key = lambda s, t: f"{s['case_id']}>{t['case_id']}"  # noqa: E731
        # a pair tried before (by this run or one that was stopped) is not solved again
        pairs = [(s, t) for s, t in pairs if s.get("status") == "ok" and key(s, t) not in self.attempted]
        if not pairs:
            return 0
        self.neighbour_solves += len(pairs)
        pool, close = resolve_executor(executor, workers, len(pairs))
        improved = 0
        try:
            futures = [(pool.submit(_run_case, self.solver, self.study.name, by_id[target["case_id"]],
                                    self.store.load_solution(source["case_id"]), source["case_id"],
                                    self.provenance), source["case_id"], target["case_id"]) for source, target in pairs]
            for future, source_id, case_id in futures:
                record, solution = future.result()
                old = self.records[case_id]
                better = old.get("status") != "ok" or record["t_f_days"] < old["t_f_days"] * (1.0 - 1e-9)
                if record["status"] == "ok" and better:
                    record["t_f_before_repair_days"] = old.get("t_f_before_repair_days") or old.get("t_f_days")
                    record["status_before_repair"] = old.get("status_before_repair") or old.get("status")
                    record["refinement_round"] = old.get("refinement_round", 0)
                    self.store.write_record(record, solution)
                    self.records[case_id] = record
                    improved += 1
                self.attempted.add(f"{source_id}>{case_id}")
        finally:
            close()
            self.store.write_summary(self.ordered())
            self.store.write_attempts(self.attempted)
        return improved

    def cross_solve(self, executor: Any, workers: int | None) -> int:
        """At every change of structure, solve each side from the other; returns how many improved.

        Continuation follows one branch of local optima; where two branches
        meet (a change of the indicators between neighbours), the lower t_f
        is the optimum, and it may belong to the other side's branch.
        """
        from esail_ocp.studies.refine import structure_changes

        pairs = structure_changes(self.ordered(), self.study.refine)
        return self.improve(executor, workers, [p for a, b in pairs for p in ((a, b), (b, a))])

    def repair_monotone(self, executor: Any, workers: int | None, passes: int = 3) -> int:
        """Re-solve each case whose t_f grows with a_c or alpha_max from its better neighbour; count the improved.

        A sail can throttle down to fly a weaker sail's trajectory, and a wider
        pitch bound admits every pitch history of a narrower one, so the
        minimum t_f grows with neither: a case that does stopped in a worse
        local optimum.  Each swept axis of :data:`~esail_ocp.studies.bands.MONOTONE_AXES`
        is checked; passes repeat while they improve something.
        """
        from esail_ocp.studies.bands import MONOTONE_AXES, monotonicity_violations

        axes = [a for a in MONOTONE_AXES if len(self.study.axes.get(a) or ()) > 1 or a == self.study.refine.axis]
        repaired = 0
        for _ in range(passes):
            improved = 0
            for axis in axes:
                improved += self.improve(executor, workers, monotonicity_violations(self.ordered(), axis=axis))
            repaired += improved
            if not improved:
                break
        return repaired

    def repair_failed(self, executor: Any, workers: int | None) -> int:
        """Re-solve each failed or unverified case from its nearest verified neighbours; returns how many now verify.

        Continuation hands a case the solution of one neighbour; where that start
        leads Ipopt astray, the neighbour on the other side (or a farther one
        past a run of failures) may not.  Cases the budget refused before any
        solve (their reason names a ``MAX_`` limit) are left as they are.
        """
        from esail_ocp.studies.refine import lines

        pairs = []
        for line in lines(self.ordered(), self.study.refine).values():
            ok = [k for k, r in enumerate(line) if r.get("status") == "ok"]
            for k, r in enumerate(line):
                if r.get("status") == "ok" or "MAX_" in str(r.get("reason") or ""):
                    continue
                left = [j for j in ok if j < k]
                right = [j for j in ok if j > k]
                pairs += [(line[j], r) for j in (left[-1:] + right[:1])]
        return self.improve(executor, workers, pairs)

