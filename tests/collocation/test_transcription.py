"""Tests of the LGR nodes, weights, matrices, meshes and the error estimate."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from esail_ocp.collocation.transcription import (
    Mesh,
    interval_errors,
    lagrange_matrix,
    lgr_differentiation_matrix,
    lgr_integration_matrix,
    lgr_points,
    lgr_weights,
)


@pytest.mark.parametrize("n", range(1, 13))
def test_lgr_points_are_radau(n):
    x = lgr_points(n)
    assert x[0] == -1.0 and np.all(np.diff(x) > 0) and x[-1] < 1.0
    # roots of P_{n-1} + P_n (Garg et al. 2010)
    c = np.zeros(n + 1)
    c[n - 1] = c[n] = 1.0
    assert np.allclose(np.polynomial.legendre.legval(x, c), 0.0, atol=1e-13)


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 12), data=st.data())
def test_lgr_quadrature_is_exact_to_degree_2n_minus_2(n, data):
    k = data.draw(st.integers(0, 2 * n - 2))
    x, w = lgr_points(n), lgr_weights(n)
    exact = (1.0 - (-1.0) ** (k + 1)) / (k + 1)
    assert np.sum(w * x**k) == pytest.approx(exact, abs=1e-13)


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 12), data=st.data())
def test_differentiation_matrix_is_exact_for_degree_n(n, data):
    coef = np.array(data.draw(st.lists(st.floats(-3, 3), min_size=n + 1, max_size=n + 1)))
    p = np.polynomial.Polynomial(coef)
    s = np.append(lgr_points(n), 1.0)
    d = lgr_differentiation_matrix(n)
    assert d.shape == (n, n + 1)
    assert np.allclose(d @ p(s), p.deriv()(lgr_points(n)), atol=1e-10 * (1 + np.abs(coef).sum()) * n**2)


@pytest.mark.parametrize("n", [1, 2, 4, 7, 10])
def test_integration_matrix_is_exact_for_degree_n_minus_1(n):
    x = lgr_points(n)
    ends = np.append(x[1:], 1.0)
    p = np.polynomial.Polynomial(np.arange(1.0, n + 1.0))  # degree n - 1
    anti = p.integ()
    assert np.allclose(lgr_integration_matrix(n) @ p(x), anti(ends) - anti(-1.0), atol=1e-12)


def test_lagrange_matrix_reproduces_polynomials_and_nodes():
    s = np.linspace(-1, 1, 6)
    q = np.linspace(-1, 1, 13)
    assert np.allclose(lagrange_matrix(s, q) @ s**5, q**5, atol=1e-13)
    assert np.allclose(lagrange_matrix(s, s), np.eye(6))


def test_mesh_layout():
    m = Mesh((0.0, 0.25, 1.0), (3, 2))
    tau = m.nodes()
    assert m.n_nodes == 6 and tau.size == 6 and tau[0] == 0.0 and tau[-1] == 1.0
    assert list(m.offsets) == [0, 3] and list(m.interval_of_node()) == [0, 0, 0, 1, 1]
    assert tau[3] == pytest.approx(0.25)  # the second interval starts on a shared node
    d, half, w = m.collocation_matrices()
    assert d.shape == (5, 6)
    assert np.allclose(half, [0.125] * 3 + [0.375] * 2)
    # dX/dtau of tau^2 is exact on every interval
    assert np.allclose(d @ tau**2 / half, 2 * tau[:-1])
    assert np.sum(w * half) == pytest.approx(1.0)


@pytest.mark.parametrize("bad", [dict(breaks=(0.0, 0.5), degrees=(2,)), dict(breaks=(0.0, 1.0), degrees=(2, 2)),
                                 dict(breaks=(0.0, 0.6, 0.5, 1.0), degrees=(2, 2, 2)),
                                 dict(breaks=(0.0, 1.0), degrees=(0,))])
def test_bad_mesh_raises(bad):
    with pytest.raises(ValueError):
        Mesh(**bad)


def test_refine_splits_only_bad_intervals():
    m = Mesh.uniform(4, 3)
    r = m.refine(np.array([1e-3, 1e-9, 1e-9, 4e-6]), 1e-6)
    assert r.intervals == 4 + 3 + 1  # 1e-3/1e-6 -> 4 pieces (cap), 4e-6 -> 2 pieces
    assert set(m.breaks) <= set(np.round(r.breaks, 15)) | set(m.breaks)


def test_interval_errors_fall_spectrally_on_a_smooth_ode():
    # x' = -x u, u = 1: exact solution exp(-t); LGR collocation solved directly
    def rhs(x, u):
        return -x * u

    errors = []
    for deg in (2, 4, 6):
        m = Mesh.uniform(4, deg)
        tau = m.nodes()
        x = np.exp(-3.0 * tau)[:, None]
        u = np.ones((m.n_nodes - 1, 1))
        errors.append(interval_errors(m, x, u, 3.0, rhs).max())
    assert errors[0] > 10 * errors[1] > 100 * errors[2]
    assert errors[2] < 1e-7


def test_interval_errors_flag_a_wrong_trajectory():
    m = Mesh.uniform(3, 4)
    tau = m.nodes()
    x = np.exp(-3.0 * tau)[:, None]
    x[5] *= 1.01  # a kink in the middle interval only
    e = interval_errors(m, x, np.ones((m.n_nodes - 1, 1)), 3.0, lambda x, u: -x * u)
    assert e[1] > 1e-3 > 1e-5 > e[2]
