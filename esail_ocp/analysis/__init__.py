"""What a study's records say: the Eq. (5) bands, the maps and the figures, written after a run."""

from esail_ocp.analysis.bands import eq5_bands, write_band_table
from esail_ocp.analysis.report import write_study_figures, write_study_outputs

__all__ = ["eq5_bands", "write_band_table", "write_study_figures", "write_study_outputs"]
