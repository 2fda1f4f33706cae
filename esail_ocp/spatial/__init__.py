"""Three-dimensional orbit-to-orbit minimum-time transfers of an E-sail (elliptic, inclined orbits).

:class:`OrbitTransfer` says what is solved, :func:`solve_orbit_transfer` solves it, and
:class:`OrbitTransferResult` holds the answer.
"""

from esail_ocp.spatial.problem import OrbitTransfer
from esail_ocp.spatial.result import OrbitTransferResult
from esail_ocp.spatial.solver import DEFAULT_SPATIAL_NUMERICS, solve_orbit_transfer

__all__ = ["OrbitTransfer", "OrbitTransferResult", "solve_orbit_transfer", "DEFAULT_SPATIAL_NUMERICS"]
