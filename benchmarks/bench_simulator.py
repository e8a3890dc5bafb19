"""Throughput of the batched simulator vs a Python loop of scipy solve_ivp calls.

Run on demand (not collected by pytest):

    PYTHONPATH=src python benchmarks/bench_simulator.py

Workload (the Monte Carlo of Section 4.2): PD law at (−40°, 120°), kp = (157, 6.3),
kv = (0.3, 0.45) kp, one plant per trial with every Table 1 coefficient multiplied
by a truncated-normal factor (sd 5 %, truncated at ±15 %, docs/interpretations.md §9), gravity
compensation with the nominal model, 3 s at h = 2.5 ms (1200 samples), one RK4
substep per sample, streaming metrics only (record=False).

A "trajectory-step" is one trajectory advanced by one sample period.

Baseline: per trajectory, per sample, one ``solve_ivp`` call (RK45, default
tolerances) over [t_k, t_{k+1}] with the PD torque computed from the state at t_k
and held constant. This is the fair way to do sampled-data control with
solve_ivp: the ZOH torque is discontinuous at every sample, so an integrator must
be restarted there anyway (one long solve_ivp call with ``max_step=h`` would step
across the discontinuities, and a right-hand side that looks the torque up
from t would have to be fed states at sample times it never lands on). The
right-hand side is plain-float Python (``math``), the fastest per-call form
for scipy; it is timed (best of 3) on a handful of trajectories and extrapolated
to trajectory-steps per second (the cost is linear in the number of trajectories).

Second part, old vs new: the simulator against its frozen pre-speed-up copy
(``tests/reference_simulate.py``), in the same process, on the typical uses of the
pipeline's stages (nominal plant and gains from the config; set-points and gains drawn
from a fixed seed):

* calibration: 25 points x 256 candidate gains (N = 6400), PD, nominal plant, 5 s;
* Monte Carlo: 200 perturbed plants (per-trajectory coefficients) x 3 controllers
  (N = 600, laws pd / tanh / pd), 3 s, ``band_groups=3``;
* tracking: N = 3 (pd / tanh / pd), 25 s (10000 samples), a 200-segment schedule
  with per-segment gains, starting at rest off the origin, ``record=True``;
* disturbance: N = 3, 6 s with a 6 N m pulse on joint 2 (``disturbance_Nm``), ``record=True``;
* regulation: N = 3, 5 s, ``record=True``.

Each case is timed best of ``--repeats`` (old and new interleaved) and its outputs are
checked bit for bit (``np.array_equal``, NaN-aware) before the ratio old / new is printed.
``--quick`` shortens every horizon 10x (a smoke run); ``--part speedup`` skips the
solve_ivp / numba part.

The last line printed is machine-readable:
``RESULT calibration_speedup=<float> montecarlo_speedup=<float> tracking_speedup=<float>``
(the first part prints its own line before it:
``RESULT steps_per_s_N600=<float> steps_per_s_N6000=<float> solve_ivp_steps_per_s=<float>``).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
import yaml
from scipy.integrate import solve_ivp

from pdnstudy.config import nominal_coefficients
from pdnstudy.dynamics import model as M
from pdnstudy.dynamics import simulate as S

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "config" / "config.yaml"
sys.path.insert(0, str(REPO / "tests"))

from reference_simulate import reference_simulate  # noqa: E402  (the frozen pre-speed-up simulator)

H = 0.0025
T_END = 3.0
N_SAMPLES = int(round(T_END / H))
Q_DES = np.deg2rad([-40.0, 120.0])
KP = np.array([157.0, 6.3])
KV = np.array([0.3, 0.45]) * KP
REL_SD, REL_BOUND = 0.05, 0.15
REPEATS = 3
N_SOLVE_IVP = 5
SEED = 12345


def truncated_normal_factors(n: int, rng: np.random.Generator) -> np.ndarray:
    """(n, 12) factors 1 + ε, ε ~ N(0, REL_SD²) truncated at ±REL_BOUND (rejection)."""
    out = rng.normal(0.0, REL_SD, (n, 12))
    bad = np.abs(out) > REL_BOUND
    while bad.any():
        out[bad] = rng.normal(0.0, REL_SD, bad.sum())
        bad = np.abs(out) > REL_BOUND
    return 1.0 + out


def nominal_plant() -> M.Coefficients:
    """Table 1's plant from the config (the one source of the paper's parameters)."""
    return nominal_coefficients(yaml.safe_load(CONFIG.read_text()))


def run_simulator(plant: M.Coefficients, nominal: M.Coefficients) -> S.SimResult:
    return S.simulate(plant, nominal, "pd", S.constant_schedule(Q_DES, KP, KV), t_end_s=T_END,
                      sample_period_s=H, substeps=1, record=False)


def bench_simulator(n: int, rng: np.random.Generator) -> tuple[float, float]:
    nominal = nominal_plant()
    plant = M.perturbed(nominal, truncated_normal_factors(n, rng))
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        res = run_simulator(plant, nominal)
        times.append(time.perf_counter() - t0)
    assert np.all(np.isfinite(res.metrics["L2_deg"]))
    best = min(times)
    return n * N_SAMPLES / best, best


def make_rhs(p: dict, tau1: float, tau2: float):
    """Eq. (1) for one plant (dict of float coefficients), torque held constant."""
    m11c, m11k, m12c, m12k, m22 = p["m11_const"], p["m11_cos"], p["m12_const"], p["m12_cos"], p["m22"]
    c11, c12, c21, g1, g2, b1, b2, gr = p["c11"], p["c12"], p["c21"], p["g1"], p["g2"], p["b1"], p["b2"], p["grav"]

    def f(t, y):
        q1, q2, w1, w2 = y
        s2, c2 = math.sin(q2), math.cos(q2)
        m11, m12 = m11c + m11k * c2, m12c + m12k * c2
        s12 = math.sin(q1 + q2)
        gg2 = gr * g2 * s12
        gg1 = gr * g1 * math.sin(q1) + gg2
        r1 = tau1 + c11 * s2 * w1 * w2 + c12 * s2 * w2 * w2 - gg1 - b1 * w1
        r2 = tau2 - c21 * s2 * w1 * w1 - gg2 - b2 * w2
        det = m11 * m22 - m12 * m12
        return [w1, w2, (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det]

    return f


def solve_ivp_trajectory(p: dict, nominal: M.Coefficients) -> np.ndarray:
    y = np.zeros(4)
    gr, gn1, gn2 = nominal.gravity_mps2, float(nominal.g1), float(nominal.g2)
    for k in range(N_SAMPLES):
        q1, q2, w1, w2 = y
        s12 = math.sin(q1 + q2)
        g2 = gr * gn2 * s12
        g1 = gr * gn1 * math.sin(q1) + g2
        tau1 = KP[0] * (Q_DES[0] - q1) - KV[0] * w1 + g1
        tau2 = KP[1] * (Q_DES[1] - q2) - KV[1] * w2 + g2
        sol = solve_ivp(make_rhs(p, tau1, tau2), (k * H, (k + 1) * H), y)   # RK45, rtol 1e-3, atol 1e-6
        y = sol.y[:, -1]
    return y


def bench_solve_ivp(rng: np.random.Generator) -> tuple[float, float, float]:
    nominal = nominal_plant()
    factors = truncated_normal_factors(N_SOLVE_IVP, rng)
    plant = M.perturbed(nominal, factors)
    stacked = plant.stacked()
    plants = [dict(zip(M.COEFFICIENT_NAMES, map(float, stacked[i])), grav=nominal.gravity_mps2)
              for i in range(N_SOLVE_IVP)]
    times = []
    for _ in range(REPEATS):          # best of 3 here too, so the ratio is like for like
        t0 = time.perf_counter()
        finals = [solve_ivp_trajectory(p, nominal) for p in plants]
        times.append(time.perf_counter() - t0)
    elapsed = min(times)
    # the same trials on the batched simulator, to show both do the same work
    res = S.simulate(plant, nominal, "pd", S.constant_schedule(Q_DES, KP, KV), t_end_s=T_END,
                     sample_period_s=H, record=True)
    dq_deg = np.max(np.abs(np.array(finals)[:, :2] - res.q_rad[-1])) * 180 / math.pi
    return N_SOLVE_IVP * N_SAMPLES / elapsed, elapsed, dq_deg


def bench_numba(n: int, rng: np.random.Generator):
    """The same RK4 sampled-data loop compiled with numba (single core), if numba is installed.

    This is the "compiled loop" reference of the performance target; numba is not
    a project dependency (``pip install numba`` to enable this row).
    """
    try:
        import numba
    except ImportError:
        return None
    nominal = nominal_plant()
    coef = M.perturbed(nominal, truncated_normal_factors(n, rng)).stacked()
    gr, gn1, gn2 = nominal.gravity_mps2, float(nominal.g1), float(nominal.g2)

    @numba.njit(cache=False, fastmath=False)
    def run(coef, n_samples, h, qd1, qd2, kp1, kp2, kv1, kv2):
        out = np.empty((coef.shape[0], 4))
        for i in range(coef.shape[0]):
            m11c, m11k, m12c, m12k, m22, c11, c12, c21, g1, g2, b1, b2 = coef[i]
            y = np.zeros(4)
            ks = np.empty((4, 4))
            for _ in range(n_samples):
                s12 = math.sin(y[0] + y[1])
                tg2 = gr * gn2 * s12
                tg1 = gr * gn1 * math.sin(y[0]) + tg2
                t1 = kp1 * (qd1 - y[0]) - kv1 * y[2] + tg1
                t2 = kp2 * (qd2 - y[1]) - kv2 * y[3] + tg2
                for st in range(4):
                    a = 0.0 if st == 0 else (0.5 * h if st < 3 else h)
                    q1 = y[0] + a * (ks[st - 1, 0] if st else 0.0)
                    q2 = y[1] + a * (ks[st - 1, 1] if st else 0.0)
                    w1 = y[2] + a * (ks[st - 1, 2] if st else 0.0)
                    w2 = y[3] + a * (ks[st - 1, 3] if st else 0.0)
                    s2, c2 = math.sin(q2), math.cos(q2)
                    m11, m12 = m11c + m11k * c2, m12c + m12k * c2
                    p12 = math.sin(q1 + q2)
                    pg2 = gr * g2 * p12
                    pg1 = gr * g1 * math.sin(q1) + pg2
                    r1 = t1 + c11 * s2 * w1 * w2 + c12 * s2 * w2 * w2 - pg1 - b1 * w1
                    r2 = t2 - c21 * s2 * w1 * w1 - pg2 - b2 * w2
                    det = m11 * m22 - m12 * m12
                    ks[st, 0], ks[st, 1] = w1, w2
                    ks[st, 2], ks[st, 3] = (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det
                for j in range(4):
                    y[j] += h / 6.0 * (ks[0, j] + 2 * ks[1, j] + 2 * ks[2, j] + ks[3, j])
            out[i] = y
        return out

    args = (N_SAMPLES, H, Q_DES[0], Q_DES[1], KP[0], KP[1], KV[0], KV[1])
    run(coef[:2], *args)  # compile
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        run(coef, *args)
        times.append(time.perf_counter() - t0)
    return n * N_SAMPLES / min(times), min(times)


# --------------------------------------------------------------- old vs new

def stage_cases(quick: bool = False) -> dict:
    """``{name: kwargs of simulate}`` for the typical uses of the pipeline's stages."""
    cfg = yaml.safe_load(CONFIG.read_text())
    nominal = nominal_coefficients(cfg)
    rng = np.random.default_rng(SEED)
    c = cfg["controllers"]
    pd_kp, tanh_kp = np.array(c["pd"]["kp"]), np.array(c["tanh"]["kp"])
    pd_kv, tanh_kv = pd_kp * c["pd"]["rho"], tanh_kp * c["tanh"]["rho"]
    scale = 10 if quick else 1
    common = dict(sample_period_s=H, tau_max_Nm=cfg["plant"]["tau_max_Nm"], saturate=False,
                  settling_band=cfg["metrics"]["settling_band"],
                  settling_min_step_deg=cfg["metrics"]["settling_min_step_deg"])

    # calibration: P points x M candidate gains, one trajectory each
    p_, m_ = 25, 256
    q_des = np.repeat(np.deg2rad(rng.uniform([-70.0, 50.0], [10.0, 150.0], (p_, 2))), m_, axis=0)
    kp = np.exp(rng.uniform(np.log([20.0, 1.0]), np.log([400.0, 30.0]), (p_ * m_, 2)))
    calib = dict(plant=nominal, nominal=nominal, law="pd",
                 schedule=S.Schedule(np.array([0]), q_des[None], kp[None], (kp * c["pd"]["rho"])[None]),
                 t_end_s=5.0 / scale, **common)

    # Monte Carlo: 200 perturbed plants x (PD, Tanh, PDN)
    n = 200
    plants = M.perturbed(nominal, truncated_normal_factors(n, rng))
    plant3 = M.Coefficients.from_stacked(np.tile(plants.stacked(), (3, 1)), nominal.gravity_mps2)
    pdn_kp = np.array([180.0, 7.1])
    kp3 = np.concatenate([np.tile(pd_kp, (n, 1)), np.tile(tanh_kp, (n, 1)), np.tile(pdn_kp, (n, 1))])
    kv3 = np.concatenate([np.tile(pd_kv, (n, 1)), np.tile(tanh_kv, (n, 1)),
                          np.tile(pdn_kp * c["pdn"]["rho"], (n, 1))])
    mc = dict(plant=plant3, nominal=nominal, law=["pd"] * n + ["tanh"] * n + ["pd"] * n,
              schedule=S.Schedule(np.array([0]), Q_DES[None, None, :], kp3[None], kv3[None]),
              t_end_s=3.0 / scale, band_groups=3, **common)

    # tracking: 200 set-points held 50 samples each, PDN gains per segment
    n_seg, per = 200, 50 // (5 if quick else 1)
    targets = np.deg2rad(rng.uniform([-70.0, 50.0], [10.0, 150.0], (n_seg, 2)))
    seg_kp = np.stack([np.tile(pd_kp, (n_seg, 1)), np.tile(tanh_kp, (n_seg, 1)),
                       np.exp(rng.uniform(np.log([20.0, 1.0]), np.log([400.0, 30.0]), (n_seg, 2)))], 1)
    seg_kv = seg_kp * np.array([c["pd"]["rho"], c["tanh"]["rho"], c["pdn"]["rho"]])
    sched = S.Schedule(np.arange(n_seg) * per, np.repeat(targets[:, None], 3, 1), seg_kp, seg_kv)
    laws3 = ["pd", "tanh", "pd"]
    three = S.Schedule(np.array([0]), np.repeat(Q_DES[None, None], 3, 1),
                       np.stack([pd_kp, tanh_kp, pdn_kp])[None],
                       np.stack([pd_kv, tanh_kv, pdn_kp * c["pdn"]["rho"]])[None])
    tracking = dict(plant=nominal, nominal=nominal, law=laws3, schedule=sched, t_end_s=n_seg * per * H,
                    q0_rad=tuple(targets[-1]), record=True, **common)

    d = cfg["disturbance"]
    t_dist = d["horizon_s"] / scale
    pulse = S.Pulse(d["joint"] - 1, d["torque_Nm"], d["start_s"] / scale, d["duration_s"])
    disturbance = dict(plant=nominal, nominal=nominal, law=laws3, schedule=three, t_end_s=t_dist, record=True,
                       disturbance_Nm=S.disturbance_samples([pulse], int(round(t_dist / H)), H), **common)
    regulation = dict(plant=nominal, nominal=nominal, law=laws3, schedule=three, t_end_s=5.0 / scale,
                      record=True, **common)
    return {"calibration": calib, "montecarlo": mc, "tracking": tracking, "disturbance": disturbance,
            "regulation": regulation}


