"""grainlab compare, part 2: the numbers (docs/compare.md).

Shear curves, the errors against the reference, the cost of each variant and the Pareto
front of (cost, error).
"""
import numpy as np

from grainlab_plot import macro, shear_rows

GRID_POINTS = 201  # the common axial-strain grid: evenly spaced, both ends included


# ------------------------------------------------------------------------ curves

def shear_curve(run, column):
    """(axial strain, column) over the shear stage (the last stage_index), finite rows
    only, sorted by strain; None without the column."""
    mask = shear_rows(run, False)
    if mask is None:
        return None
    ea, y = macro(run, "axial_strain", mask), macro(run, column, mask)
    if ea is None or y is None:
        return None
    ok = np.isfinite(ea) & np.isfinite(y)
    order = np.argsort(ea[ok], kind="stable")
    return ea[ok][order], y[ok][order]


def shear_start_time(run):
    mask = shear_rows(run, False)
    t = macro(run, "time", mask) if mask is not None else None
    return float(np.nanmin(t)) if t is not None and len(t) else None


def fabric_curve(run, column):
    """(axial strain, a_d column) of /series/fabric over the shear (rows from the shear's
    first macro time on, when both groups have time), or None."""
    fab = run.series.get("fabric")
    if not fab or "axial_strain" not in fab or column not in fab:
        return None
    ea, y = fab["axial_strain"], fab[column]
    t0 = shear_start_time(run)
    keep = np.isfinite(ea) & np.isfinite(y)
    if t0 is not None and "time" in fab:
        keep &= fab["time"] >= t0 * (1 - 1e-12)
    return ea[keep], y[keep]


# ------------------------------------------------------------------------ errors

def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def errors(run, ref):
    """Relative errors of run's shear curves against ref's (docs/compare.md), or a dict
    with only "note" when they cannot be compared."""
    cq, rq = shear_curve(run, "q"), shear_curve(ref, "q")
    if cq is None or rq is None or len(cq[0]) < 2 or len(rq[0]) < 2:
        return {"note": "no q over the shear"}
    lo, hi = max(cq[0][0], rq[0][0]), min(cq[0][-1], rq[0][-1])
    if not hi > lo:
        return {"note": "the shear strain ranges do not overlap"}
    grid = np.linspace(lo, hi, GRID_POINTS)
    q, qr = np.interp(grid, *cq), np.interp(grid, *rq)
    out = {"strain_lo": float(lo), "strain_hi": float(hi), "grid_points": GRID_POINTS}
    scale = float(np.max(np.abs(qr)))
    if scale > 0:
        out["err_q"] = _rms(q - qr) / scale
    peak, peak_r = peak_in(cq, lo, hi), peak_in(rq, lo, hi)
    if peak_r:
        out.update(peak_q=peak, peak_q_ref=peak_r, err_peak_q=abs(peak - peak_r) / abs(peak_r))
    cu, ru = shear_curve(run, "u"), shear_curve(ref, "u")
    if ru is not None and cu is not None and len(cu[0]) >= 2 and len(ru[0]) >= 2:
        u, ur = np.interp(grid, *cu), np.interp(grid, *ru)
        u_scale = float(np.max(np.abs(ur)))
        if u_scale > 0:
            out["err_u"] = _rms(u - ur) / u_scale
        else:
            out["note_u"] = "the reference's u is 0 (drained): err_u skipped"
    else:
        out["note_u"] = "no u column: err_u skipped"
    present = [out[k] for k in ("err_q", "err_u", "err_peak_q") if k in out]
    if present:
        out["err"] = max(present)
    return out


def peak_in(curve, lo, hi):
    """Largest q of a curve over [lo, hi], the curve being the linear interpolation of its
    samples: the max of its samples inside and its values at both ends."""
    ea, q = curve
    inside = (ea > lo) & (ea < hi)
    ends = np.interp([lo, hi], ea, q)
    return float(max(np.max(ends), np.max(q[inside]) if inside.any() else -np.inf))


# ------------------------------------------------------------------------ cost

def _stages(run):
    s = run.series.get("stages") if run is not None else None
    return s if s and "stage_index" in s and len(s["stage_index"]) else None


