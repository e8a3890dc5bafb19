"""The calibration in two stages: simulate once (the sweep), select cheaply (Section 4.1).

The one-pass calibration (``calibrate`` in ``tests/reference_method.py``, this module's oracle) simulates the
candidates and picks among them in one call, so a reading that changes only how the pick is made (the objective,
the settling definition of docs/interpretations.md §8) re-simulated the same trajectories. Here the two are apart:

* :func:`sweep` simulates, at every workspace point, the coarse grid of ``calibrate`` and, around
  every coarse cell that any selection of the bank could pick, that cell's refine grid (in the
  order ``calibrate`` builds it). The bank is every objective of
  :data:`pdnstudy.method.calibration.OBJECTIVES` under every settling definition of ``settling_bank``
  (``bands`` × ``min_step_deg``) with the configured criteria ``limits``. It keeps, per candidate,
  the metrics that do not depend on the settling definition and, per definition of the bank, the
  last sample outside the band (the settling time of eq. (19)'s runs) and the excursion past the
  set-point (the overshoot), so every metric of :class:`pdnstudy.dynamics.metrics.StreamingMetrics` can be
  rebuilt bit for bit under any definition of the bank.
* :func:`select` rebuilds the metrics of one settling definition, scores them with one objective
  and the criteria, and returns what ``calibrate`` returns for that configuration, bit for bit
  (the same candidates in the same order, the same simulated numbers, the same choice); it runs no
  simulation and costs milliseconds.

The sweep simulates each distinct candidate of a point once (a refine candidate equal to a coarse one,
or to one of an overlapping block, reuses its run), and not at all in full where a short run of its
first :data:`PREFIX_SAMPLES` samples already puts its peak torque or velocity at a limit (the torque at
t = 0 is ``k_p q̃(0) + g(q(0))``, large for large ``k_p``), and a peak only grows with the run, so such a
candidate is infeasible under every definition and objective, and no selection can choose it (from any
initial state at rest: the hanging start or ``calibration.initial_state: previous_point``). Where a
banked selection finds no feasible coarse candidate at a point, the least violation ranks them all, so
that point is simulated whole. A refine block that only gain-scored objectives use skips the candidates
that cannot beat its own feasible coarse candidate (:func:`wanted_candidates`).

A definition outside the bank, or criteria other than the sweep's (``calibration.limits`` is in the
sweep's key), raise :class:`SweepMiss` (one line naming what is missing).
"""

from __future__ import annotations

import itertools

import numpy as np

from pdnstudy.dynamics.controllers import pd_gains
from pdnstudy.dynamics.metrics import RAD2DEG, constraint_margins
from pdnstudy.method.calibration import OBJECTIVES, best_candidate, grid_pairs, log_grid, objective_score, started

#: Metrics that do not depend on the settling definition, in ``StreamingMetrics.finalize``'s order.
PLAIN = ("L2_deg", "ISE_deg2s", "ISE_over_T_deg2", "energy_J", "tau_peak_Nm", "tau_final_Nm", "qdot_max_dps")
FINAL = ("e_final_deg", "e_initial_deg")
MAX_BATCH = 2048  # trajectories per recorded simulate call (the series of one call: ~130 kB per trajectory)


SCALARS = ("L2_deg", "ISE_deg2s", "ISE_over_T_deg2", "energy_J")     # (N,); the other metrics are (N, 2)
RAW = (*PLAIN, *FINAL, "last_out", "past_deg")
#: The arrays of a sweep file (``sweep``'s result).
SWEEP_ARRAYS = ("q_des_deg", "coarse_kp", *(f"coarse_{k}" for k in RAW), "coarse_run", "fine_point", "fine_cell",
                "fine_kp", *(f"fine_{k}" for k in RAW), "fine_run", "rho", "bands", "min_step_deg", "limits_vec",
                "n_samples", "h_s", "simulated", "prefix_runs")
