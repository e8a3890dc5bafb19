"""Tests for pdnstudy.dynamics.model against the paper (Table 1, eq. 1-2, 6, 10) and an
independent sympy Lagrangian derivation (docs/interpretations.md §3, §5-§7)."""

import math
import re

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from pdnstudy.dynamics import model as M
from pdnstudy.dynamics.simulate import _accel, _prepare

L1 = L2 = 0.45          # Table 1 link lengths (m)
R_MAX = L1 + L2         # reachable radius 0.9 m
RNG_SEED = 20250101



def inverse_kinematics_eq10(xy: np.ndarray, l1_m: float, l2_m: float) -> np.ndarray:
    """The paper's eq. (10) exactly as printed (the oracle of ``model.inverse_kinematics``; valid only below
    the shoulder, y < 0)."""
    x, y = np.asarray(xy, float)[..., 0], np.asarray(xy, float)[..., 1]
    r2 = x**2 + y**2
    r = np.sqrt(r2)
    q1 = np.pi / 2 - np.arccos((l1_m**2 - l2_m**2 + r2) / (2 * l1_m * r)) - np.arccos(x / r)
    q2 = np.arccos((r2 - l1_m**2 - l2_m**2) / (2 * l1_m * l2_m))
    return np.stack([q1, q2], -1)

def random_states(n, seed=RNG_SEED, wmax=5.0):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, (n, 2))
    w = rng.uniform(-wmax, wmax, (n, 2))
    return q, w


# ------------------------------------------------------------------ kinematics
radius = st.floats(min_value=0.01, max_value=0.9, exclude_min=True, exclude_max=True)
angle = st.floats(min_value=-math.pi, max_value=math.pi)


@settings(max_examples=300, deadline=None, database=None)
@given(r=radius, th=angle)
def test_fk_ik_round_trip_and_elbow_up(r, th):
    xy = np.array([r * math.cos(th), r * math.sin(th)])
    q = M.inverse_kinematics(xy, L1, L2)
    assert 0.0 <= q[1] <= math.pi          # eq. (10): q2 = arccos(.) in [0, pi]
    np.testing.assert_allclose(M.forward_kinematics(q, L1, L2), xy, rtol=0, atol=1e-9)


def test_fk_ik_round_trip_vectorized():
    rng = np.random.default_rng(1)
    r = rng.uniform(0.011, 0.899, 500)
    th = rng.uniform(-np.pi, np.pi, 500)
    xy = np.stack([r * np.cos(th), r * np.sin(th)], -1).reshape(50, 10, 2)
    q = M.inverse_kinematics(xy, L1, L2)
    assert q.shape == xy.shape
    np.testing.assert_allclose(M.forward_kinematics(q, L1, L2), xy, rtol=0, atol=1e-9)


def fk_by_hand(q1, q2):
    """Fig. 1a written out: q1 from the downward vertical, y up, shoulder at the origin."""
    return (L1 * math.sin(q1) + L2 * math.sin(q1 + q2), -L1 * math.cos(q1) - L2 * math.cos(q1 + q2))


def test_forward_kinematics_geometry():
    # hanging arm, horizontal arm, folded elbow; written from Fig. 1a, not from the code
    for q in [(0.0, 0.0), (math.pi / 2, 0.0), (-math.pi / 2, math.pi / 2), (0.3, 2.0), (2.5, -1.0)]:
        np.testing.assert_allclose(M.forward_kinematics(np.array(q), L1, L2), fk_by_hand(*q), atol=1e-15)
    np.testing.assert_allclose(M.forward_kinematics(np.zeros(2), L1, L2), [0.0, -0.9], atol=1e-15)


def eq10_literal(x, y, l1=L1, l2=L2):
    """Eq. (10) as printed in the paper, typed independently of the library."""
    r = math.sqrt(x * x + y * y)
    q1 = math.pi / 2 - math.acos((l1**2 - l2**2 + x**2 + y**2) / (2 * l1 * r)) - math.acos(x / r)
    q2 = math.acos((x**2 + y**2 - l1**2 - l2**2) / (2 * l1 * l2))
    return q1, q2


# arccos near +-1 loses half the digits (d arccos/du ~ 1/sqrt(1-u^2); an ulp error in u
# near 1 gives ~sqrt(2*eps) ~ 2e-8 rad), so eq. (10) itself is only good to ~1e-7 there.
EQ10_TOL = 1e-7


