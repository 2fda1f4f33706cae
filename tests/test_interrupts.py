"""Ctrl-C and SIGTERM: never taken for a numerical failure, exit 130 / 143 with one line, nothing written.

The signals go to child processes (a signal to the test process itself could land after
the solve and stop pytest); each default test takes a few seconds.
"""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from esail_ocp import interrupts

ENDLESS_NLP = textwrap.dedent("""
    import sys, casadi as ca, numpy as np
    from esail_ocp.interrupts import interrupts_reraised, sigterm_raises, Terminated
    n = 3000
    x = ca.SX.sym("x", n)
    f = ca.sum1(100 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2)
    solver = ca.nlpsol("s", "ipopt", {"x": x, "f": f}, {"print_time": False, "ipopt.print_level": 0,
                       "ipopt.sb": "yes", "ipopt.max_iter": 10**7, "ipopt.tol": 1e-30,
                       "ipopt.hessian_approximation": "limited-memory"})
    with sigterm_raises():
        print("ready", flush=True)
        try:
            with interrupts_reraised():
                solver(x0=np.zeros(n))
        except Terminated:
            print("Terminated", flush=True); sys.exit(143)
        except KeyboardInterrupt:
            print("KeyboardInterrupt", flush=True); sys.exit(130)
    print("returned", solver.stats()["return_status"], flush=True)
""")

SLOW_SOLVE = ["solve", "earth-mars", "--ac", "0.02", "--intervals", "600", "--degree", "6", "--no-plots"]
"""About 13 s on one core (the 0.03 mm/s^2, 300-interval solve of earlier rounds now takes 2.3 s), so that the
signal lands inside the work."""


def _default_sigint() -> None:
    # A run started in the background of a non-interactive shell (nohup, `cmd &`, some CI runners)
    # inherits SIGINT ignored, and Python then keeps ignoring it: give the child a terminal's disposition.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _signal_child(argv, signum, delay, ready=None, timeout=20.0):
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=_default_sigint)
    if ready is not None:
        assert proc.stdout.readline().strip() == ready
    time.sleep(delay)
    sent = time.monotonic()
    os.killpg(proc.pid, signum)
    out, err = proc.communicate(timeout=timeout)
    return proc.returncode, time.monotonic() - sent, out, err


@pytest.mark.parametrize("signum, code, name", [(signal.SIGINT, 130, "KeyboardInterrupt"),
                                                (signal.SIGTERM, 143, "Terminated")])
def test_a_signal_inside_ipopt_raises_instead_of_returning_a_failed_status(signum, code, name):
    got, response, out, err = _signal_child([sys.executable, "-c", ENDLESS_NLP], signum, 0.5, ready="ready")
    assert got == code, (out, err)
    assert out.split()[-1] == name
    assert response < 3.0
    assert "NonIpopt_Exception_Thrown" not in out and "WARNING" not in err  # CasADi's line is not repeated


def test_ctrl_c_on_esail_ocp_solve_exits_130_with_one_line_and_writes_nothing(tmp_path):
    code, response, _, err = _signal_child([sys.executable, "-m", "esail_ocp", *SLOW_SOLVE, "--out", str(tmp_path)],
                                           signal.SIGINT, 2.5)
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert code == 130, err
    assert response < 5.0
    assert lines == ["esail-ocp solve: interrupted (SIGINT); nothing was written for the unfinished work"]
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_sigterm_on_esail_ocp_solve_exits_143_with_one_line(tmp_path):
    code, response, _, err = _signal_child([sys.executable, "-m", "esail_ocp", *SLOW_SOLVE, "--out", str(tmp_path)],
                                           signal.SIGTERM, 2.5)
    assert code == 143, err
    assert response < 5.0
    assert err.strip().splitlines()[-1].startswith("esail-ocp solve: terminated (SIGTERM)")
    assert not list(tmp_path.iterdir())


def test_a_swallowed_interrupt_is_raised_before_a_case_is_recorded(monkeypatch):
    from esail_ocp.studies import tasks
    from esail_ocp.studies.definition import Study

    case = Study("x", "earth-mars", axes={"characteristic_acceleration": (1e-4,)}).cases()[0]

    def swallowing_solve(problem, warm_start):
        # what CasADi's SWIG layer makes of a Ctrl-C during an argument conversion
        monkeypatch.setattr(interrupts, "_pending", [signal.SIGINT])
        raise NotImplementedError("Wrong number or type of arguments for function 'Function_call'")

    with pytest.raises(KeyboardInterrupt):
        tasks._solve_once(swallowing_solve, "x", case, None, "", tasks.Provenance("fake", "0"))
    assert interrupts._pending == []


def test_raise_if_interrupted_is_silent_without_a_signal_and_raises_terminated_for_sigterm(monkeypatch):
    interrupts.raise_if_interrupted()
    monkeypatch.setattr(interrupts, "_pending", [signal.SIGTERM])
    with pytest.raises(interrupts.Terminated):
        interrupts.raise_if_interrupted()
    assert interrupts.exit_code(interrupts.Terminated()) == 143
    assert interrupts.exit_code(KeyboardInterrupt()) == 130


@pytest.mark.slow
def test_interrupt_benchmark_ten_tries_each():
    """benchmarks/interrupts.py: SIGINT to solve and study --serial (then resumed), 10 tries each; kill -9 of a
    process-pool study's main process leaves no worker behind."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    for mode in ("solve", "study", "pool", "orphans"):
        run = subprocess.run([sys.executable, os.path.join(root, "benchmarks", "interrupts.py"), mode],
                             capture_output=True, text=True, timeout=1200)
        assert run.returncode == 0, run.stdout + run.stderr
