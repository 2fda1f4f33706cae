"""Generic Legendre-Gauss-Radau collocation: meshes, error estimates, a multi-phase NLP.

No E-sail code lives here; :mod:`esail_ocp.mintime` builds its phases on top.
"""