@settings(max_examples=300, deadline=None, database=None)
# r <= 0.899: at r -> 0.9 eq. (10)'s first arccos argument r/0.9 can round above 1 (NaN)
@given(r=st.floats(min_value=0.01, max_value=0.899, exclude_min=True),
       th=st.floats(min_value=-math.pi + 1e-6, max_value=-1e-6))
def test_ik_equals_eq10_below_shoulder(r, th):
    x, y = r * math.cos(th), r * math.sin(th)
    assert y < 0
    q = M.inverse_kinematics(np.array([x, y]), L1, L2)
    lit = eq10_literal(x, y)
    np.testing.assert_allclose(q, lit, rtol=0, atol=EQ10_TOL)
    np.testing.assert_allclose(inverse_kinematics_eq10(np.array([x, y]), L1, L2), lit, rtol=0, atol=1e-12)


def test_eq10_fails_above_shoulder():
    """docs/interpretations.md §5: eq. (10) is wrong for targets above the shoulder (y > 0)."""
    xy = np.array([0.3, 0.4])
    q = M.inverse_kinematics(xy, L1, L2)
    q10 = inverse_kinematics_eq10(xy, L1, L2)
    np.testing.assert_allclose(q10, eq10_literal(0.3, 0.4), atol=1e-12)
    np.testing.assert_allclose(M.forward_kinematics(q, L1, L2), xy, atol=1e-12)
    assert abs(q10[0] - q[0]) > 0.1
    # eq. (10)'s angles point at the mirror image of the target about the x axis
    np.testing.assert_allclose(fk_by_hand(*q10), [0.3, -0.4], atol=1e-12)
    assert np.hypot(*(np.array(fk_by_hand(*q10)) - xy)) > 0.5


def test_ik_known_configuration():
    # target straight ahead at the shoulder height with the elbow at 90 degrees:
    # r = 0.45 sqrt(2), q2 = pi/2 and the target direction is pi/2 from the downward vertical
    r = L1 * math.sqrt(2)
    q = M.inverse_kinematics(np.array([r, -1e-15]), L1, L2)
    np.testing.assert_allclose(q, [math.pi / 2 - math.pi / 4, math.pi / 2], atol=1e-7)


@pytest.mark.parametrize("xy, shown", [
    ((0.6, -0.8), ("0.6", "-0.8")),     # r = 1.0
    ((0.95, 0.0), ("0.95",)),           # r = 0.95
    ((-0.7, 0.7), ("-0.7", "0.7")),     # r = 0.99
])
def test_unreachable_target_raises(xy, shown):
    with pytest.raises(ValueError) as exc:
        M.inverse_kinematics(np.array(xy), L1, L2)
    msg = str(exc.value)
    for s in shown:
        assert s in msg
    assert f"{R_MAX:g}" in msg


def test_origin_target_raises():
    with pytest.raises(ValueError) as exc:
        M.inverse_kinematics(np.array([0.0, 0.0]), L1, L2)
    msg = str(exc.value)
    assert re.search(r"\(\s*-?0(\.0+)?\s*,\s*-?0(\.0+)?\s*\)", msg), msg
    assert f"{R_MAX:g}" in msg


def test_unreachable_in_batch_names_the_bad_target():
    xy = np.array([[0.3, -0.3], [0.2, 0.1], [0.8, -0.6], [0.1, -0.5]])  # third: r = 1.0
    with pytest.raises(ValueError) as exc:
        M.inverse_kinematics(xy, L1, L2)
    assert "0.8" in str(exc.value) and "-0.6" in str(exc.value)
    assert not np.any(np.isnan(M.inverse_kinematics(xy[[0, 1, 3]], L1, L2)))