def last_stage(run):
    """The last stage_index of /series/macro (the shear), or None."""
    st = (run.series.get("macro") or {}).get("stage_index") if run is not None else None
    return float(np.nanmax(st)) if st is not None and len(st) else None


def shear_stage_rows(run, shear):
    """Rows of /series/stages of stage `shear` (the reference's shear stage_index; None:
    this run's own last macro stage, else the last stage listed); several rows when resumed
    processes each wrote one. All False when the run never ended that stage."""
    idx = _stages(run)["stage_index"]
    if shear is None:
        shear = last_stage(run)
    return idx == (shear if shear is not None else idx[-1])


def _col_sum(st, name, rows=None):
    if name not in st:
        return None
    v = st[name] if rows is None else st[name][rows]
    return float(np.nansum(v))


def cost(variant, shear=None):
    """Wall time, time per step and per particle-step, fluid share, peak memory
    (docs/compare.md); each value None when the files do not hold it."""
    run, status = variant.run, variant.status or {}
    c = {"source": None, "wall_time": None, "time_per_step": None, "time_per_particle_step": None,
         "fluid_share": None, "fluid_wall_columns": None, "fluid_share_columns": None,
         "fluid_columns_over_fluid_time": None,
         "peak_rss": None}
    st = _stages(run)
    if st is not None and "wall_time" in st:
        c["source"] = "/series/stages"
        c["wall_time"] = _col_sum(st, "wall_time")
        rows = shear_stage_rows(run, shear)
        loop, steps = _col_sum(st, "loop_time", rows), _col_sum(st, "stage_steps", rows)
        if loop is not None and steps:
            c["time_per_step"] = loop / steps
            parts = st["particles"][rows] if "particles" in st else None
            if parts is not None and len(parts) and parts[-1] > 0:
                c["time_per_particle_step"] = c["time_per_step"] / float(parts[-1])
        fluid = _col_sum(st, "fluid_time", rows)
        if fluid is not None and loop:
            c["fluid_share"] = fluid / loop
        cols = fluid_wall_columns(run, rows) if rows.any() else None
        if cols is not None:
            c["fluid_wall_columns"] = cols
            if loop:
                c["fluid_share_columns"] = cols / loop
            if fluid:
                c["fluid_columns_over_fluid_time"] = cols / fluid  # ~1: the two clocks agree
        if "peak_rss" in st:
            c["peak_rss"] = float(np.nanmax(st["peak_rss"]))
    if c["wall_time"] is None and status.get("wall_seconds") is not None:
        c["source"] = "status.json"
        c["wall_time"] = float(status["wall_seconds"])
    if c["peak_rss"] is None and status.get("max_rss_bytes") is not None:
        c["peak_rss"] = float(status["max_rss_bytes"])
    return c


def fluid_wall_columns(run, rows):
    """Seconds in the field solvers' couplings over the shear stage: the sum of
    wall_gather + wall_solve + wall_apply of every /series/fluid_<id> row whose step lies
    in the shear stage (after the previous stage's end step)."""
    st = _stages(run)
    total, found = 0.0, False
    end = float(np.max(st["step"][rows])) if "step" in st else np.inf
    before = st["step"][st["stage_index"] < float(np.min(st["stage_index"][rows]))] if "step" in st else []
    start = float(np.max(before)) if len(before) else -np.inf
    for g, cols in run.series.items():
        if not g.startswith("fluid_") or not all(k in cols for k in ("wall_gather", "wall_solve", "wall_apply")):
            continue
        keep = np.ones(len(cols["wall_solve"]), dtype=bool)
        if "step" in cols:
            keep = (cols["step"] > start) & (cols["step"] <= end)
        total += float(np.nansum(cols["wall_gather"][keep] + cols["wall_solve"][keep]
                                 + cols["wall_apply"][keep]))
        found = True
    return total if found else None


# ------------------------------------------------------------------------ Pareto

def pareto_front(points):
    """Indices of the non-dominated points of [(cost, error)], both to be small: a point
    is dominated when another is no worse in both and better in one."""
    front = []
    for i, (ci, ei) in enumerate(points):
        dominated = any((cj <= ci and ej <= ei) and (cj < ci or ej < ei)
                        for j, (cj, ej) in enumerate(points) if j != i)
        if not dominated:
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])
