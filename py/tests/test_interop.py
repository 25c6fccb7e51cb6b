"""python-control interop: iw.to_statespace and iw.closed_loop against control's own
computations (c2d, poles, dlqr, step and forced responses) on the iCub linearisation."""

import numpy as np
import pytest

import icub_walk as iw

control = pytest.importorskip("control")

DT = 1e-3
Q0 = np.array([0.0, -0.1, 0.1, 0.0, 0.1, -0.1])


@pytest.fixture(scope="module")
def lin():
    return iw.Model().linearize(Q0)


def test_continuous_linearisation(lin):
    sys = iw.to_statespace(lin)
    assert isinstance(sys, control.StateSpace) and sys.isctime() and not sys.isdtime(strict=True)
    assert (sys.nstates, sys.ninputs, sys.noutputs) == (12, 6, 12)
    np.testing.assert_array_equal(sys.A, lin[0])
    np.testing.assert_array_equal(sys.B, lin[1])
    np.testing.assert_allclose(np.sort_complex(sys.poles()), np.sort_complex(np.linalg.eigvals(lin[0])), rtol=1e-9)
    # The upright-ish pose is unstable open loop (an inverted pendulum): a pole in the right half plane.
    assert max(sys.poles().real) > 1.0
    # DC gain: -A^-1 B; the static map from torque to angle is (dg/dq)^-1.
    g = iw.to_statespace(lin, C=np.hstack([np.eye(6), np.zeros((6, 6))]))
    assert g.noutputs == 6
    np.testing.assert_allclose(g.dcgain(), -(np.linalg.solve(lin[0], lin[1]))[:6], rtol=1e-9, atol=1e-12)


def test_discrete_pair_matches_control_c2d(lin):
    ours = iw.to_statespace(iw.c2d(*lin, DT), DT)
    theirs = control.c2d(iw.to_statespace(lin), DT, method="zoh")
    assert ours.isdtime(strict=True) and ours.dt == DT == theirs.dt
    np.testing.assert_allclose(ours.A, theirs.A, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(ours.B, theirs.B, rtol=1e-10, atol=1e-14)
    # ZOH maps each continuous pole s to exp(s dt).
    np.testing.assert_allclose(
        np.sort_complex(ours.poles()), np.sort_complex(np.exp(np.linalg.eigvals(lin[0]) * DT)), rtol=1e-9
    )


def test_lqr_closed_loop_poles_and_step_response(lin):
    phi, gamma = iw.c2d(*lin, DT)
    Q = np.diag([1e4] * 6 + [1.0] * 6)
    R = np.eye(6) * 1e-2
    K, S, E = iw.dlqr(phi, gamma, Q, R)
    K_ctl, S_ctl, E_ctl = control.dlqr(iw.to_statespace((phi, gamma), DT), Q, R)
    # Different Riccati solvers (doubling here, SLICOT there): equal relative to the gain's norm.
    assert np.linalg.norm(K - K_ctl) / np.linalg.norm(K) < 1e-6
    cl = iw.closed_loop((phi, gamma), K, DT)
    assert cl.isdtime(strict=True)
    np.testing.assert_allclose(np.sort_complex(cl.poles()), np.sort_complex(E), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(np.sort_complex(cl.poles()), np.sort_complex(E_ctl), rtol=1e-6, atol=1e-9)
    assert np.all(np.abs(cl.poles()) < 1.0)
    # Step response of input 0 by control, against iterating x[k+1] = (Phi - Gamma K) x[k] + Gamma e0.
    n = 400
    resp = control.step_response(cl, T=np.arange(n) * DT, input=0)
    x = np.zeros(12)
    ys = []
    acl = phi - gamma @ K
    for _ in range(n):
        ys.append(x.copy())
        x = acl @ x + gamma[:, 0]
    np.testing.assert_allclose(resp.outputs[:, 0, :].T if resp.outputs.ndim == 3 else resp.outputs.T,
                               np.array(ys), rtol=1e-9, atol=1e-12)
    # The continuous closed loop through the same K agrees with control's feedback().
    sys = iw.to_statespace(lin)
    fb = control.feedback(sys, control.ss([], [], [], K), sign=-1)
    np.testing.assert_allclose(np.sort_complex(iw.closed_loop(lin, K).poles()), np.sort_complex(fb.poles()),
                               rtol=1e-7)


def test_bad_arguments(lin):
    with pytest.raises(ValueError, match="system"):
        iw.to_statespace(lin[0])
    with pytest.raises(ValueError, match="A"):
        iw.to_statespace((np.zeros((3, 2)), np.zeros((3, 1))))
    with pytest.raises(ValueError, match="B"):
        iw.to_statespace((np.zeros((3, 3)), np.zeros((2, 1))))
    with pytest.raises(ValueError, match="dt"):
        iw.to_statespace(lin, dt=-1.0)
    with pytest.raises(ValueError, match="C"):
        iw.to_statespace(lin, C=np.eye(3))
    with pytest.raises(ValueError, match="D"):
        iw.to_statespace(lin, D=np.eye(3))
    with pytest.raises(ValueError, match="K"):
        iw.closed_loop(lin, np.zeros((12, 6)))
