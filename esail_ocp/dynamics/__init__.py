"""The E-sail's heliocentric planar motion: the CasADi model of Eqs. (2)-(4), the analytic
constant-pitch approximation of Eqs. (5)-(13), and the high-accuracy propagator.

Everything public here takes and returns SI units.
"""