# ------------------------------------------------ independent Lagrangian model
@pytest.fixture(scope="module")
def lagrange(physical):
    """M(q), C(q, q̇)q̇, g(q) and the Christoffel C matrix of the two-link arm, from
    T = ½ Σ (m_i |v_ci|² + I_i ω_i²) and U = Σ m_i g y_ci (y up, shoulder at the
    origin, q1 from the downward vertical, q2 relative to link 1)."""
    q1, q2, w1, w2 = sp.symbols("q1 q2 w1 w2", real=True)
    m1, m2, l1, lc1, lc2, I1, I2, grav = sp.symbols("m1 m2 l1 lc1 lc2 I1 I2 g", positive=True)
    q, w = sp.Matrix([q1, q2]), sp.Matrix([w1, w2])
    p1 = sp.Matrix([lc1 * sp.sin(q1), -lc1 * sp.cos(q1)])
    p2 = sp.Matrix([l1 * sp.sin(q1) + lc2 * sp.sin(q1 + q2), -l1 * sp.cos(q1) - lc2 * sp.cos(q1 + q2)])
    v1, v2 = p1.jacobian(q) * w, p2.jacobian(q) * w
    T = sp.Rational(1, 2) * (m1 * v1.dot(v1) + I1 * w1**2 + m2 * v2.dot(v2) + I2 * (w1 + w2) ** 2)
    U = m1 * grav * p1[1] + m2 * grav * p2[1]
    Mq = sp.simplify(sp.hessian(T, (w1, w2)))
    # Euler-Lagrange: d/dt(dT/dq̇) - dT/dq = M q̈ + (Ṁ q̇ - dT/dq), so C q̇ = Ṁ q̇ - dT/dq
    Mdot = sp.Matrix(2, 2, lambda i, j: sum(sp.diff(Mq[i, j], q[k]) * w[k] for k in range(2)))
    dTdq = sp.Matrix([sp.diff(T, qi) for qi in (q1, q2)])
    Cw = sp.simplify(Mdot * w - dTdq)
    gq = sp.simplify(sp.Matrix([sp.diff(U, qi) for qi in (q1, q2)]))
    # Christoffel matrix C_kj = Σ_i Γ_ijk q̇_i
    Cmat = sp.Matrix(2, 2, lambda k, j: sum(
        sp.Rational(1, 2) * (sp.diff(Mq[k, j], q[i]) + sp.diff(Mq[k, i], q[j]) - sp.diff(Mq[i, j], q[k])) * w[i]
        for i in range(2)))
    assert sp.simplify(Cmat * w - Cw) == sp.zeros(2, 1)
    pp = physical
    subs = {m1: pp.m1_kg, m2: pp.m2_kg, l1: pp.l1_m, lc1: pp.lc1_m, lc2: pp.lc2_m,
            I1: pp.I1_kgm2, I2: pp.I2_kgm2, grav: pp.gravity_mps2}
    args = (q1, q2, w1, w2)

    def f(expr):
        return sp.lambdify(args, expr.subs(subs), "numpy")

    return {"M": f(Mq), "Cw": f(Cw), "g": f(gq), "C": f(Cmat), "Mdot": f(Mdot)}


def eval_sym(fn, q, w):
    """Evaluate a lambdified 2x1 / 2x2 sympy matrix at each row of q, w."""
    return np.array([np.asarray(fn(*qi, *wi), float).squeeze() for qi, wi in zip(q, w)])


