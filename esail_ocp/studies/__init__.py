"""Parameter studies: definitions, the resumable parallel runner, executors, the store (figures and findings:
:mod:`esail_ocp.analysis`)."""

from esail_ocp.studies.definition import Case, Study
from esail_ocp.studies.records import RECORD_COLUMNS, read_summary
from esail_ocp.studies.run import StudyExecutionError, run_study
from esail_ocp.studies.store import ResultStore

__all__ = ["Case", "RECORD_COLUMNS", "ResultStore", "Study", "StudyExecutionError", "read_summary", "run_study"]
