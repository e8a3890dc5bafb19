"""Tests for pdnstudy.method.rbf: interpolation (eq. 9, 12) against scipy's RBFInterpolator,
condition (11), conditioning errors, the positivity floor and its report."""

import math

import numpy as np
import pytest
from scipy.interpolate import RBFInterpolator
from scipy.spatial.distance import pdist

from pdnstudy.method import rbf as R
from pdnstudy.method.workspace import grid_points


@pytest.fixture(scope="module")
def training():
    """The default config's 50 training centres (10 x 10 checkerboard) with smooth positive gains."""
    pts = grid_points([-70.0, 10.0], [50.0, 150.0], [10, 10], [0.45, 0.45])
    c = pts["q_des_deg"][pts["train"]]
    kp = np.stack([150.0 + 60.0 * np.sin(np.deg2rad(c[:, 0])) + 0.3 * c[:, 1],
                   6.0 + 2.0 * np.cos(np.deg2rad(c[:, 1]))], -1)
    return c, kp


def test_reproduces_training_gains_at_centres(training):
    c, kp = training
    net, rep = R.fit_network(c, kp, [7.8, 13.8], [1.0, 0.1])
    np.testing.assert_allclose(net(c), kp, rtol=1e-9)
    np.testing.assert_allclose(net.raw(c), kp, rtol=1e-9)
    assert [j["joint"] for j in rep["joints"]] == [1, 2]


def test_equals_scipy_rbf_interpolator(training):
    c, kp = training
    sigma = [7.8, 13.8]
    net, _ = R.fit_network(c, kp, sigma, [-1e9, -1e9])  # floor out of the way
    rng = np.random.default_rng(1)
    q = np.column_stack([rng.uniform(-75, 15, 300), rng.uniform(45, 155, 300)])
    ours = net.raw(q)
    for i, s in enumerate(sigma):
        ref = RBFInterpolator(c, kp[:, i], kernel="gaussian", epsilon=1.0 / s, degree=-1)(q)
        np.testing.assert_allclose(ours[:, i], ref, rtol=1e-7, atol=1e-7 * np.abs(kp[:, i]).max())
    np.testing.assert_allclose(net(q), ours, rtol=0, atol=0)
    # shape handling: (..., 2) in -> (..., 2) out
    assert net(q.reshape(10, 30, 2)).shape == (10, 30, 2)
    np.testing.assert_allclose(net(q.reshape(10, 30, 2)).reshape(-1, 2), ours)


def test_two_centre_closed_form():
    """Two centres: Φ = [[1, φ], [φ, 1]], w = Φ⁻¹ k, and k(q) = Σ w_j exp(-(‖q − C_j‖/σ)²), eq. (9), (12)."""
    c = np.array([[10.0, 20.0], [13.0, 24.0]])           # ‖C1 − C2‖ = 5
    k = np.array([[5.0, 2.0], [7.0, 3.0]])
    sigma = [4.0, 8.0]
    net, _ = R.fit_network(c, k, sigma, [0.0, 0.0])
    q = np.array([16.0, 20.0])                           # ‖q − C1‖² = 36, ‖q − C2‖² = 9 + 16 = 25
    for i, s in enumerate(sigma):
        phi = math.exp(-25.0 / s**2)
        w1 = (k[0, i] - phi * k[1, i]) / (1 - phi**2)
        w2 = (k[1, i] - phi * k[0, i]) / (1 - phi**2)
        np.testing.assert_allclose(net.weights[:, i], [w1, w2], rtol=1e-12)
        expect = w1 * math.exp(-36.0 / s**2) + w2 * math.exp(-25.0 / s**2)
        assert net(q[None])[0, i] == pytest.approx(expect, rel=1e-12)


def test_single_centre_network():
    """One centre: Φ = [1], w = k, condition (11) holds vacuously."""
    net, _ = R.fit_network([[10.0, 20.0]], [[5.0, 2.0]], [4.0, 8.0], [0.0, 0.0])
    q = np.array([[13.0, 24.0]])
    np.testing.assert_allclose(net(q)[0], [5.0 * math.exp(-25.0 / 16.0), 2.0 * math.exp(-25.0 / 64.0)],
                               rtol=1e-14)