def identical(a: S.SimResult, b: S.SimResult) -> bool:
    """Every array of two SimResults equal bit for bit (NaN-aware), with the same dtype and shape."""
    same = lambda x, y: (x is None and y is None) or (  # noqa: E731
        x is not None and y is not None and x.dtype == y.dtype and x.shape == y.shape
        and np.array_equal(x, y, equal_nan=x.dtype.kind == "f"))
    fields = ("saturated_samples", "t_s", *S.SERIES_FIELDS, *S.BAND_FIELDS)
    return (a.metrics.keys() == b.metrics.keys() and all(same(a.metrics[k], b.metrics[k]) for k in a.metrics)
            and all(same(getattr(a, f), getattr(b, f)) for f in fields))


def bench_speedups(repeats: int, quick: bool) -> dict:
    print(f"old (tests/reference_simulate.py) vs new (pdnstudy.dynamics.simulate), best of {repeats}, interleaved")
    print(f"{'case':<14}{'N':>6}{'samples':>9}{'old [s]':>10}{'new [s]':>10}{'speedup':>9}  identical")
    speedups = {}
    for name, kw in stage_cases(quick).items():
        t_old, t_new = [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            old = reference_simulate(**kw)
            t1 = time.perf_counter()
            new = S.simulate(**kw)
            t2 = time.perf_counter()
            t_old.append(t1 - t0)
            t_new.append(t2 - t1)
        same = identical(old, new)
        if not same:
            raise SystemExit(f"{name}: the new simulator's output differs from the frozen reference")
        speedups[name] = min(t_old) / min(t_new)
        n = old.saturated_samples.size
        print(f"{name:<14}{n:>6}{int(round(kw['t_end_s'] / H)):>9}{min(t_old):>10.3f}{min(t_new):>10.3f}"
              f"{speedups[name]:>8.2f}x  {same}")
    return speedups


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=("all", "throughput", "speedup"), default="all")
    ap.add_argument("--repeats", type=int, default=REPEATS)
    ap.add_argument("--quick", action="store_true", help="horizons 10x shorter (smoke run)")
    args = ap.parse_args()
    if args.part in ("all", "throughput"):
        throughput()
    if args.part in ("all", "speedup"):
        sp = bench_speedups(args.repeats, args.quick)
        print(" ".join(f"{k}_speedup={v:.3f}" for k, v in sp.items() if k not in ("calibration", "montecarlo",
                                                                                   "tracking")))
        print(f"RESULT calibration_speedup={sp['calibration']:.3f} montecarlo_speedup={sp['montecarlo']:.3f} "
              f"tracking_speedup={sp['tracking']:.3f}")