SHARED = ("coarse_kp", "rho", "bands", "min_step_deg", "limits_vec", "n_samples", "h_s")   # equal in every chunk
COUNTS = ("simulated", "prefix_runs")                                                        # summed over chunks
#: Samples of the short runs that bound each candidate's peak torque and velocity from below (0.1 s at 2.5 ms:
#: the torque peaks at t = 0 for most candidates; more samples catch more velocity peaks, at their cost).
PREFIX_SAMPLES = 40
GAIN_ONLY = {"max_gain", "min_gain"}   # objectives that score a candidate by its gains alone


class SweepMiss(ValueError):
    """The sweep does not hold what a selection needs (a one-line message)."""

    one_line = True


def sweep_sim(cfg: dict) -> dict:
    """The ``sim`` argument of :func:`sweep` from the sweep's config entries (``registry.STAGES``): the nominal
    plant as plant and model, the calibration horizon, ``config.sim_kwargs`` (its settling arguments, which
    the sweep does not use, set to the bank's first definition)."""
    from pdnstudy.config import nominal_coefficients, sim_kwargs

    bank = cfg["calibration"]["settling_bank"]
    metrics = {"settling_band": bank["bands"][0], "settling_min_step_deg": bank["min_step_deg"][0]}
    nominal = nominal_coefficients(cfg)
    return {**sim_kwargs({**cfg, "metrics": metrics}), "plant": nominal, "nominal": nominal,
            "horizon_s": cfg["calibration"]["horizon_s"]}


def gather(parts) -> dict:
    """One sweep from the sweeps of consecutive chunks of points (refine blocks renumbered to the whole)."""
    for name in SHARED:
        if any(not np.array_equal(p[name], parts[0][name]) for p in parts):
            raise ValueError(f"sweep chunks disagree on {name}")
    offsets = np.cumsum([0] + [len(p["q_des_deg"]) for p in parts[:-1]])
    out = {name: parts[0][name] for name in SHARED}
    for name in SWEEP_ARRAYS:
        if name in SHARED:
            continue
        if name in COUNTS:
            out[name] = np.array(sum(int(p[name]) for p in parts))
        elif name == "fine_point":
            out[name] = np.concatenate([p[name] + o for p, o in zip(parts, offsets, strict=True)])
        else:
            out[name] = np.concatenate([p[name] for p in parts])
    return {name: out[name] for name in SWEEP_ARRAYS}


def bank_entries(bank: dict) -> list[tuple[float, float]]:
    """The settling definitions ``(band, min_step_deg)`` of ``settling_bank``, bands major."""
    return [(float(b), float(m)) for b, m in itertools.product(bank["bands"], bank["min_step_deg"])]


def settling_raw(q_des_rad, q_rad, entries) -> dict:
    """From recorded series ``(K+1, N, 2)``: per definition of ``entries`` the last sample outside the
    band ``last_out`` (N, B, 2) (−1 if never), and the excursion past the set-point ``past_deg`` (N, 2),
    computed as ``StreamingMetrics.update`` does (so its Ts and overshoot are rebuilt exactly)."""
    e = np.multiply(np.subtract(q_des_rad, q_rad), np.asarray(RAD2DEG))     # (K+1, N, 2), degrees
    abs_e = np.abs(e)
    k_last = e.shape[0] - 1
    # the suffix maximum of |e| is non-increasing in k: the last sample outside a band is one before the
    # first k where it is within, found for every trajectory and joint at once by bisection
    suffix = np.empty_like(abs_e)
    suffix[k_last] = abs_e[k_last]
    for k in range(k_last - 1, -1, -1):
        np.maximum(suffix[k + 1], abs_e[k], out=suffix[k])
    cols = np.indices(abs_e.shape[1:])
    last_out = np.empty((e.shape[1], len(entries), 2), np.int64)
    for b, (band, min_step) in enumerate(entries):
        thresh = band * np.maximum(abs_e[0], min_step)
        lo, hi = np.zeros(thresh.shape, np.int64), np.full(thresh.shape, k_last + 1)
        while np.any(lo < hi):
            mid = (lo + hi) // 2
            within = suffix[np.minimum(mid, k_last), cols[0], cols[1]] <= thresh
            hi, lo = np.where(within, mid, hi), np.where(within, lo, np.minimum(mid + 1, hi))
        last_out[:, b] = lo - 1
    sign0 = np.sign(e[0])
    neg_sign0, past = -sign0, -e[0] * sign0
    for k in range(1, k_last + 1):      # sample by sample, as the streaming maximum (signed zeros included)
        np.maximum(past, e[k] * neg_sign0, out=past)
    return {"last_out": last_out, "past_deg": past}


