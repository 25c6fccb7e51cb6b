"""The section 8 designs from Python: the second-order PD (stage 1) against a
numpy computation from the linearisation, and the adjoint repetitive
controller against an independent numpy implementation of eq. 248."""

import warnings

import numpy as np
import pytest

import icub_walk as iw


def test_second_order_pd_matches_the_linearisation():
    m = iw.Model()
    q0 = np.array([0.2672, -0.3927, 0.1255, 0.0, 0.1255, -0.3927])
    d = iw.second_order_pd(m, wn_rad_s=50.0, zeta=0.9, q0=q0)
    A, B = m.linearize(q0)
    a21, a22, b2 = A[6:, :6], A[6:, 6:], B[6:, :]
    A0 = np.linalg.inv(b2)
    np.testing.assert_allclose(d["A0"], A0, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(d["A0"], m.mass_matrix(q0), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(d["A1"], -A0 @ a22, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(d["A2"], -A0 @ a21, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(d["Kp"], 2500.0 * A0 - d["A2"], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(d["Kd"], 90.0 * A0 - d["A1"], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(d["P"], np.linalg.solve(d["Kp"], 2500.0 * A0), rtol=1e-9, atol=1e-9)
    # Closed loop A0 q'' + (A1 + Kd) q' + (A2 + Kp) q = 0: every pole at -45 ± 21.8j.
    n = 6
    acl = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(A0, d["A2"] + d["Kp"]), -np.linalg.solve(A0, d["A1"] + d["Kd"])]])
    up = -45.0 + 50.0 * np.sqrt(1 - 0.81) * 1j
    for poles in (d["poles"], np.linalg.eigvals(acl)):
        assert len(poles) == 12
        dist = np.minimum(np.abs(poles - up), np.abs(poles - np.conj(up)))
        assert dist.max() < 1e-5 * 50.0, dist
        assert np.sum(poles.imag > 0) == 6
    np.testing.assert_allclose(np.sort(d["designed_poles"].imag), [-up.imag, up.imag], rtol=1e-12)
    g = iw.second_order_pd(m, gravity_feedforward=True)
    assert np.all(g["A2"] == 0.0)
    np.testing.assert_allclose(g["P"], np.eye(6), atol=1e-9)


def test_second_order_pd_rejects_bad_values():
    m = iw.Model()
    with pytest.raises(ValueError, match="zeta"):
        iw.second_order_pd(m, zeta=-1.0)
    with pytest.raises(ValueError, match="wn_rad_s"):
        iw.second_order_pd(m, wn_rad_s=float("nan"))
    with pytest.raises(ValueError, match="q0"):
        iw.second_order_pd(m, q0=np.zeros(5))


def _plant(seed=3, n=4, m=2, p=2):
    rng = np.random.default_rng(seed)
    a = np.diag(rng.uniform(0.1, 0.5, n))
    b = np.linalg.qr(rng.standard_normal((n, m)))[0]
    return a, b, b.T


def test_markov_parameters_and_lifted_norm():
    a, b, c = _plant()
    g = iw.markov_parameters(a, b, c, 20)
    assert g.shape == (20, 2, 2)
    for j in range(20):
        np.testing.assert_allclose(g[j], c @ np.linalg.matrix_power(a, j) @ b, atol=1e-15)
    n = 25
    lifted = np.zeros((2 * n, 2 * n))
    for t in range(n):
        for s in range(t):
            if t - s - 1 < 20:
                lifted[2 * t : 2 * t + 2, 2 * s : 2 * s + 2] = g[t - s - 1]
    dense = np.linalg.norm(lifted, 2)
    assert abs(iw.lifted_norm(g, n) - dense) < 1e-6 * dense


def test_repetitive_controller_is_eq_248():
    """Run the native controller and a numpy implementation of eq. 248 on the
    same plant and reference: the same inputs to rounding, and the per-period
    error falls monotonically."""
    a, b, c = _plant()
    period, taps = 40, 30
    g = iw.markov_parameters(a, b, c, period - 1)
    rc = iw.RepetitiveController(g, period, beta=0.6, taps=taps)
    assert rc.is_monotone and rc.taps == taps and rc.period == period and 0 < rc.beta_max
    t = np.arange(period * 30)
    r = np.stack([np.sin(2 * np.pi * t / period), np.cos(4 * np.pi * t / period)], axis=1)
    x = np.zeros(4)
    e_hist, u_hist, norms = [], [], []
    for k in range(len(t)):
        e = r[k] - c @ x
        # Reference: u(k) = u(k - N) + beta sum_j G_j^T e(k - N + j).
        prev = u_hist[k - period] if k >= period else np.zeros(2)
        adj = sum(g[j - 1].T @ e_hist[k - period + j] for j in range(1, taps + 1) if 0 <= k - period + j < k)
        u_ref = prev + 0.6 * adj
        u = rc.step(e)
        np.testing.assert_allclose(u, u_ref, rtol=1e-10, atol=1e-12)
        e_hist.append(e)
        u_hist.append(u)
        x = a @ x + b @ u
    e_all = np.array(e_hist).reshape(30, period, 2)
    norms = np.linalg.norm(e_all.reshape(30, -1), axis=1)
    assert np.all(np.diff(norms[1:]) <= 1e-9 * norms[0] + 1e-12), norms
    assert norms[-1] < 1e-3 * norms[0]
    rc.reset()
    assert np.all(rc.correction() == 0.0)


def test_repetitive_controller_warns_and_rejects():
    a, b, c = _plant()
    g = iw.markov_parameters(a, b, c, 39)
    with pytest.warns(RuntimeWarning, match="beta"):
        iw.RepetitiveController(g, 40, beta=10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        iw.RepetitiveController(g, 40, beta=0.5)
    with pytest.raises(ValueError, match="markov"):
        iw.RepetitiveController(g, 39)  # 39 taps need a period of 40
    with pytest.raises(ValueError, match="markov"):
        iw.RepetitiveController(np.zeros((3, 2)), 40)
    with pytest.raises(ValueError, match="markov"):
        iw.RepetitiveController(np.full((3, 2, 2), np.nan), 40)
    rc = iw.RepetitiveController(g, 40, beta=0.5)
    with pytest.raises(ValueError, match="e"):
        rc.step(np.zeros(3))
    with pytest.raises(ValueError, match="u"):
        rc.commit(np.zeros(2), [1.0, float("inf")])


def _robot_zoh():
    m = iw.Model()
    A, B = m.linearize(np.zeros(6))
    return iw.c2d(A, B, 1e-3)


def test_reduced_observer_error_decays_as_F():
    phi, gamma = _robot_zoh()
    o = iw.reduced_observer(phi, gamma, 6)
    np.testing.assert_allclose(o["F"], 0.9 * np.eye(6), atol=1e-12)
    # On the linear plant the estimation error obeys e[k+1] = F e[k] for any input.
    rng = np.random.default_rng(1)
    x = rng.standard_normal(12) * 0.01
    z = np.zeros(6)
    e0 = None
    for k in range(30):
        x1, x2 = x[:6], x[6:]
        e = x2 - (z + o["K"] @ x1)
        if e0 is None:
            e0 = e
        np.testing.assert_allclose(e, 0.9**k * e0, rtol=1e-7, atol=1e-12)
        u = rng.standard_normal(6)
        z = o["F"] @ z + o["E"] @ x1 + o["H"] @ u
        x = phi @ x + gamma @ u
    with pytest.raises(ValueError, match="F"):
        iw.reduced_observer(phi, gamma, 6, F=np.eye(6) * 1.5)


def test_integral_lqr_matches_dlqr_on_the_augmented_plant():
    phi, gamma = _robot_zoh()
    d = iw.integral_lqr(phi, gamma, 6)
    assert d["K"].shape == (6, 18) and d["residual"] < 1e-9
    q = np.diag(np.concatenate([[1e6, 1e6, 1e4, 1e6, 1e4, 1e6], np.full(6, 1e-4), np.full(6, 1e-1)]))
    k, s, e = iw.dlqr(d["Phi_d"], d["Gamma_d"], q, np.eye(6))
    np.testing.assert_allclose(d["K"], k, rtol=1e-8, atol=1e-8 * np.abs(k).max())
    np.testing.assert_allclose(d["K"], np.hstack([d["L11"], d["L12"], d["L2"]]))
    assert np.max(np.abs(np.linalg.eigvals(d["Phi_d"] - d["Gamma_d"] @ d["K"]))) < 1.0
    with pytest.raises(ValueError, match="Qp"):
        iw.integral_lqr(phi[:4, :4], gamma[:4, :2], 2)