def test_condition11_detected(training):
    c, kp = training
    d_min = pdist(c).min()
    big = 2.0 * d_min
    assert R.max_offdiag_activation(c, big) >= 0.5
    assert R.max_offdiag_activation(c, big) == pytest.approx(math.exp(-0.25), rel=1e-12)
    with pytest.raises(ValueError, match=r"sigma_deg\[0\] = " + str(big).replace(".", r"\.")):
        R.fit_network(c, kp, [big, 1.0], [1.0, 0.1], strict_condition11=True)
    with pytest.raises(ValueError, match=r"sigma_deg\[1\].*condition \(11\)"):
        R.fit_network(c, kp, [1.0, big], [1.0, 0.1], strict_condition11=True)
    # non-strict: fitted, and the report says (11) is violated
    _, rep = R.fit_network(c, kp, [big, 1.0], [1.0, 0.1])
    assert rep["joints"][0]["condition11_holds"] is False
    assert rep["joints"][1]["condition11_holds"] is True
    assert rep["joints"][0]["max_offdiag_activation"] >= 0.5


def test_badly_conditioned_system_names_sigma_to_lower():
    c = np.array([[0.0, 0.0], [1e-4, 0.0], [30.0, 30.0]])
    kp = np.array([[1.0, 1.0], [2.0, 1.0], [3.0, 1.0]])
    with pytest.raises(ValueError, match=r"lower rbf\.sigma_deg\[0\] = 5\.0"):
        R.fit_network(c, kp, [5.0, 5.0], [0.0, 0.0], max_condition_number=1e3)
    # the condition number reported matches numpy's for a well-posed case
    _, rep = R.fit_network(c[[0, 2]], kp[[0, 2]], [5.0, 5.0], [0.0, 0.0])
    phi = np.exp(-(pdist(c[[0, 2]])[0] / 5.0) ** 2)
    assert rep["joints"][0]["condition_number"] == pytest.approx((1 + phi) / (1 - phi), rel=1e-9)


def test_floor_clamps_negative_interpolant():
    # gains alternating in sign on close centres give a negative raw interpolant nearby
    c = np.array([[0.0, 0.0], [10.0, 0.0]])
    kp = np.array([[-3.0, 4.0], [5.0, 0.05]])
    floor = np.array([1.0, 0.1])
    net, _ = R.fit_network(c, kp, [6.0, 6.0], floor)
    q = np.array([[0.0, 0.0], [10.0, 0.0], [40.0, 40.0], [5.0, 0.0]])
    raw = net.raw(q)
    np.testing.assert_allclose(raw[:2], kp, rtol=1e-12)
    out = net(q)
    np.testing.assert_array_equal(out, np.maximum(raw, floor))
    assert out[0, 0] == 1.0 and raw[0, 0] < 0          # negative -> floor
    assert out[1, 1] == 0.1 and raw[1, 1] < 0.1         # below floor -> floor
    assert out[2, 0] == 1.0 and out[2, 1] == 0.1         # far away the Gaussians vanish
    assert out[1, 0] == pytest.approx(5.0, rel=1e-12)    # above the floor: untouched


def test_sigma_rule11():
    rng = np.random.default_rng(5)
    c = rng.uniform(0, 100, (30, 2))
    s1 = R.sigma_rule11(c, safety=1.0)
    assert s1 == pytest.approx(pdist(c).min() / math.sqrt(math.log(2)), rel=1e-14)
    assert R.max_offdiag_activation(c, s1) == pytest.approx(0.5, rel=1e-12)
    s = R.sigma_rule11(c)
    assert s < s1
    assert R.max_offdiag_activation(c, s) < 0.5
    # and the fitted network accepts it under strict (11)
    R.fit_network(c, np.ones((30, 2)), [s, s], [0.0, 0.0], strict_condition11=True)


def test_activation_matrix():
    c = np.array([[0.0, 0.0], [3.0, 4.0]])
    phi = R.activation_matrix(c, 5.0)
    np.testing.assert_allclose(phi, [[1.0, math.exp(-1.0)], [math.exp(-1.0), 1.0]], rtol=1e-14)


