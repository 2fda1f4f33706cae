"""Every number of Quarta & Mengali reproduced, with the paper cited on the line."""

import numpy as np
import pytest

from esail_ocp.cli.reproduce import add_arguments, main
from esail_ocp.constants import AU, DAY, MM_PER_S2
from esail_ocp.dynamics import analytic as an
from esail_ocp.paper.cases import (
    max_radial_error,
    paper_numbers,
    radial_error_grid,
    spiral_comparison,
)

AC = 0.1 * MM_PER_S2


@pytest.fixture(scope="module")
def numbers():
    return {row.key: row for row in paper_numbers()}


def test_paper_numbers(numbers):
    assert numbers["t_star"].ours == pytest.approx(59.2, abs=0.05)  # paper: t* >= 59.2 years
    assert numbers["mars_flyby_numerical"].ours == pytest.approx(1603, abs=1)  # paper: Mars flyby, 1603 days
    assert numbers["mars_flyby_analytic"].ours == pytest.approx(1521, abs=1)  # paper: Eqs. (5)-(6), 1521 days
    assert numbers["venus_flyby_numerical"].ours == pytest.approx(1061, abs=1)  # paper: Venus flyby, 1061 days
    assert numbers["venus_flyby_analytic"].ours == pytest.approx(1063, abs=1)  # paper: Eqs. (5)-(6), 1063 days
    assert numbers["earth_mars_thrust_time_eq5"].ours == pytest.approx(1617, abs=1)  # paper: Eq. (5), 1617 days
    assert numbers["mars_flyby_difference"].ours == pytest.approx(5, abs=0.5)  # paper: "5% only"
    assert all(row.agrees for row in numbers.values())


@pytest.fixture(scope="module")
def case():
    return spiral_comparison(samples=1200)


def test_fig1_analytic_energy_and_polar_angle_follow_the_numerical_ones(case):
    # Paper, Fig. 1: "the analytical approximations of E and of theta closely follow their numerical counterparts"
    num, ana = case.numerical, case.analytic
    e_num = 0.5 * (num.r_dot**2 + (num.h / num.r) ** 2) - an.MU_SUN / num.r
    assert np.max(np.abs(ana.energy - e_num) / np.abs(e_num)) < 0.02
    assert np.max(np.abs(ana.theta - num.theta)) < 0.1  # rad, over 32 rad of travel
    # while r oscillates about the secular Eq. (6) value
    rel = (num.r - ana.r) / ana.r
    assert np.max(np.abs(rel)) < 0.03 and rel.min() < 0 < rel.max()


def test_fig2_analytic_velocities_fit_the_mean_not_the_initial_value(case):
    num, ana = case.numerical, case.analytic
    v0 = np.sqrt(an.MU_SUN / AU)
    assert num.r_dot[0] == 0 and ana.r_dot[0] / v0 > 1e-3  # paper: analytic does not satisfy the initial conditions
    assert abs(np.mean(num.r_dot) - np.mean(ana.r_dot)) / v0 < 2e-3  # ... but fits the mean


def test_fig4_maxima_are_a_few_percent_and_grow_with_alpha_and_ac():
    grid = radial_error_grid(np.array([0.01, 0.05, 0.1]) * MM_PER_S2)
    assert grid.rho.max() < 0.05  # paper: "the maximum value of rho is of a few percent only"
    raising, lowering = grid.rho[:4], grid.rho[4:]  # rows ordered |alpha| = 30, 20, 10, 1 deg
    for panel in (raising, lowering):
        assert np.all(np.diff(panel, axis=0) < 0)  # paper: the error increases with |alpha|
        assert np.all(np.diff(panel, axis=1) > 0)  # and with a_c


def test_max_radial_error_is_converged_in_sampling():
    coarse = max_radial_error(AC, np.radians(30), samples_per_day=2)
    fine = max_radial_error(AC, np.radians(30), samples_per_day=8)
    assert coarse == pytest.approx(fine, rel=1e-3)


def test_reproduce_command_writes_figures_and_table(tmp_path):
    import argparse

    parser = argparse.ArgumentParser()
    add_arguments(parser)
    assert main(parser.parse_args(["--out", str(tmp_path), "--no-minimum-time"])) == 0
    for name in ("fig1_osculating_elements", "fig2_velocity_components", "fig3_trajectory", "fig4_radial_error"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    table = (tmp_path / "paper_numbers.md").read_text()
    assert "1603" in table and "**no**" not in table
    assert (tmp_path / "fig4_radial_error.csv").read_text().count("\n") == 9


def test_thrust_time_day_conversion():
    assert an.thrust_time_circle_to_circle(AU, 1.524 * AU, AC) / DAY == pytest.approx(1616.81, abs=0.01)


def test_minimum_time_rows_of_the_table():
    from esail_ocp.paper.reproduce import minimum_time_numbers

    rows = {row.key: row for row in minimum_time_numbers(verbose=False)}
    assert rows["earth-mars_min_time_flight_time"].ours == pytest.approx(1782, abs=1)  # paper: 1782 days
    assert rows["earth-mars_min_time_thrust_time"].ours == pytest.approx(1617, abs=1)  # paper: 1617 days thrusting
    thrust_eq5_venus = an.thrust_time_circle_to_circle(AU, 0.723 * AU, AC) / DAY
    assert rows["earth-venus_min_time_thrust_time"].ours == pytest.approx(thrust_eq5_venus, rel=1e-3)
    assert all(row.agrees in (True, None) and row.ours is not None for row in rows.values())