def simulate_candidates(q_des_deg, kp, rho, sim: dict, entries, max_batch: int = MAX_BATCH, q0_deg=None) -> dict:
    """Simulate PD regulation at ``q_des_deg`` (N, 2) with gains ``kp`` (N, 2) (the runs of the one-pass
    ``evaluate`` of ``tests/reference_method.py``, recorded in batches of ``max_batch``), starting at ``q0_deg``
    (N, 2; None: ``sim``'s initial state): the plain metrics and the settling raw data, (N, ...)."""
    from pdnstudy.dynamics.simulate import Schedule, simulate

    q_des_deg, kp = np.asarray(q_des_deg, float), np.asarray(kp, float)
    kwargs = {k: v for k, v in sim.items() if k not in ("plant", "nominal", "horizon_s")}
    parts = []
    for lo in range(0, len(kp), max_batch):
        q = np.deg2rad(q_des_deg[lo:lo + max_batch])
        k = kp[lo:lo + max_batch]
        sched = Schedule(np.array([0]), q[None], k[None], pd_gains(k, rho)[None])
        start = started(kwargs, None if q0_deg is None else q0_deg[lo:lo + max_batch])
        res = simulate(sim["plant"], sim["nominal"], "pd", sched, t_end_s=sim["horizon_s"], record=True, **start)
        part = {name: res.metrics[name] for name in (*PLAIN, *FINAL)}
        parts.append({**part, **settling_raw(res.q_des_rad, res.q_rad, entries)})
    return {name: np.concatenate([p[name] for p in parts]) for name in parts[0]}


def metrics_at(raw: dict, b: int, entry, n_samples: int, h: float) -> dict:
    """The metrics of ``StreamingMetrics.finalize`` (same keys, same order, same bits) under settling
    definition ``entry`` = ``(band, min_step_deg)``, the ``b``-th of the sweep's bank."""
    last_out = raw["last_out"][..., b, :]
    settled = last_out < n_samples
    ts = np.where(settled, (last_out + 1) * float(h), np.nan)
    os_pct = np.maximum(raw["past_deg"], 0.0) / np.maximum(np.abs(raw["e_initial_deg"]), entry[1]) * 100.0
    return {**{k: raw[k] for k in PLAIN}, "Ts_s": ts, "settled": settled, "overshoot_pct": os_pct,
            "e_final_deg": raw["e_final_deg"], "e_initial_deg": raw["e_initial_deg"]}


def _take(raw: dict, idx) -> dict:
    return {k: v[idx] for k, v in raw.items()}


def limits_vector(limits) -> np.ndarray:
    """The criteria as one vector (overshoot %, settling s, τ1, τ2 N m, q̇1, q̇2 deg/s), as a sweep stores them."""
    return np.array([limits["overshoot_pct"], limits["settling_s"], *limits["tau_Nm"], *limits["qdot_dps"]], float)