def test_dict_round_trip(training, tmp_path):
    import json

    c, kp = training
    net, _ = R.fit_network(c, kp, [7.8, 13.8], [1.0, 0.1])
    d = json.loads(json.dumps(net.to_dict()))
    back = R.GainNetwork.from_dict(d)
    for k in ("centers_deg", "weights", "sigma_deg", "floor"):
        np.testing.assert_array_equal(getattr(back, k), getattr(net, k))
    q = np.array([[-33.3, 101.0], [0.0, 140.0]])
    np.testing.assert_array_equal(back(q), net(q))
    path = tmp_path / "net.json"
    path.write_text(json.dumps({"network": d}))
    np.testing.assert_array_equal(R.GainNetwork.from_json(path)(q), net(q))


def test_positivity_report_known_case():
    """One centre at (0, 0): joint 1 weight −2 (minimum −2 at the centre, floor everywhere),
    joint 2 weight 3 (minimum at the grid corners, 3 e^{−(10² + 20²)/10²})."""
    net = R.GainNetwork(centers_deg=np.array([[0.0, 0.0]]), weights=np.array([[-2.0, 3.0]]),
                        sigma_deg=np.array([10.0, 10.0]), floor=np.array([0.5, 0.3]))
    rep = R.positivity_report(net, (-10.0, 10.0), (-20.0, 20.0), 41)
    assert rep["grid_points"] == 41 * 41
    j1, j2 = rep["joints"]
    assert j1["kp_min"] == pytest.approx(-2.0, rel=1e-12)
    assert (j1["at_q1_deg"], j1["at_q2_deg"]) == pytest.approx((0.0, 0.0), abs=1e-12)
    assert j1["floor_fraction"] == 1.0
    assert j2["kp_min"] == pytest.approx(3.0 * math.exp(-5.0), rel=1e-12)
    assert abs(j2["at_q1_deg"]) == pytest.approx(10.0) and abs(j2["at_q2_deg"]) == pytest.approx(20.0)
    # floor fraction by brute force: 3 exp(-r²/100) < 0.3  <=>  r² > 100 ln 10
    g1, g2 = np.meshgrid(np.linspace(-10, 10, 41), np.linspace(-20, 20, 41), indexing="ij")
    expect = np.mean(g1**2 + g2**2 > 100.0 * math.log(10.0))
    assert j2["floor_fraction"] == pytest.approx(expect, abs=1e-12)
    assert j2["floor"] == 0.3
    # a mask restricts the grid
    rep_in = R.positivity_report(net, (-10.0, 10.0), (-20.0, 20.0), 41, inside=lambda q: q[:, 1] >= 0)
    assert rep_in["grid_points"] == 41 * 21
    assert rep_in["joints"][1]["at_q2_deg"] == pytest.approx(20.0)


def test_validation_and_fit_tables():
    """Held-out relative error is (network − calibrated)/calibrated; fit_table summarises |error| per joint."""
    import pandas as pd

    centers = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0], [10.0, 10.0]])
    kp = np.array([[100.0, 5.0], [120.0, 6.0], [110.0, 5.5], [130.0, 7.0]])
    net, report = R.fit_network(centers, kp, [8.0, 12.0], [1.0, 0.1])
    held = pd.DataFrame({"point_id": [7, 8], "q_des1_deg": [5.0, 2.0], "q_des2_deg": [5.0, 8.0],
                         "kp1": [115.0, 105.0], "kp2": [6.0, 5.2]})
    val = R.validation_table(net, held)
    for i in (1, 2):
        expect = (net(held[["q_des1_deg", "q_des2_deg"]].to_numpy())[:, i - 1] - held[f"kp{i}"]) / held[f"kp{i}"]
        np.testing.assert_allclose(val[f"kp{i}_rel_err"], expect, rtol=1e-12)
    pos = R.positivity_report(net, (0, 10), (0, 10), 11)
    fit = R.fit_table(report, pos, val, n_train=4, n_train_infeasible=1)
    assert list(fit.columns) == R.FIT_COLUMNS and list(fit["joint"]) == [1, 2]
    assert fit.loc[0, "heldout_rel_err_max"] == pytest.approx(np.abs(val["kp1_rel_err"]).max())
    assert fit.loc[1, "heldout_rel_err_median"] == pytest.approx(np.median(np.abs(val["kp2_rel_err"])))
    assert (fit["n_heldout"] == 2).all() and (fit["n_train_infeasible"] == 1).all()