def throughput() -> None:
    rng = np.random.default_rng(SEED)
    t_all = time.perf_counter()
    sps600, best600 = bench_simulator(600, rng)
    sps6000, best6000 = bench_simulator(6000, rng)
    sps_ivp, t_ivp, dq_deg = bench_solve_ivp(rng)
    numba_row = bench_numba(6000, rng)

    print(f"workload: PD at (-40, 120) deg, 3 s at h = {H * 1e3:g} ms ({N_SAMPLES} samples), "
          f"truncated-normal plants (sd {REL_SD:.0%}, bound ±{REL_BOUND:.0%}), RK4 x1, record=False")
    print(f"{'method':<44}{'N':>6}{'time [s]':>11}{'traj-steps/s':>15}{'vs solve_ivp':>14}")
    rows = [
        ("pdnstudy.dynamics.simulate (best of 3)", 600, best600, sps600),
        ("pdnstudy.dynamics.simulate (best of 3)", 6000, best6000, sps6000),
        ("solve_ivp RK45 per sample (best of 3)", N_SOLVE_IVP, t_ivp, sps_ivp),
    ]
    if numba_row is not None:
        rows.append(("numba single-core RK4 loop (best of 3)", 6000, numba_row[1], numba_row[0]))
    for name, n, t, sps in rows:
        print(f"{name:<44}{n:>6}{t:>11.3f}{sps:>15.4g}{sps / sps_ivp:>13.1f}x")
    if numba_row is not None:
        print(f"simulator / numba at N = 6000: {sps6000 / numba_row[0]:.2f}")
    else:
        print("numba not installed: no compiled-loop reference (pip install numba)")
    print(f"solve_ivp vs simulator, final |dq| over {N_SOLVE_IVP} trials: {dq_deg:.2e} deg "
          f"(RK45 default rtol 1e-3 / atol 1e-6)")
    print(f"total benchmark time: {time.perf_counter() - t_all:.1f} s")
    print(f"RESULT steps_per_s_N600={sps600:.6g} steps_per_s_N6000={sps6000:.6g} solve_ivp_steps_per_s={sps_ivp:.6g}")


if __name__ == "__main__":
    main()