def prefix_bounds(q_des_deg, kp, rho, sim: dict, limits, prefix_samples: int, max_batch: int = MAX_BATCH,
                  q0_deg=None):
    """Lower bounds of the peak |τ| and |q̇| from the first ``prefix_samples`` samples of each run (the same
    arithmetic as the full run's first samples, so its peaks are at least these): ``doomed`` (N,) marks the
    candidates these already put at or over a torque or velocity limit, infeasible whatever the rest of the
    run (a margin must be > 0), from any initial state (``q0_deg`` (N, 2) at rest, None: ``sim``'s).
    The torque at t = 0 is k_p q̃(0) + g(q(0)): large gains break the torque limits at once."""
    from pdnstudy.dynamics.simulate import Schedule, simulate

    kwargs = {k: v for k, v in sim.items() if k not in ("plant", "nominal", "horizon_s")}
    tau, qdot = [], []
    for lo in range(0, len(kp), max_batch):
        k = kp[lo:lo + max_batch]
        sched = Schedule(np.array([0]), np.deg2rad(q_des_deg[lo:lo + max_batch])[None], k[None],
                         pd_gains(k, rho)[None])
        start = started(kwargs, None if q0_deg is None else q0_deg[lo:lo + max_batch])
        m = simulate(sim["plant"], sim["nominal"], "pd", sched, t_end_s=prefix_samples * sim["sample_period_s"],
                     **start).metrics
        tau.append(m["tau_peak_Nm"])
        qdot.append(m["qdot_max_dps"])
    tau = np.concatenate(tau) if tau else np.empty((0, 2))
    qdot = np.concatenate(qdot) if qdot else np.empty((0, 2))
    doomed = np.any(np.abs(tau) >= np.asarray(limits["tau_Nm"], float), axis=-1)
    doomed |= np.any(qdot >= np.asarray(limits["qdot_dps"], float), axis=-1)
    return doomed, tau, qdot


def run_some(q_des_deg, kp, run, tau_bound, qdot_bound, rho, sim, entries, n_samples, max_batch, q0_deg=None) -> dict:
    """The raw metrics of the rows ``run`` simulated in full; the other rows (infeasible by their prefix bounds)
    keep the bounds as peaks (so their margins stay ≤ 0) and NaN metrics, never settled."""
    n, b = len(kp), len(entries)
    out = {k: np.full((n,) if k in SCALARS else (n, 2), np.nan) for k in (*PLAIN, *FINAL, "past_deg")}
    out["tau_peak_Nm"][:], out["qdot_max_dps"][:] = tau_bound, qdot_bound
    out["last_out"] = np.full((n, b, 2), n_samples, np.int64)
    rows = np.flatnonzero(run)
    if rows.size:
        done = simulate_candidates(q_des_deg[rows], kp[rows], rho, sim, entries, max_batch,
                                   None if q0_deg is None else q0_deg[rows])
        for k, v in done.items():
            out[k][rows] = v
    return {k: out[k] for k in RAW}


