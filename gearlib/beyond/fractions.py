"""Basin fractions along a parameter: which state a gear pair lands in, and how likely, as the parameter
changes (``fractions``; ``basins.fractions`` is the same function).

At every value of the parameter the same ``samples`` initial states, drawn once uniformly from ``box`` with
``numpy.random.default_rng(seed)`` (common random numbers: a fraction's change along the parameter is not
sampling noise), are mapped to attractors with early stopping (``attractors``):

1. **probes** run first with the convergence and recurrence rules alone: the rest state (X, X') = (0, 0),
   one point of each attractor of the previous value (a seed, as in Attractors.jl's
   ``AttractorSeedContinueMatch``), the stable orbits of the given continued branches at this value
   (``branches``: an attractor of a small basin is then found where the branch has it) and the first
   PROBE_SAMPLES samples; their attractors are the known ones of
2. **the samples**, each run until it is near a known attractor, has converged or recurred (a new
   attractor), at most ``transient`` periods (then ``periods`` recorded);
3. all are grouped by their Poincare sets (``attractors.group``), and each attractor is described from one
   member (``attractors.describe``: label by ``analysis.decide`` with its Lyapunov exponent, impact state).

The fraction of an attractor is the share of the samples that reach it (probes and seeds do not count: in
Attractors.jl the seeds count, which biases the fractions towards the previous attractors), with the
binomial standard error sqrt(f (1 - f) / samples). An attractor found only by a probe has fraction 0: its
basin is below the resolution of the samples (with N samples, a basin of f has no sample with probability
(1 - f)^N: below 3/N at 95 %). The attractors of neighbouring values are matched (``matching``: by the
continued orbit, the seed, the distance of their Poincare sets), so one attractor keeps one id along the
sweep, and births and deaths are events.

The values run in order (``executor.run`` with ``order="forward"``: each value needs the attractors of the
one before), in chunks of consecutive values, with a store (resume), Ctrl-C (the values finished so far),
Dask and progress as every long run (docs/runs.md). Each value's result depends only on the inputs and the
previous value's attractors, so it is bit-identical whatever the chunks, the batch or the thread count.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..analysis import MOTION_KINDS, impact_names, motion_label
from ..engine.accuracy import solver_steps, steps_for_tol
from ..engine.points import Points
from ..engine.settings import STEPS_PER_PERIOD
from ..kernels import DIVERGENCE_LIMIT
from ..model.params import FLOAT_FIELDS, Params
from ..runs import executor as _executor
from ..runs.sweeps import accuracy_attrs, cost_per_point, params_attrs
from .._validate import choice, integer, number, numbers
from .attractors import (Known, _probed, _set_of, _state_sets, _unsettled, describe, group, _merge_same, recheck,
                         same_orbits, settle)
from .matching import match
from .settings import BASIN_PERIODS, BASIN_TRANSIENT, FRACTION_FIELDS, FRACTION_SAMPLES

#: Attractors kept per value (samples reaching more are marked -2: none of the kept ones).
MAX_ATTRACTORS = 16
#: Samples that also run as probes (their attractors known before the other samples run).
PROBE_SAMPLES = 8
#: Cost of a value per state, in plain mesh periods of a large batch (chunk sizes and progress only): the
#: 61-value x 200-sample light-load diagram took 19 s on the 2 shared cores, 0.31 s a value, ~2000 such
#: periods per state (its ~120 periods run in small, shrinking batches, the checks, records and exponents).
COST_PERIODS = 2000


def sample_states(box, samples: int, seed: int = 0) -> tuple:
    """``samples`` initial states uniform in a box, drawn by ``numpy.random.default_rng(seed)`` (x0 first, then v0).

    Parameters
    ----------
    box : tuple
        ((X lo, X hi), (X' lo, X' hi)), lo < hi.
    samples : int
        The number of states.
    seed : int, default 0
        The seed of the generator.

    Returns
    -------
    x0, v0 : ndarray of shape (samples,)
        The states.

    Raises
    ------
    ValueError
        For a malformed or empty box, or a bad seed.
    """
    try:
        (xa, xb), (va, vb) = ((float(a), float(b)) for a, b in box)
    except (TypeError, ValueError):
        raise ValueError(f"box={box!r} must be ((X lo, X hi), (V lo, V hi)) of numbers") from None
    for nm, lo, hi in (("box X", xa, xb), ("box V", va, vb)):
        number(f"{nm} lo", lo, -DIVERGENCE_LIMIT, DIVERGENCE_LIMIT, lo_open=True, hi_open=True)
        number(f"{nm} hi", hi, -DIVERGENCE_LIMIT, DIVERGENCE_LIMIT, lo_open=True, hi_open=True)
        if not hi > lo:
            raise ValueError(f"{nm}=({lo}, {hi}) is empty, allowed: lo < hi")
    rng = np.random.default_rng(integer("seed", seed, 0, 2**63 - 1))
    return rng.uniform(xa, xb, samples), rng.uniform(va, vb, samples)


def _branch_seeds(branches, name, values) -> tuple:
    """The stable orbit points of the continued branches at every value, and the branch of each.

    ``branches`` (``continuation.Branch``, continued in ``name``) there, linearly interpolated between the two
    solutions of a stable stretch that bracket the value (a branch that folds can pass a value more than
    once), NaN-padded: (X (P, B), V (P, B), ids (P, B)), ``ids`` the index of the branch in ``branches`` (-1).
    """
    values = np.asarray(values, float)
    per = [[] for _ in values]
    for bi, br in enumerate(branches or ()):
        if br.name != name:
            raise ValueError(f"branches[{bi}] is continued in {br.name!r}, not in {name!r}")
        lam, st, ok = br.values, br.states, br.stable
        for j in range(len(br) - 1):
            if not (ok[j] and ok[j + 1]) or lam[j] == lam[j + 1]:
                continue
            lo, hi = sorted((lam[j], lam[j + 1]))
            for i in np.flatnonzero((values >= lo) & (values <= hi)):
                w = (values[i] - lam[j]) / (lam[j + 1] - lam[j])
                per[i].append((*(st[j] + w * (st[j + 1] - st[j])), bi))
    B = max([len(p) for p in per] + [0])
    X = np.full((len(values), B), np.nan)
    V = np.full((len(values), B), np.nan)
    ids = np.full((len(values), B), -1, np.int64)
    for i, p in enumerate(per):
        for j, (x, v, b) in enumerate(p):
            X[i, j], V[i, j], ids[i, j] = x, v, b
    return X, V, ids


def _outputs(samples, periods, tol=None):
    A, R = MAX_ATTRACTORS, int(periods)
    extra = {} if tol is None else {"steps_per_period": ((), np.int64, 0), "error_estimate": ((), np.float64, np.nan)}
    return {**extra, "n_attractors": ((), np.int64, -1), "assigned": ((samples,), np.int64, -3),
            "stopped": ((samples,), np.int64, -1), "reason": ((samples,), np.int64, -1),
            "integrated": ((), np.int64, 0), "rest": ((), np.int64, -3),
            "kind": ((A,), np.int64, -1), "period": ((A,), np.int64, 0), "impact": ((A,), np.int64, -1),
            "lle": ((A,), np.float64, np.nan), "point": ((A, 2), np.float64, np.nan),
            "set_X": ((A, R), np.float64, np.nan), "set_V": ((A, R), np.float64, np.nan),
            "set_period": ((A,), np.int64, 0), "count": ((A,), np.int64, 0), "seeds": ((A,), np.int64, 0),
            "branch": ((A,), np.int64, -1)}


def _one_value(base, name, value, seeds, bX, bV, bid, x0, v0, transient, periods, steps_per_period,
               tol=None) -> dict:
    """The attractors and fractions at one value (the steps of the module docstring); with ``tol`` the value
    runs at one step count, the largest ``engine.accuracy.steps_for_tol`` picks for its probe states (the rest
    state, the seeds and the first PROBE_SAMPLES samples), as ``basins`` does for its grid."""
    A, N = MAX_ATTRACTORS, len(x0)
    bok = np.isfinite(bX) & np.isfinite(bV)
    bX, bV, bid = bX[bok], bV[bok], bid[bok]
    px = np.concatenate([[0.0], seeds[:, 0], bX, x0[:PROBE_SAMPLES]])
    pv = np.concatenate([[0.0], seeds[:, 1], bV, v0[:PROBE_SAMPLES]])
    n_pr = px.size

    def at(m):
        return Points.of(base, **{name: np.full(m, value)})

    chosen = None
    if tol is not None:
        chosen = steps_for_tol(at(n_pr), px, pv, tol)
        steps_per_period = int(chosen["steps_per_period"].max())
    r0, i0, g0, integrated0 = _probed(at(n_pr), px, pv, transient, periods, steps_per_period)
    known = Known.of(g0)
    r1 = settle(at(N), x0, v0, known, budget=transient, periods=periods, steps_per_period=steps_per_period)
    s1, p1, near1 = _state_sets(r1)
    fin = np.concatenate([r0["final"], r1["final"]])
    index, g = group([None] * n_pr + s1, [0] * n_pr + p1, np.concatenate([i0, near1]), known)
    index, g, extra1 = recheck(at(n_pr + N), index, g, fin, np.concatenate([_unsettled(r0), _unsettled(r1)]),
                               steps_per_period=steps_per_period)
    K = min(len(g), A)
    firsts = [g.first[k] for k in range(K)]          # every attractor has a member (a probe or a sample)
    d = describe(at(K), fin[firsts, 0], fin[firsts, 1], periods=periods, steps_per_period=steps_per_period)
    target = np.arange(len(g))
    target[:K] = same_orbits(d, g.scale)             # one orbit found twice: into the first, renumbered
    index, kept = _merge_same(target, index)
    keep = [int(j) for j in kept if j < K]
    d = {key: (v[keep] if isinstance(v, np.ndarray) else v) for key, v in d.items()}
    n_att, K = kept.size, len(keep)
    out = {k: np.full(shape if shape else (), fill, dt) for k, (shape, dt, fill) in _outputs(N, periods, tol).items()}
    if chosen is not None:
        e = chosen["error_estimate"]
        out["steps_per_period"] = steps_per_period
        out["error_estimate"] = float(e[np.isfinite(e)].max()) if np.isfinite(e).any() else np.inf
    for k in range(K):
        rec = np.column_stack([d["record_X"][k], d["record_V"][k]])
        p, s = _set_of(rec)
        out["kind"][k], out["period"][k], out["impact"][k] = d["kind"][k], d["period"][k], d["impact"][k]
        out["lle"][k] = d["lle"][k]
        out["point"][k] = rec[-1]
        out["set_X"][k, :len(s)], out["set_V"][k, :len(s)] = s[:, 0], s[:, 1]
        out["set_period"][k] = p
    assigned = index[n_pr:].copy()
    assigned[assigned >= K] = -2                      # beyond the MAX_ATTRACTORS kept
    out["assigned"] = assigned
    out["count"] = np.bincount(assigned[assigned >= 0], minlength=A)[:A]
    out["rest"] = index[0] if index[0] < K else -2
    for j in range(len(seeds)):
        k = index[1 + j]
        if 0 <= k < K:
            out["seeds"][k] |= 1 << j
    for j in range(bX.size):
        k = index[1 + len(seeds) + j]
        if 0 <= k < K and out["branch"][k] < 0:
            out["branch"][k] = bid[j]
    out["n_attractors"] = n_att
    out["stopped"], out["reason"] = r1["stopped"], r1["reason"]
    out["integrated"] = int(integrated0 + r1["integrated"].sum() + d["integrated"] + extra1)
    return out


def _next_seeds(point, n):
    """The seeds the next value starts from: one point of each attractor kept at this value."""
    pts = np.asarray(point)[:min(int(n), MAX_ATTRACTORS)] if n > 0 else np.zeros((0, 2))
    return pts[np.all(np.isfinite(pts), axis=1)] if len(pts) else np.zeros((0, 2))


def _fractions_chunk(points, state, *, name, x0, v0, transient, periods, steps_per_period, branch_X, branch_V,
                     branch_id, tol=None):
    """Consecutive values of a fraction diagram (``executor.run``, order "forward"): each value from the seeds
    of the one before (``state``: the first value's seeds)."""
    seeds = np.asarray(state, float).reshape(-1, 2)
    rows = []
    for i in range(len(points)):
        value = float(points.field(name)[i])
        row = _one_value(points.base, name, value, seeds, branch_X[i], branch_V[i], branch_id[i], x0, v0,
                         transient, periods, steps_per_period, tol)
        rows.append(row)
        seeds = _next_seeds(row["point"], row["n_attractors"])
    return {k: np.stack([r[k] for r in rows]) for k in rows[0]}


def _carry(res, **kwargs):
    """The seeds of the value after a chunk: its last value's attractors."""
    return _next_seeds(res["point"][-1], res["n_attractors"][-1])


def fractions(params: Params, name: str, values, samples: int = FRACTION_SAMPLES, box=((-3.0, 3.0), (-3.0, 3.0)),
              seed: int = 0, *, transient: int = BASIN_TRANSIENT, periods: int = BASIN_PERIODS,
              steps_per_period: int | None = None, branches=None, store=None, scheduler=None, chunk=None,
              progress=None, tol=None) -> xr.Dataset:
    """The basin fractions of the attractors along a parameter, matched from value to value.

    Along ``name`` = ``values``, the other parameters from ``params``: at every value the same ``samples``
    initial states uniform in ``box`` (``sample_states(box, samples, seed)``: common random numbers) mapped to
    attractors with early stopping (module docstring; as Attractors.jl's ``basins_fractions`` and
    ``global_continuation`` [1]_), the attractors matched along the values (``matching``). The values run in
    order, in chunks, with a store, Ctrl-C, Dask and progress as every long run (docs/runs.md).

    Parameters
    ----------
    params : Params
        The other parameters.
    name : str
        The parameter, one of ``FRACTION_FIELDS``.
    values : array_like
        Its values (at least one).
    samples : int, default 200
        Initial states per value (``beyond.settings.FRACTION_SAMPLES``).
    box : tuple, default ((-3.0, 3.0), (-3.0, 3.0))
        ((X lo, X hi), (X' lo, X' hi)) of the states.
    seed : int, default 0
        The seed of the states.
    transient : int, default 1000
        The most periods a state runs before it records ``periods`` Poincare points
        (``beyond.settings.BASIN_TRANSIENT``).
    periods : int, default 200
        Poincare points recorded (``beyond.settings.BASIN_PERIODS``).
    steps_per_period : int, optional
        RK4 steps per mesh period (default 256, ``STEPS_PER_PERIOD``; not with ``tol``).
    branches : list of continuation.Branch, optional
        Branches continued in ``name`` whose stable orbits seed every value and link the attractors they
        reach.
    store : path, optional
        A checkpoint store (resume).
    scheduler : dask.distributed.Client or str, optional
        Dask workers.
    chunk : int, optional
        Values per chunk.
    progress : bool, optional
        As in ``sweeps.sweep``.
    tol : float, optional
        Instead of ``steps_per_period`` (not both): every value runs at one step count, the largest that
        ``engine.accuracy.steps_for_tol`` picks for its probe states (a final-state error of at most ``tol``
        relative to the orbit's size); the variables ``steps_per_period`` and ``error_estimate`` (the largest
        finite estimate of the probes at that count) on ``name`` and the attributes ``tol``, ``tol_steps``,
        ``error_estimate_max`` say so, as in ``sweeps.sweep``.

    Returns
    -------
    xarray.Dataset
        On dims (``name``, ``attractor``) (the attractor's global id): ``fraction`` (NaN where the attractor
        does not exist), ``stderr`` (binomial, sqrt(f (1 - f) / samples)), ``count``, ``exists``, ``label``
        ("P1", "chaos", ...; "" where absent), ``period`` (0 unless periodic), ``impact`` ("none",
        "single-sided", "double-sided"), ``lle`` (the largest Lyapunov exponent, per unit tau), ``point_X``,
        ``point_V`` (a Poincare point of the attractor), ``branch`` (the index in ``branches`` of the branch
        whose stable orbit reached it, -1); on ``name``: ``from_rest`` (the id the rest state (0, 0) reaches;
        -1 diverged), ``n_attractors``, ``integrated`` (mesh periods integrated at the value); on (``name``,
        ``sample``): ``reached`` (the id each sample reaches; -1 diverged, -2 none of the MAX_ATTRACTORS
        kept), ``stopped`` (the periods it ran before it stopped); on ``sample``: ``x0``, ``v0``; on
        ``event``: ``event_kind`` ("birth", "death"), ``event_id``, ``event_value`` (the value of ``name``
        where the attractor is first found / first gone). Attributes: the parameters, ``name``, ``samples``,
        ``seed``, ``box``, the run lengths, ``integrated_periods``, ``complete``.

    Raises
    ------
    ValueError
        For a bad argument (naming it, its value and what is allowed).
    executor.Interrupted
        On Ctrl-C, with ``.dataset`` = the values finished so far (``complete`` 0).

    References
    ----------
    .. [1] G. Datseris, K. L. Rossi and A. Wagemakers, "Framework for global stability analysis of dynamical
           systems", Chaos 33, 073151 (2023).
    """
    if not isinstance(params, Params):
        raise ValueError(f"params={params!r} must be a gearlib.Params")
    choice("name", name, FRACTION_FIELDS, "fraction parameter")
    lo, hi, lo_open = FLOAT_FIELDS[name]
    values = numbers(name, np.atleast_1d(np.asarray(values, dtype=float)).ravel(), lo, hi, lo_open=lo_open)
    if values.size < 1:
        raise ValueError(f"{name} has no values, allowed: at least one")
    samples = integer("samples", samples, 1, 10**6)
    x0, v0 = sample_states(box, samples, seed)
    transient = integer("transient", transient, 0, 10**7)
    periods = integer("periods", periods, 8, 10**6)
    steps_per_period, tol = solver_steps(steps_per_period, tol)
    bX, bV, bid = _branch_seeds(branches, name, values)
    pts = Points.of(params, **{name: values})
    kwargs = dict(name=name, x0=x0, v0=v0, transient=transient, periods=periods, steps_per_period=steps_per_period,
                  **({"tol": tol} if tol is not None else {}))
    box_l = [[float(b) for b in r] for r in box]
    arguments = dict(params={k: v for k, v in params.as_dict().items() if k != name}, name=name, samples=samples,
                     seed=int(seed), box=box_l, transient=transient, periods=periods,
                     steps_per_period=steps_per_period, **({"tol": tol} if tol is not None else {}),
                     branches=[[float(v) for v in b.values] + [int(b.period)] for b in (branches or ())])
    cost = cost_per_point(COST_PERIODS, 0, steps_per_period or STEPS_PER_PERIOD) * (samples + PROBE_SAMPLES + 1)
    build = lambda run: _dataset(params, name, values, x0, v0, run, kwargs, box_l, seed)  # noqa: E731
    try:
        run = _executor.run(pts, _fractions_chunk, outputs=_outputs(samples, periods, tol), kwargs=kwargs,
                            per_point={"branch_X": bX, "branch_V": bV, "branch_id": bid}, order="forward",
                            state=np.zeros((0, 2)), carry=_carry, chunk=chunk, cost_s=cost, batched=False,
                            store=store, kind="fractions", arguments=arguments, inputs={name: values},
                            scheduler=scheduler, progress=progress, desc="fractions")
    except _executor.Interrupted as exc:
        if exc.result is not None:
            exc.dataset = build(exc.result)
        raise
    return build(run)


def _dataset(params, name, values, x0, v0, run, settings, box, seed):
    """The fraction Dataset from the executor's per-value outputs (module docstring); values not computed
    (an interrupted run) have no attractors."""
    d = {k: np.asarray(v) for k, v in run.data.items()}
    P, N = values.size, x0.size
    done = d["n_attractors"] >= 0
    steps = []
    for i in np.flatnonzero(done):
        K = min(int(d["n_attractors"][i]), MAX_ATTRACTORS)
        row = []
        for k in range(K):
            s = np.column_stack([d["set_X"][i, k], d["set_V"][i, k]])
            s = s[np.all(np.isfinite(s), axis=1)]
            seeds = {j for j in range(MAX_ATTRACTORS) if int(d["seeds"][i, k]) >> j & 1}
            row.append({"set": s, "seeds": seeds, "branch": int(d["branch"][i, k])})
        steps.append(row)
    ids, events = match(steps)
    G = max([max(r) + 1 for r in ids if r] + [0])
    shape = (P, G)
    fraction = np.full(shape, np.nan)
    count = np.zeros(shape, np.int64)
    label = np.full(shape, "", dtype=object)
    impact = np.full(shape, "", dtype=object)
    period = np.zeros(shape, np.int64)
    branch = np.full(shape, -1, np.int64)
    lle = np.full(shape, np.nan)
    PX = np.full(shape, np.nan)
    PV = np.full(shape, np.nan)
    from_rest = np.full(P, -1, np.int64)
    reached = np.full((P, N), -3, np.int64)
    for row, i in zip(ids, np.flatnonzero(done)):
        glob = np.asarray(row + [-1], np.int64)
        for k, gid in enumerate(row):
            c = int(d["count"][i, k])
            fraction[i, gid], count[i, gid] = c / N, c
            kind = MOTION_KINDS[int(d["kind"][i, k])] if d["kind"][i, k] >= 0 else "diverged"
            period[i, gid] = int(d["period"][i, k])
            label[i, gid] = motion_label(kind, period[i, gid])
            impact[i, gid] = str(impact_names(np.array([int(d["impact"][i, k])]))[0])
            lle[i, gid] = d["lle"][i, k]
            branch[i, gid] = int(d["branch"][i, k])
            PX[i, gid], PV[i, gid] = d["point"][i, k]
        a = d["assigned"][i]
        reached[i] = np.where(a >= 0, glob[np.clip(a, 0, len(row))], a)
        rk = int(d["rest"][i])
        from_rest[i] = glob[rk] if 0 <= rk < len(row) else -1
    stderr = np.sqrt(fraction * (1 - fraction) / N)
    ev_value = np.array([float(values[np.flatnonzero(done)[s]]) for _, _, s in events], float)
    dims = (name, "attractor")
    ds = xr.Dataset(
        {"fraction": (dims, fraction), "stderr": (dims, stderr), "count": (dims, count),
         "exists": (dims, np.isfinite(fraction)), "label": (dims, label.astype(str)),
         "period": (dims, period), "impact": (dims, impact.astype(str)), "lle": (dims, lle),
         "point_X": (dims, PX), "point_V": (dims, PV), "branch": (dims, branch),
         "from_rest": (name, from_rest), "n_attractors": (name, np.where(done, d["n_attractors"], 0)),
         "integrated": (name, d["integrated"]),
         "reached": ((name, "sample"), reached), "stopped": ((name, "sample"), d["stopped"]),
         "x0": ("sample", x0), "v0": ("sample", v0),
         "event_kind": ("event", np.array([e[0] for e in events], dtype=str)),
         "event_id": ("event", np.array([e[1] for e in events], np.int64)),
         "event_value": ("event", ev_value)},
        coords={name: values, "attractor": np.arange(G), "sample": np.arange(N), "event": np.arange(len(events))})
    ds.attrs = params_attrs(params)
    ds.attrs.update(name=name, samples=N, seed=int(seed), box_X=list(box[0]), box_V=list(box[1]),
                    transient=settings["transient"], periods=settings["periods"],
                    **({"steps_per_period": settings["steps_per_period"]} if settings.get("tol") is None else {}),
                    integrated_periods=int(d["integrated"].sum()), complete=int(run.complete),
                    stderr="binomial: sqrt(fraction (1 - fraction) / samples)")
    ds["lle"].attrs["units"] = "per unit dimensionless time tau"
    tol = settings.get("tol")
    if tol is not None:
        ds["steps_per_period"] = (name, d["steps_per_period"])
        ds["error_estimate"] = (name, d["error_estimate"])
        ds.attrs.update(accuracy_attrs(None, params, None, tol, d["steps_per_period"], d["error_estimate"]))
    return ds


def fraction_report(ds) -> dict:
    """The JSON object of ``python -m gearlib fractions --json`` from a ``fractions`` Dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        A result of ``fractions``.

    Returns
    -------
    dict
        {"param", "samples", "values": [{<param>: value, "attractors": [{"id", "label", "period", "impact",
        "fraction", "stderr", "point": [X, V]}, ...]}, ...], "events": [{"kind", "id", <param>: value}, ...]}.
    """
    name = ds.attrs["name"]
    out = []
    for i, v in enumerate(ds[name].values):
        atts = []
        for a in np.flatnonzero(ds.exists.values[i]):
            atts.append({"id": int(a), "label": str(ds.label.values[i, a]), "period": int(ds.period.values[i, a]),
                         "impact": str(ds.impact.values[i, a]), "fraction": float(ds.fraction.values[i, a]),
                         "stderr": float(ds.stderr.values[i, a]),
                         "point": [float(ds.point_X.values[i, a]), float(ds.point_V.values[i, a])]})
        out.append({name: float(v), "attractors": atts})
    events = [{"kind": str(k), "id": int(g), name: float(v)}
              for k, g, v in zip(ds.event_kind.values, ds.event_id.values, ds.event_value.values)]
    return {"param": name, "samples": int(ds.attrs["samples"]), "values": out, "events": events}


def point_fractions(params: Params, x0: float = 0.0, v0: float = 0.0, samples: int = FRACTION_SAMPLES,
                    box=((-3.0, 3.0), (-3.0, 3.0)), seed: int = 0, *, transient: int = BASIN_TRANSIENT,
                    periods: int = BASIN_PERIODS, steps_per_period: int = STEPS_PER_PERIOD) -> dict:
    """The basin fractions at one parameter point, as ``fractions`` computes them at one value.

    The start (x0, v0) runs as a probe; the scorecard's evidence of a coexisting attractor.

    Parameters
    ----------
    params : Params
        The parameters.
    x0, v0 : float, default 0.0
        The start whose attractor is reported.
    samples : int, default 200
        Initial states.
    box : tuple, default ((-3.0, 3.0), (-3.0, 3.0))
        ((X lo, X hi), (X' lo, X' hi)) of the states.
    seed : int, default 0
        The seed of the states.
    transient : int, default 1000
        The most periods a state runs before its record.
    periods : int, default 200
        Poincare points recorded.
    steps_per_period : int, default 256
        RK4 steps per mesh period.

    Returns
    -------
    dict
        {"samples", "seed", "box", "attractors": [{"label", "period", "impact", "fraction", "stderr", "count"},
        ...], "start": the index of the attractor (x0, v0) reaches, "rest": that of the rest state (-1:
        diverged)}.

    Raises
    ------
    ValueError
        For a bad argument.
    """
    if not isinstance(params, Params):
        raise ValueError(f"params={params!r} must be a gearlib.Params")
    samples = integer("samples", samples, 1, 10**6)
    xs, vs = sample_states(box, samples, seed)
    e = np.zeros((0,))
    row = _one_value(params, "Omega", float(params.Omega), np.array([[float(x0), float(v0)]]), e, e,
                     e.astype(np.int64), xs, vs, integer("transient", transient, 0, 10**7),
                     integer("periods", periods, 8, 10**6), steps_per_period)
    K = min(int(row["n_attractors"]), MAX_ATTRACTORS)
    atts = []
    for k in range(K):
        kind = MOTION_KINDS[int(row["kind"][k])] if row["kind"][k] >= 0 else "diverged"
        f = int(row["count"][k]) / samples
        atts.append({"label": motion_label(kind, int(row["period"][k])), "period": int(row["period"][k]),
                     "impact": str(impact_names(np.array([int(row["impact"][k])]))[0]), "fraction": f,
                     "stderr": float(np.sqrt(f * (1 - f) / samples)), "count": int(row["count"][k])})
    start = next((k for k in range(K) if int(row["seeds"][k]) & 1), -1)
    rest = int(row["rest"]) if 0 <= int(row["rest"]) < K else -1
    return {"samples": samples, "seed": int(seed), "box": [[float(b) for b in r] for r in box], "attractors": atts,
            "start": start, "rest": rest}