def test_physical_model_equals_lagrangian_derivation(lagrange, physical):
    c = physical.coefficients()
    q, w = random_states(200)
    np.testing.assert_allclose(M.mass_matrix(c, q), eval_sym(lagrange["M"], q, w), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(M.coriolis_vector(c, q, w), eval_sym(lagrange["Cw"], q, w), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(M.gravity_torque(c, q), eval_sym(lagrange["g"], q, w), rtol=1e-12, atol=1e-12)
    assert np.all(M.gravity_torque(c, np.zeros(2)) == 0.0)   # hanging arm: no gravity torque


# One unit in the last printed digit of each Table 1 coefficient. Half a unit (correct
# rounding) is not enough: Table 1 prints 2 m2 l1 lc2 = 0.16762 as 0.167 and
# m2 l1 lc2 = 0.08381 as 0.083 (M12, C12) but as 0.084 (C21), i.e. it truncates some
# entries; the physical set itself is only given to ~4 digits (docs/interpretations.md §7).
TABLE1_UNIT = {"m11_const": 1e-3, "m11_cos": 1e-3, "m12_const": 1e-3, "m12_cos": 1e-3, "m22": 1e-3,
               "c11": 1e-3, "c12": 1e-3, "c21": 1e-3, "g1": 1e-2, "g2": 1e-3, "b1": 1e-3, "b2": 1e-3}


def test_physical_coefficients_match_table1_to_printed_precision(physical, table1):
    phys, tab = physical.coefficients(), table1
    for name, unit in TABLE1_UNIT.items():
        assert abs(getattr(phys, name) - getattr(tab, name)) <= unit, name
    assert tab.gravity_mps2 == phys.gravity_mps2 == 9.81


def test_table1_model_equals_lagrangian_within_printed_precision(lagrange, table1):
    """Each Table 1 term is coefficient x basis function; the tolerance is the sum of
    |basis| x (one unit in the coefficient's last printed digit)."""
    tab, u = table1, TABLE1_UNIT
    q, w = random_states(200, seed=7)
    s2, c2 = np.sin(q[:, 1]), np.cos(q[:, 1])
    s1, s12 = np.sin(q[:, 0]), np.sin(q[:, 0] + q[:, 1])
    w1, w2 = w[:, 0], w[:, 1]

    tol_M = np.empty((len(q), 2, 2))
    tol_M[:, 0, 0] = u["m11_const"] + u["m11_cos"] * np.abs(c2)
    tol_M[:, 0, 1] = tol_M[:, 1, 0] = u["m12_const"] + u["m12_cos"] * np.abs(c2)
    tol_M[:, 1, 1] = u["m22"]
    assert np.all(np.abs(M.mass_matrix(tab, q) - eval_sym(lagrange["M"], q, w)) <= tol_M)

    tol_C = np.stack([np.abs(s2) * (u["c11"] * np.abs(w1 * w2) + u["c12"] * w2**2), u["c21"] * np.abs(s2) * w1**2], -1)
    assert np.all(np.abs(M.coriolis_vector(tab, q, w) - eval_sym(lagrange["Cw"], q, w)) <= tol_C)

    tol_g = 9.81 * np.stack([u["g1"] * np.abs(s1) + u["g2"] * np.abs(s12), u["g2"] * np.abs(s12)], -1)
    assert np.all(np.abs(M.gravity_torque(tab, q) - eval_sym(lagrange["g"], q, w)) <= tol_g)


def test_table1_printed_entries(table1):
    """Table 1 typed from the paper, evaluated by hand at one state (the config's plant is Table 1)."""
    tab = table1
    q, w = np.array([0.7, -1.1]), np.array([1.3, -2.1])
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    Mq = [[2.351 + 0.167 * c2, 0.102 + 0.083 * c2], [0.102 + 0.083 * c2, 0.102]]
    C = np.array([[-0.167 * s2 * w[1], -0.083 * s2 * w[1]], [0.084 * s2 * w[0], 0.0]])
    g = 9.81 * np.array([3.92 * math.sin(q[0]) + 0.186 * math.sin(q[0] + q[1]), 0.186 * math.sin(q[0] + q[1])])
    np.testing.assert_allclose(M.mass_matrix(tab, q), Mq, rtol=1e-14)
    np.testing.assert_allclose(M.coriolis_vector(tab, q, w), C @ w, rtol=1e-14)
    np.testing.assert_allclose(M.gravity_torque(tab, q), g, rtol=1e-14)
    np.testing.assert_allclose(M.friction_torque(tab, w), [2.288 * w[0], 0.175 * w[1]], rtol=1e-14)


def test_mass_matrix_symmetric_positive_definite(table1, physical):
    rng = np.random.default_rng(3)
    q = rng.uniform(-10, 10, (2000, 2))
    factors = rng.uniform(0.85, 1.15, (2000, 12))
    for c in (table1, physical.coefficients(), M.perturbed(table1, factors)):
        Mq = M.mass_matrix(c, q)
        assert Mq.shape == (2000, 2, 2)
        assert np.array_equal(Mq, np.swapaxes(Mq, -1, -2))
        assert np.all(np.linalg.eigvalsh(Mq) > 0)
        np.linalg.cholesky(Mq)   # raises if not positive definite


# ---------------------------------------------------------- docs/interpretations.md §6 skewness
def table1_C_matrix(c, q, w):
    """C(q, q̇) laid out as Table 1 prints it, from c11, c12, c21."""
    s2 = np.sin(q[:, 1])
    C = np.zeros((len(q), 2, 2))
    C[:, 0, 0] = -c.c11 * s2 * w[:, 1]
    C[:, 0, 1] = -c.c12 * s2 * w[:, 1]
    C[:, 1, 0] = c.c21 * s2 * w[:, 0]
    return C


def mass_matrix_dot(c, q, w):
    """Ṁ = ∂M/∂q2 q̇2 for M of Table 1's form."""
    s2 = np.sin(q[:, 1])
    Md = np.zeros((len(q), 2, 2))
    Md[:, 0, 0] = -c.m11_cos * s2 * w[:, 1]
    Md[:, 0, 1] = Md[:, 1, 0] = -c.m12_cos * s2 * w[:, 1]
    return Md


def quad(A, w):
    return np.einsum("ki,kij,kj->k", w, A, w)


def test_skew_property_table1_vs_christoffel(lagrange, table1, physical):
    q, w = random_states(300, seed=11)
    tab, phys = table1, physical.coefficients()
    for c in (tab, phys):   # the matrix layout reproduces the library's vector C q̇
        np.testing.assert_allclose(np.einsum("kij,kj->ki", table1_C_matrix(c, q, w), w),
                                   M.coriolis_vector(c, q, w), rtol=1e-13, atol=1e-13)
    basis = np.sin(q[:, 1]) * w[:, 0] ** 2 * w[:, 1]

    # Table 1: q̇ᵀ(Ṁ − 2C)q̇ = (2 c11 − m11_cos − 2 c21) s2 q̇1² q̇2 = (0.334 − 0.167 − 0.168) ... = −0.001 s2 q̇1² q̇2
    s_tab = quad(mass_matrix_dot(tab, q, w) - 2 * table1_C_matrix(tab, q, w), w)
    np.testing.assert_allclose(s_tab, -0.001 * basis, rtol=1e-9, atol=1e-13)
    big = np.abs(basis) > 1e-2
    assert big.sum() > 100 and np.all(np.abs(s_tab[big]) > 1e-5)       # not zero ...
    # ... but small: under 1 % of the size of the terms that cancel in it
    scale = (quad(np.abs(mass_matrix_dot(tab, q, w)), np.abs(w))
             + 2 * quad(np.abs(table1_C_matrix(tab, q, w)), np.abs(w)))
    assert np.all(np.abs(s_tab) <= 0.01 * scale)

    # PhysicalParams coefficients: zero (the quadratic form; the matrix is not skew)
    s_phys = quad(mass_matrix_dot(phys, q, w) - 2 * table1_C_matrix(phys, q, w), w)
    assert np.max(np.abs(s_phys)) < 1e-12
    # Ṁ of the analytic form equals the Lagrangian Ṁ; the Christoffel C is a different
    # matrix with the same C q̇, and Ṁ − 2C_christoffel is skew as a matrix
    Md_sym = eval_sym(lagrange["Mdot"], q, w)
    np.testing.assert_allclose(mass_matrix_dot(phys, q, w), Md_sym, rtol=1e-12, atol=1e-12)
    C_chr = eval_sym(lagrange["C"], q, w)
    N = Md_sym - 2 * C_chr
    np.testing.assert_allclose(N, -np.swapaxes(N, -1, -2), atol=1e-12)
    assert np.max(np.abs(C_chr - table1_C_matrix(phys, q, w))) > 1e-2


# ---------------------------------------------------------------- tuning rule
def test_tuning_rule_eq6_gives_paper_gains():
    """docs/interpretations.md §3: from q(0) = 0 the initial error is q_d = (−40°, 120°)."""
    e0 = np.deg2rad([-40.0, 120.0]) - np.zeros(2)
    kp = M.tuning_rule_kp([150.0, 15.0], [40.28, 1.81], e0)
    assert round(float(kp[0]), 1) == 157.2
    assert round(float(kp[1]), 2) == 6.30
    np.testing.assert_allclose(kp, [(150 - 40.28) / (40 * math.pi / 180), (15 - 1.81) / (120 * math.pi / 180)],
                               rtol=1e-14)


# ---------------------------------------------------------- forward dynamics
def test_forward_dynamics_matches_simulator_accel_and_eq1(table1, physical):
    rng = np.random.default_rng(5)
    n = 500
    q, w = random_states(n, seed=5)
    tau = rng.uniform(-150, 150, (n, 2))
    for c in (table1, physical.coefficients(), M.perturbed(table1, rng.uniform(0.85, 1.15, (n, 12)))):
        qdd = M.forward_dynamics(c, q, w, tau)
        a1, a2 = _accel(_prepare(c), q[:, 0], q[:, 1], w[:, 0], w[:, 1], tau[:, 0], tau[:, 1])
        np.testing.assert_allclose(qdd, np.stack([a1, a2], -1), rtol=1e-10, atol=1e-9)
        # residual of eq. (1): M q̈ + C q̇ + g + B q̇ = τ
        res = (np.einsum("kij,kj->ki", M.mass_matrix(c, q), qdd) + M.coriolis_vector(c, q, w)
               + M.gravity_torque(c, q) + M.friction_torque(c, w) - tau)
        assert np.max(np.abs(res)) < 1e-10