def sweep(q_des_deg, *, rho, kp1_bounds, kp2_bounds, coarse_grid, refine_grid, limits, sim: dict,
          settling_bank: dict, max_batch: int = MAX_BATCH, prefix_samples: int = PREFIX_SAMPLES, q0_deg=None) -> dict:
    """Simulate every candidate any selection of the bank can pick at the points ``q_des_deg`` (P, 2).

    ``sim``: as for that ``evaluate`` (its settling arguments are not used); ``q0_deg`` (P, 2): where
    each point's runs start (``calibration.initial_states``; None: ``sim``'s initial state). A candidate whose
    first ``prefix_samples`` already break a torque or velocity limit (``prefix_bounds``) is infeasible and
    is not simulated in full, except at the points where some banked selection finds no feasible coarse
    candidate (there the least violation ranks them all). Returns the arrays of the sweep file
    (``SWEEP_ARRAYS``): ``q_des_deg``, ``coarse_kp`` (C, 2), the coarse raw metrics ``coarse_<name>``
    (P, C, ...) and ``coarse_run`` (simulated in full), the refine blocks (``fine_point``, ``fine_cell`` (F,),
    ``fine_kp`` (F, R, 2), ``fine_<name>`` (F, R, ...), ``fine_run``), the bank (``bands``,
    ``min_step_deg``), ``limits_vec``, ``n_samples``, ``h_s``, ``simulated`` (full runs: each distinct
    candidate of a point once) and ``prefix_runs`` (short runs).
    """
    q_des_deg = np.atleast_2d(np.asarray(q_des_deg, float))
    p_ = q_des_deg.shape[0]
    entries = bank_entries(settling_bank)
    h = float(sim["sample_period_s"])
    n_samples = int(round(sim["horizon_s"] / h))
    prefix_samples = min(int(prefix_samples), n_samples)
    a, b = log_grid(kp1_bounds, coarse_grid[0]), log_grid(kp2_bounds, coarse_grid[1])
    coarse_kp = grid_pairs(a, b)
    c_ = len(coarse_kp)
    cq, ck = np.repeat(q_des_deg, c_, axis=0), np.tile(coarse_kp, (p_, 1))
    c0 = None if q0_deg is None else np.repeat(np.atleast_2d(np.asarray(q0_deg, float)), c_, axis=0)
    doomed, tau0, qdot0 = prefix_bounds(cq, ck, rho, sim, limits, prefix_samples, max_batch, c0)
    flat = run_some(cq, ck, ~doomed, tau0, qdot0, rho, sim, entries, n_samples, max_batch, c0)
    run = ~doomed
    shaped = lambda d: {k: v.reshape((p_, c_) + v.shape[1:]) for k, v in d.items()}  # noqa: E731
    kp_b = np.broadcast_to(coarse_kp, (p_, c_, 2))
    full = np.zeros(p_, bool)            # points where some banked definition has no feasible coarse candidate
    for e, entry in enumerate(entries):
        full |= ~constraint_margins(metrics_at(shaped(flat), e, entry, n_samples, h), limits)["feasible"].any(axis=1)
    rest = doomed & np.repeat(full, c_)
    if rest.any():
        more = run_some(cq, ck, rest, tau0, qdot0, rho, sim, entries, n_samples, max_batch, c0)
        flat = {k: np.where(_rows(rest, v), more[k], v) for k, v in flat.items()}
        run |= rest
    coarse = shaped(flat)
    cells = [{} for _ in range(p_)]    # per point: the coarse cells some selection of the bank picks -> objectives
    for e, entry in enumerate(entries):
        met = metrics_at(coarse, e, entry, n_samples, h)
        mar = constraint_margins(met, limits)
        for objective in OBJECTIVES:
            for p, i in enumerate(best_candidate(met, mar, limits, objective, kp_b)):
                cells[p].setdefault(int(i), set()).add(objective)
    fine_point = np.array([p for p in range(p_) for _ in sorted(cells[p])], np.int64)
    fine_cell = np.array([i for p in range(p_) for i in sorted(cells[p])], np.int64)
    fine_kp = np.array([refine_candidates(a, b, i, refine_grid) for i in fine_cell])      # (F, R, 2)
    wanted = wanted_candidates(fine_kp, [cells[p][i] for p, i in zip(fine_point, fine_cell, strict=True)])
    # a candidate already simulated at its point (a coarse one, or one of an overlapping block: the same
    # floats) is not simulated again: each trajectory's numbers do not depend on the others in its batch
    source, new = unique_candidates(fine_point, fine_kp, coarse_kp, p_)
    nq, nk = q_des_deg[new[:, 0].astype(np.int64)], new[:, 1:]
    n0 = None if q0_deg is None else np.atleast_2d(np.asarray(q0_deg, float))[new[:, 0].astype(np.int64)]
    n_doomed, n_tau, n_qdot = prefix_bounds(nq, nk, rho, sim, limits, prefix_samples, max_batch, n0)
    new_wanted = np.zeros(len(new), bool)
    fresh_rows = source >= p_ * c_
    np.logical_or.at(new_wanted, source[fresh_rows] - p_ * c_, wanted[fresh_rows])
    n_doomed |= ~new_wanted
    n_doomed &= ~full[new[:, 0].astype(np.int64)]
    fresh = run_some(nq, nk, ~n_doomed, n_tau, n_qdot, rho, sim, entries, n_samples, max_batch, n0)
    pool = {k: np.concatenate([flat[k], fresh[k]]) for k in RAW}
    fine = {k: v[source] for k, v in pool.items()}                # (F, R, ...)
    fine_run = np.concatenate([run, ~n_doomed])[source]
    return {"q_des_deg": q_des_deg, "coarse_kp": coarse_kp, **{f"coarse_{k}": v for k, v in coarse.items()},
            "coarse_run": run.reshape(p_, c_), "fine_point": fine_point, "fine_cell": fine_cell,
            "fine_kp": fine_kp, **{f"fine_{k}": v for k, v in fine.items()}, "fine_run": fine_run,
            "rho": np.asarray(rho, float), "bands": np.asarray(settling_bank["bands"], float),
            "min_step_deg": np.asarray(settling_bank["min_step_deg"], float), "limits_vec": limits_vector(limits),
            "n_samples": np.array(n_samples), "h_s": np.array(h),
            "simulated": np.array(int(run.sum()) + int((~n_doomed).sum())),
            "prefix_runs": np.array(len(ck) + len(nk))}


