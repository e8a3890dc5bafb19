"""The calibration in two stages: simulate once (the sweep), select cheaply (Section 4.1).

:func:`pdnstudy.calibration.calibrate` simulates the candidates and picks among them in one call,
so a reading that changes only how the pick is made (the objective, the settling definition of
docs/interpretations.md §8) re-simulated the same trajectories. Here the two are apart:

* :func:`sweep` simulates, at every workspace point, the coarse grid of ``calibrate`` and, around
  every coarse cell that any selection of the bank could pick, that cell's refine grid (in the
  order ``calibrate`` builds it). The bank is every objective of
  :data:`pdnstudy.calibration.OBJECTIVES` under every settling definition of ``settling_bank``
  (``bands`` × ``min_step_deg``) with the configured criteria ``limits``. It keeps, per candidate,
  the metrics that do not depend on the settling definition and, per definition of the bank, the
  last sample outside the band (the settling time of eq. (19)'s runs) and the excursion past the
  set-point (the overshoot), so every metric of :class:`pdnstudy.metrics.StreamingMetrics` can be
  rebuilt bit for bit under any definition of the bank.
* :func:`select` rebuilds the metrics of one settling definition, scores them with one objective
  and the criteria, and returns what ``calibrate`` returns for that configuration, bit for bit
  (the same candidates in the same order, the same simulated numbers, the same choice); it runs no
  simulation and costs milliseconds.

A definition outside the bank, or criteria whose coarse choice has no refine block in the sweep,
raise :class:`SweepMiss` (one line naming what is missing).
"""

from __future__ import annotations

import itertools

import numpy as np

from .calibration import OBJECTIVES, _best, _pairs, log_grid
from .controllers import pd_gains
from .metrics import RAD2DEG, constraint_margins

#: Metrics that do not depend on the settling definition, in ``StreamingMetrics.finalize``'s order.
PLAIN = ("L2_deg", "ISE_deg2s", "ISE_over_T_deg2", "energy_J", "tau_peak_Nm", "tau_final_Nm", "qdot_max_dps")
FINAL = ("e_final_deg", "e_initial_deg")
MAX_BATCH = 2048  # trajectories per recorded simulate call (the series of one call: ~130 kB per trajectory)


RAW = (*PLAIN, *FINAL, "last_out", "past_deg")
#: The arrays of a sweep file (``sweep``'s result).
SWEEP_ARRAYS = ("q_des_deg", "coarse_kp", *(f"coarse_{k}" for k in RAW), "fine_point", "fine_cell", "fine_kp",
                *(f"fine_{k}" for k in RAW), "rho", "bands", "min_step_deg", "n_samples", "h_s", "simulated")
SHARED = ("coarse_kp", "rho", "bands", "min_step_deg", "n_samples", "h_s")   # equal in every chunk


class SweepMiss(ValueError):
    """The sweep does not hold what a selection needs (a one-line message)."""

    one_line = True


def sweep_sim(cfg: dict) -> dict:
    """The ``sim`` argument of :func:`sweep` from the sweep's config entries (``keys.STAGES``): the nominal
    plant as plant and model, the calibration horizon, ``config.sim_kwargs`` (its settling arguments, which
    the sweep does not use, set to the bank's first definition)."""
    from .config import nominal_coefficients, sim_kwargs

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
        if name == "simulated":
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
    last_out = np.empty((e.shape[1], len(entries), 2), np.int64)
    for b, (band, min_step) in enumerate(entries):
        outside = abs_e > band * np.maximum(abs_e[0], min_step)
        last = k_last - np.argmax(outside[::-1], axis=0)
        last_out[:, b] = np.where(outside.any(axis=0), last, -1)
    sign0 = np.sign(e[0])
    neg_sign0, past = -sign0, -e[0] * sign0
    for k in range(1, k_last + 1):      # sample by sample, as the streaming maximum (signed zeros included)
        np.maximum(past, e[k] * neg_sign0, out=past)
    return {"last_out": last_out, "past_deg": past}


def simulate_candidates(q_des_deg, kp, rho, sim: dict, entries, max_batch: int = MAX_BATCH) -> dict:
    """Simulate PD regulation at ``q_des_deg`` (N, 2) with gains ``kp`` (N, 2) (``calibration.evaluate``'s
    runs, recorded in batches of ``max_batch``): the plain metrics and the settling raw data, (N, ...)."""
    from .simulate import Schedule, simulate

    q_des_deg, kp = np.asarray(q_des_deg, float), np.asarray(kp, float)
    kwargs = {k: v for k, v in sim.items() if k not in ("plant", "nominal", "horizon_s")}
    parts = []
    for lo in range(0, len(kp), max_batch):
        q = np.deg2rad(q_des_deg[lo:lo + max_batch])
        k = kp[lo:lo + max_batch]
        sched = Schedule(np.array([0]), q[None], k[None], pd_gains(k, rho)[None])
        res = simulate(sim["plant"], sim["nominal"], "pd", sched, t_end_s=sim["horizon_s"], record=True, **kwargs)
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


