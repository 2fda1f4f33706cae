"""Shared fixtures: the reference solves, made once per test session."""

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402

try:
    import esail_ocp.problems  # noqa: E402, F401
except ModuleNotFoundError as exc:  # a checkout run without the editable install that maps problems/
    raise ImportError('the tests need the editable install: pip install -e ".[test,dask]"') from exc
from esail_ocp.mintime import MinTimeResult, solve_min_time  # noqa: E402
from esail_ocp.problems import EARTH_MARS, EARTH_VENUS  # noqa: E402


@pytest.fixture(scope="session")
def earth_mars() -> MinTimeResult:
    """The paper's Earth-Mars rendezvous on the default numerics."""
    return solve_min_time(EARTH_MARS)


@pytest.fixture(scope="session")
def earth_venus() -> MinTimeResult:
    """The Earth-Venus rendezvous at the paper's a_c on the default numerics."""
    return solve_min_time(EARTH_VENUS)
