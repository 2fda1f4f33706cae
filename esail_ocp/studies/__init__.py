"""Parameter studies: definitions, the resumable parallel runner, executors, the store, figures."""

from esail_ocp.studies.definition import Case, Study
from esail_ocp.studies.run import StudyExecutionError, run_study
from esail_ocp.studies.store import ResultStore, read_summary

__all__ = ["Case", "ResultStore", "Study", "StudyExecutionError", "read_summary", "run_study"]