def sweep(q_des_deg, *, rho, kp1_bounds, kp2_bounds, coarse_grid, refine_grid, limits, sim: dict,
          settling_bank: dict, max_batch: int = MAX_BATCH) -> dict:
    """Simulate every candidate any selection of the bank can visit at the points ``q_des_deg`` (P, 2).

    ``sim``: as for ``calibration.evaluate`` (its settling arguments are not used). Returns the arrays of
    the sweep file: ``q_des_deg``, ``coarse_kp`` (C, 2), the coarse raw metrics ``coarse_<name>``
    (P, C, ...), the refine blocks (``fine_point``, ``fine_cell`` (F,), ``fine_kp`` (F, R, 2) and
    ``fine_<name>`` (F, R, ...)), the bank (``bands``, ``min_step_deg``), ``n_samples``, ``h_s`` and
    ``simulated`` (trajectories run).
    """
    q_des_deg = np.atleast_2d(np.asarray(q_des_deg, float))
    p_ = q_des_deg.shape[0]
    entries = bank_entries(settling_bank)
    h = float(sim["sample_period_s"])
    n_samples = int(round(sim["horizon_s"] / h))
    a, b = log_grid(kp1_bounds, coarse_grid[0]), log_grid(kp2_bounds, coarse_grid[1])
    coarse_kp = _pairs(a, b)
    c_ = len(coarse_kp)
    flat = simulate_candidates(np.repeat(q_des_deg, c_, axis=0), np.tile(coarse_kp, (p_, 1)), rho, sim, entries,
                               max_batch)
    coarse = {k: v.reshape((p_, c_) + v.shape[1:]) for k, v in flat.items()}
    kp_b = np.broadcast_to(coarse_kp, (p_, c_, 2))
    cells = [set() for _ in range(p_)]    # the coarse cells some selection of the bank picks, per point
    for e, entry in enumerate(entries):
        met = metrics_at(coarse, e, entry, n_samples, h)
        mar = constraint_margins(met, limits)
        for objective in OBJECTIVES:
            for p, i in enumerate(_best(met, mar, limits, objective, kp_b)):
                cells[p].add(int(i))
    fine_point, fine_cell, fine_kp = [], [], []
    for p in range(p_):
        for i in sorted(cells[p]):
            fine_point.append(p)
            fine_cell.append(i)
            fine_kp.append(refine_candidates(a, b, i, refine_grid))
    fine_kp = np.array(fine_kp)                                   # (F, R, 2)
    f_, r_ = fine_kp.shape[:2]
    # the kept coarse candidate (last of each block) is simulated again, as calibrate does: the same bits
    qd = np.repeat(q_des_deg[np.array(fine_point)], r_, axis=0)
    flat = simulate_candidates(qd, fine_kp.reshape(-1, 2), rho, sim, entries, max_batch)
    fine = {k: v.reshape((f_, r_) + v.shape[1:]) for k, v in flat.items()}
    return {"q_des_deg": q_des_deg, "coarse_kp": coarse_kp, **{f"coarse_{k}": v for k, v in coarse.items()},
            "fine_point": np.array(fine_point, np.int64), "fine_cell": np.array(fine_cell, np.int64),
            "fine_kp": fine_kp, **{f"fine_{k}": v for k, v in fine.items()},
            "rho": np.asarray(rho, float),
            "bands": np.asarray(settling_bank["bands"], float),
            "min_step_deg": np.asarray(settling_bank["min_step_deg"], float),
            "n_samples": np.array(n_samples), "h_s": np.array(h), "simulated": np.array(p_ * c_ + f_ * r_)}


def refine_candidates(a, b, i: int, refine_grid) -> np.ndarray:
    """The second pass of ``calibrate`` around coarse cell ``i`` (flat index into ``a`` × ``b``): a finer log
    grid between the cell's coarse neighbours, then the cell's own candidate, shape (R1 R2 + 1, 2)."""
    i1, i2 = np.unravel_index(i, (a.size, b.size))
    lo1, hi1 = a[max(i1 - 1, 0)], a[min(i1 + 1, a.size - 1)]
    lo2, hi2 = b[max(i2 - 1, 0)], b[min(i2 + 1, b.size - 1)]
    grid = _pairs(log_grid((lo1, hi1), refine_grid[0]), log_grid((lo2, hi2), refine_grid[1]))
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
    return {k[n:]: v for k, v in sw.items() if k.startswith(prefix) and k[n:] not in ("kp", "point", "cell")}


def select(sw: dict, *, objective: str, settling_band: float, settling_min_step_deg: float, limits) -> dict:
    """What ``calibration.calibrate`` returns for these selection settings, from the sweep ``sw`` alone:
    ``kp``, ``kv``, the metrics and margins of the chosen gains and ``feasible``, (P, ...) arrays."""
    if objective not in OBJECTIVES:
        raise ValueError(f"unknown calibration objective {objective!r}; expected one of {OBJECTIVES}")
    e, entry = bank_index(sw, settling_band, settling_min_step_deg)
    n_samples, h = int(sw["n_samples"]), float(sw["h_s"])
    coarse = metrics_at(_raw(sw, "coarse_"), e, entry, n_samples, h)
    p_, c_ = coarse["L2_deg"].shape
    kp_c = np.broadcast_to(sw["coarse_kp"], (p_, c_, 2))
    i = _best(coarse, constraint_margins(coarse, limits), limits, objective, kp_c)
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
    j = _best(fine, mar, limits, objective, fine_kp)
    pick = lambda d: {k: v[np.arange(p_), j] for k, v in d.items()}  # noqa: E731
    kp = fine_kp[np.arange(p_), j]
    return {"kp": kp, "kv": pd_gains(kp, sw["rho"]), **pick(fine), **pick(mar)}


