"""esail_ocp: trajectory design for a low-performance electric solar wind sail.

Implements and extends Quarta & Mengali, "Trajectory Approximation for
Low-Performance Electric Sail with Constant Thrust Angle": the CasADi model of
Eqs. (2)-(4), the analytic constant-pitch approximation of Eqs. (5)-(13), a
high-accuracy propagator, and an Ipopt minimum-time rendezvous solver.
"""

__version__ = "0.1.0"