def wanted_candidates(fine_kp, users) -> np.ndarray:
    """Which candidates of each refine block (F, R) a selection using it can choose. A block's last candidate
    is its coarse cell's, feasible for every selection that picked the cell; where all of them score by the
    gains alone (``max_gain``, ``min_gain``: ``objective_score`` without a simulation), a candidate that
    scores strictly worse than that one for each of them is never chosen (a tie goes to the earlier index,
    so equal scores are kept). ``users``: the objectives that picked each block's cell."""
    wanted = np.ones(fine_kp.shape[:2], bool)
    for f, objectives in enumerate(users):
        if not objectives <= GAIN_ONLY:
            continue
        keep = np.zeros(fine_kp.shape[1], bool)
        for objective in objectives:
            score = objective_score(objective, None, fine_kp[f])
            keep |= score <= score[-1]
        wanted[f] = keep
    return wanted


def _rows(mask, v):
    """``mask`` (N,) broadcast against an (N, ...) array."""
    return mask.reshape((-1,) + (1,) * (v.ndim - 1))


def unique_candidates(fine_point, fine_kp, coarse_kp, n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Where each refine candidate's numbers come from: ``source`` (F, R) indexes the pool of the coarse
    runs (point-major, ``p C + c``) followed by the ``new`` runs, ``new`` (U, 3) = (point, k_p1, k_p2) of the
    candidates not simulated yet, each once (equal floats at the same point are the same run)."""
    c_ = len(coarse_kp)
    index = {(p, float(k1), float(k2)): p * c_ + c for p in range(n_points) for c, (k1, k2) in enumerate(coarse_kp)}
    new = []
    source = np.empty(fine_kp.shape[:2], np.int64)
    for f, p in enumerate(fine_point):
        for r, (k1, k2) in enumerate(fine_kp[f]):
            key = (int(p), float(k1), float(k2))
            if key not in index:
                index[key] = n_points * c_ + len(new)
                new.append(key)
            source[f, r] = index[key]
    return source, np.array(new, float).reshape(-1, 3)


def refine_candidates(a, b, i: int, refine_grid) -> np.ndarray:
    """The second pass of ``calibrate`` around coarse cell ``i`` (flat index into ``a`` × ``b``): a finer log
    grid between the cell's coarse neighbours, then the cell's own candidate, shape (R1 R2 + 1, 2)."""
    i1, i2 = np.unravel_index(i, (a.size, b.size))
    lo1, hi1 = a[max(i1 - 1, 0)], a[min(i1 + 1, a.size - 1)]
    lo2, hi2 = b[max(i2 - 1, 0)], b[min(i2 + 1, b.size - 1)]
    grid = grid_pairs(log_grid((lo1, hi1), refine_grid[0]), log_grid((lo2, hi2), refine_grid[1]))
    return np.vstack([grid, [(a[i1], b[i2])]])


def bank_index(sw: dict, band: float, min_step_deg: float) -> tuple[int, tuple[float, float]]:
    """The position of ``(band, min_step_deg)`` in the sweep's bank, or ``SweepMiss``."""
    entries = bank_entries({"bands": sw["bands"].tolist(), "min_step_deg": sw["min_step_deg"].tolist()})
    want = (float(band), float(min_step_deg))
    if want not in entries:
        raise SweepMiss(f"settling definition band {want[0]:g}, min step {want[1]:g} deg is not in the sweep's "
                        f"calibration.settling_bank {entries}: add it there")
    return entries.index(want), want


def _raw(sw: dict, prefix: str) -> dict:
    n = len(prefix)
    return {k[n:]: sw[k] for k in sw if k.startswith(prefix) and k[n:] in RAW}


def select(sw: dict, *, objective: str, settling_band: float, settling_min_step_deg: float, limits) -> dict:
    """What the one-pass ``calibrate`` (``tests/reference_method.py``) returns for these selection settings,
    from the sweep ``sw`` alone: ``kp``, ``kv``, the metrics and margins of the chosen gains and ``feasible``,
    (P, ...) arrays."""
    if objective not in OBJECTIVES:
        raise ValueError(f"unknown calibration objective {objective!r}; expected one of {OBJECTIVES}")
    if not np.array_equal(limits_vector(limits), sw["limits_vec"]):
        raise SweepMiss(f"criteria {limits_vector(limits).tolist()} are not the sweep's {sw['limits_vec'].tolist()} "
                        f"(calibration.limits is in the sweep's key)")
    e, entry = bank_index(sw, settling_band, settling_min_step_deg)
    n_samples, h = int(sw["n_samples"]), float(sw["h_s"])
    coarse = metrics_at(_raw(sw, "coarse_"), e, entry, n_samples, h)
    p_, c_ = coarse["L2_deg"].shape
    kp_c = np.broadcast_to(sw["coarse_kp"], (p_, c_, 2))
    i = best_candidate(coarse, constraint_margins(coarse, limits), limits, objective, kp_c)
    block = {(int(p), int(c)): f for f, (p, c) in enumerate(zip(sw["fine_point"], sw["fine_cell"], strict=True))}
    missing = [p for p in range(p_) if (p, int(i[p])) not in block]
    if missing:
        raise SweepMiss(f"the sweep has no refine block around the coarse choice at point(s) {missing[:5]} "
                        f"(criteria other than the sweep's calibration.limits?)")
    rows = np.array([block[(p, int(i[p]))] for p in range(p_)])
    fine_raw = _take(_raw(sw, "fine_"), rows)
    fine = metrics_at(fine_raw, e, entry, n_samples, h)
    fine_kp = sw["fine_kp"][rows]
    mar = constraint_margins(fine, limits)
    j = best_candidate(fine, mar, limits, objective, fine_kp)
    if not sw["fine_run"][rows, j].all():   # cannot happen: a pruned candidate is infeasible and never chosen
        raise SweepMiss("the chosen candidate of some point was not simulated in full")
    pick = lambda d: {k: v[np.arange(p_), j] for k, v in d.items()}  # noqa: E731
    kp = fine_kp[np.arange(p_), j]
    return {"kp": kp, "kv": pd_gains(kp, sw["rho"]), **pick(fine), **pick(mar)}


