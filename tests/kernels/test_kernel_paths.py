"""The sweep kernel's fast paths: the branch-free crossing test (no missed crossing, few false positives),
the kernel variants (shared zeta, phi = 0, padded chunks) giving the same bits as the general code, and the
redo counts. Speed itself is measured by `make bench`, never asserted here."""
import math

import numba
import numpy as np
import pytest
from numba import njit

import gearlib as gl
from gearlib import bench, engine
from gearlib.engine.points import Points
from gearlib.kernels import steps

HEAVY = gl.paper_params("heavy")
LIGHT = gl.paper_params("light")


@njit(cache=False)
def _cubic_reaches(x0, x1, v0, v1, h, b, n):
    """Brute force: does the cubic Hermite of the step reach |X| = b at one of n + 1 points of [0, 1]
    or change region between them?"""
    d0 = h * v0
    d1 = h * v1
    prev = 0
    for i in range(n + 1):
        s = i / n
        y = steps._herm(x0, x1, d0, d1, s)
        r = 1 if y > b else (-1 if y < -b else 0)
        if i > 0 and r != prev:
            return True
        prev = r
    return False


@njit(cache=False)
def _check_random(seed, m):
    """Random steps near the kink: (cubics reaching +-b that _crosses misses - by dense sampling or by the
    scalar path's own location -, steps flagged without reaching, steps reaching)."""
    np.random.seed(seed)
    missed = 0
    flagged_only = 0
    reached = 0
    missed_leaves = 0
    differ = 0
    for _ in range(m):
        b = 0.05 + np.random.random() * 1.5
        h = 10.0 ** (-3.0 + 2.5 * np.random.random())
        x0 = b + (np.random.random() - 0.5) * 0.2
        v0 = (np.random.random() - 0.5) * 2.0
        v1 = v0 + (np.random.random() - 0.5) * 4.0 * h
        x1 = x0 + 0.5 * h * (v0 + v1) + (np.random.random() - 0.5) * h ** 3
        if np.random.random() < 0.5:
            x0, x1, v0, v1 = -x0, -x1, -v0, -v1
        hs = h * (1.0 / 6.0)
        flag = steps._crosses(x0, x1, v0, v1, hs + hs, b + b, 2.0 * steps.CROSSING_MARGIN * (1.0 + b))
        _sl, _ol, lo_r, hi_r = steps.region_line(x0, v0, b)
        leaves = steps._leaves(x0, x1, v0, v1, hs + hs, lo_r, hi_r)
        differ += leaves != flag
        s, _e1, _e2 = steps._first_crossing(x0, x1, h * v0, h * v1, b, 1e-9)  # what the scalar path splits
        real = _cubic_reaches(x0, x1, v0, v1, h, b, 2000) or not (s < 0.0 or s >= 1.0 - 1e-12)
        reached += real
        missed += real and not flag
        missed_leaves += real and not leaves
        flagged_only += flag and not real
    return missed, flagged_only, reached, missed_leaves, differ


def test_crossing_test_never_misses_a_cubic_that_reaches_the_kink():
    missed, flagged_only, reached, missed_leaves, differ = _check_random(1, 20000)
    assert reached > 2000  # the random steps are near the kink: many reach it
    assert missed == 0
    # the region test of the transient pass (steps._leaves, bounds from steps.region_line): the same steps up
    # to the rounding of the two tests
    assert missed_leaves == 0
    assert differ <= 2, differ
    # the hull of the Bernstein coefficients overestimates the turning excursion: some false positives on
    # steps built to turn at the kink, but a small share of the flagged steps
    assert flagged_only < 0.02 * reached, (flagged_only, reached)  # measured: 7 of 2324


@njit(cache=False)
def _count_old_new(x, v, T, z2, Fm, Ac, As, b, grid, K, D, C, Sn, n_trans, n_rec):
    """Over n_rec periods after n_trans: steps with a located crossing, flagged by the old bound
    (steps._may_cross) and by the new test (steps._crosses), on the plain RK4 trajectory."""
    S = grid.size - 1
    real = old = new = 0
    ext = np.empty(3)
    for per in range(n_trans + n_rec):
        for j in range(S):
            du = grid[j + 1] - grid[j]
            h = du * T
            xn, vn = steps._rk4_stages(x, v, h, b, z2, Fm, Ac, As, K[j, 0], K[j, 1], K[j, 2], D[j, 0], D[j, 1],
                                       D[j, 2], C[j, 0], C[j, 1], C[j, 2], Sn[j, 0], Sn[j, 1], Sn[j, 2])
            if per >= n_trans:
                s, _e1, _e2 = steps._first_crossing(x, xn, h * v, h * vn, b, 1e-9)
                real += not (s < 0.0 or s >= 1.0 - 1e-12)
                old += steps._may_cross(x, xn, v, vn, h, b)
                hs = h * (1.0 / 6.0)
                new += steps._crosses(x, xn, v, vn, hs + hs, b + b, 2.0 * steps.CROSSING_MARGIN * (1.0 + b))
            ext[0] = np.inf
            ext[1] = -np.inf
            xn, vn, _a, _b = steps.step_point(x, v, 0.0, 0.0, h, j, grid[j], du, K, D, C, Sn, z2, Fm, Ac, As, b,
                                              False, ext, xn, vn, 0.0, 0.0, True)
            x = xn
            v = vn
    return real, old, new, x, v


@pytest.mark.slow
def test_redo_steps_on_an_impacting_orbit_are_crossings():
    """Heavy load, Omega = 0.5686: a single-sided impacting orbit, two crossings per period, whose turning
    point sits near the kink: the old bound sent 50 % more steps than crossings to the scalar path."""
    p = HEAVY.replace(Omega=0.5686)
    r = engine.run_batch([p], [0.0], [0.0], transient=300, periods=100)
    redo, crossing = r["redo"][0, 0], r["redo"][0, 1]
    assert crossing >= 400 and gl.analysis.impact_state(r["extremes"][0, 0], r["extremes"][0, 1], p.b) != "none"
    assert redo - crossing <= 0.05 * redo, (redo, crossing)
    # the same orbit, the old and the new test side by side over the recorded periods
    grid, K, D, C, Sn = engine.step_tables(p)
    T, z2, Fm, Ac, As, b = engine.point_arrays([p])
    real, old, new, _x, _v = _count_old_new(0.0, 0.0, T[0], z2[0], Fm[0], Ac[0], As[0], b[0], grid, K, D, C, Sn, 300, 100)
    assert real >= 150
    assert old - real > 0.05 * old           # the old bound fails the criterion here ...
    assert new - real <= 0.05 * new, (new, real)  # ... the new test meets it


@njit(cache=False)
def _fma(a, b, c):
    return steps._fma(a, b, c)


@njit(cache=False)
def _region_loop(x, v, T, z2, Fm, Ac, As, b, grid, K, D, C, Sn, n_periods):
    """The kernel's semantics one point at a time, every step through steps.step_point: the trial step is RK4
    with f of the start's region at every stage (steps._rk4_region, the coefficients as the kernel forms
    them), the crossing located on its cubic Hermite and the step split there."""
    S = grid.size - 1
    ext = np.empty(3)
    crossings = 0
    for _per in range(n_periods):
        for j in range(S):
            du = grid[j + 1] - grid[j]
            h = du * T
            hh = (0.5 * du) * T
            hs = h * (1.0 / 6.0)
            sl, ol, _lo, _hi = steps.region_line(x, v, b)
            g0 = _fma(Ac, C[j, 0], _fma(-As, Sn[j, 0], Fm))
            gm = _fma(Ac, C[j, 1], _fma(-As, Sn[j, 1], Fm))
            g1 = _fma(Ac, C[j, 2], _fma(-As, Sn[j, 2], Fm))
            xt, vt = steps._rk4_region(x, v, h, hh, hs, sl, ol, z2 * D[j, 0], z2 * D[j, 1], z2 * D[j, 2],
                                       g0, gm, g1, K[j, 0], K[j, 1], K[j, 2])
            ext[0] = np.inf
            ext[1] = -np.inf
            x, v, _a, _b = steps.step_point(x, v, 0.0, 0.0, h, j, grid[j], du, K, D, C, Sn, z2, Fm, Ac, As, b,
                                            False, ext, xt, vt, 0.0, 0.0, True)
            crossings += ext[2] > 0.0
    return crossings, x, v


@pytest.mark.slow
@pytest.mark.parametrize("params", [HEAVY.replace(Omega=0.5686), LIGHT.replace(Omega=1.2), LIGHT.replace(Omega=2.1),
                                    LIGHT.replace(Omega=1.0, b=0.3, zeta=0.03)])
def test_region_pass_has_the_bits_of_the_per_point_loop(params):
    """The vector pass takes f of the start's region at every stage (steps._rk4_region, one FMA instead of
    the clip) and the region test steps._leaves; only the steps it flags go to steps.step_point. On impacting
    orbits (crossings every period) the kernel must give the bits of the per-point loop that sends every step
    through steps.step_point: the test skips no step that crosses and changes no step that does not."""
    grid, K, D, C, Sn = engine.step_tables(params)
    T, z2, Fm, Ac, As, b = engine.point_arrays([params])
    crossings, x, v = _region_loop(0.0, 0.0, T[0], z2[0], Fm[0], Ac[0], As[0], b[0], grid, K, D, C, Sn, 160)
    r = engine.run_batch([params], [0.0], [0.0], transient=100, periods=60)
    assert crossings > 90 and r["redo"][0, 1] > 60  # crossings throughout
    assert r["final"][0, 0] == x and r["final"][0, 1] == v


def test_region_line_is_f_in_its_region():
    """f = sl X + ol (one FMA) has the bits of f = X - clip(X, -b, b) for every X of the region."""
    rng = np.random.default_rng(3)
    for b in (0.0, 0.1, 1.0, 7.3):
        for x in np.concatenate([b + rng.random(200) * 5, -b - rng.random(200) * 5, (rng.random(200) - 0.5) * 2 * b,
                                 [b, -b, 0.0, -0.0]]):
            for v in (-1.0, 0.0, 1.0):
                sl, ol, lo_r, hi_r = steps.region_line(x, v, b)
                y = _fma(sl, x, ol)
                assert y == steps._f(x, b) and np.signbit(y) == np.signbit(steps._f(x, b))
                assert lo_r < x < hi_r or x in (b, -b)  # the state lies inside its region's bounds (or on a kink)


def _rows_equal(a, b):
    for k in ("poincare_X", "poincare_V", "extremes", "status", "final", "series_X", "series_V"):
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


@pytest.mark.parametrize("field, values", [("zeta", np.linspace(0.02, 0.2, 19)),    # per-point 2 zeta D
                                           ("phi", np.linspace(0.0, 3.0, 19)),      # the sin(phi) term
                                           ("Omega", np.linspace(0.4, 1.9, 19))])   # shared zeta, phi = 0
def test_kernel_variants_give_the_bits_of_single_point_runs(field, values):
    """A batch runs the variant its chunk allows (shared zeta / phi = 0 / general); a single point runs
    the shared-zeta variant, with phi = 0 when its phi is 0: every row of the batch must have the bits of
    the point run alone (also through the series and the scalar path)."""
    pts = Points.of(LIGHT.replace(b=0.6), **{field: values})
    kw = dict(transient=30, periods=6, samples_per_period=8, series_periods=3)
    batch = engine.run_batch(pts, np.zeros(len(values)), np.zeros(len(values)), **kw)
    assert batch["redo"][:, 1].sum() > 0  # crossings were split
    for i in (0, 7, 18):
        one = engine.run_batch(pts.take([i]), [0.0], [0.0], **kw)
        _rows_equal({k: v[i:i + 1] for k, v in batch.items()}, one)


def test_padded_chunks_and_threads_do_not_change_bits():
    """37 points: chunks of 16 padded lanes (2 threads) or 48 (1 thread); a 5-point subset; same bits."""
    vals = np.linspace(0.3, 2.0, 37)
    pts = Points.of(HEAVY, Omega=vals)
    kw = dict(transient=40, periods=8)
    old = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = engine.run_batch(pts, 0.0, 0.0, **kw)
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        two = engine.run_batch(pts, 0.0, 0.0, **kw)
    finally:
        numba.set_num_threads(old)
    _rows_equal(one, two)
    sub = engine.run_batch(pts.take(np.arange(10, 15)), 0.0, 0.0, **kw)
    _rows_equal({k: v[10:15] for k, v in one.items()}, sub)


def test_chunk_sizes_are_whole_vector_blocks():
    from gearlib.kernels import CHUNK, chunk_size
    from gearlib.kernels.grid import CHUNK_MIN
    assert CHUNK_MIN == 32  # below 32 points a chunk's step costs the same time (docs/engine.md section 1)
    for P in (1, 7, 16, 27, 41, 100, 1000, 10**5):
        for threads in (1, 2, 8):
            c = chunk_size(P, threads)
            assert c % 16 == 0 and CHUNK_MIN <= c <= CHUNK
            # every thread gets work where there are enough points for chunks of CHUNK_MIN
            assert math.ceil(P / c) >= min(math.ceil(P / CHUNK_MIN), 2 * threads) or c == CHUNK


@pytest.mark.slow
@pytest.mark.parametrize("params", [HEAVY.replace(Omega=0.5686), HEAVY.replace(Omega=0.4611), LIGHT.replace(Omega=1.2),
                                    LIGHT.replace(Omega=1.0, b=0.3)])
def test_node_extremes_agree_with_the_reference(params):
    """The kernel's extremes (step nodes, located crossings, turning points of the split steps) against the
    reference integrator's over the same recorded periods: within 1e-3 of the orbit size (a node misses a
    turning point by ~(h X')^2/8; the reference samples its own steps) and the same impact state. Two of
    these orbits turn 1e-3 above the kink without crossing it (heavy load)."""
    r = engine.run_batch([params], [0.0], [0.0], transient=300, periods=20)
    ref = gl.simulate(params, 300, 20, method="reference")
    xmin, xmax, fmin, fmax = r["extremes"][0]
    size = ref.x_max - ref.x_min
    assert abs(xmin - ref.x_min) < 1e-3 * size and abs(xmax - ref.x_max) < 1e-3 * size
    assert abs(fmin - ref.Fk_min) < 1e-3 * (ref.Fk_max - ref.Fk_min) + 1e-12
    assert abs(fmax - ref.Fk_max) < 2e-3 * (ref.Fk_max - ref.Fk_min)
    assert gl.analysis.impact_state(xmin, xmax, params.b) == gl.analysis.impact_state(ref.x_min, ref.x_max, params.b)
    assert xmin <= r["poincare_X"][0].min() and xmax >= r["poincare_X"][0].max()  # the nodes include the strobes


@pytest.mark.parametrize("params", [HEAVY.replace(Omega=0.5686), LIGHT.replace(Omega=1.2), LIGHT.replace(Omega=2.1),
                                    LIGHT.replace(Omega=1.0, b=0.3, zeta=0.03, phi=0.7)])
def test_tangent_kernel_steps_the_trajectory_of_the_sweep_kernel(params):
    """Orbits, multipliers and exponents (kernels.tangent) and sweeps (kernels.sweep) integrate one map: the
    tangent kernel's trajectory has the bits of the sweep kernel's (the same region step, region test and
    trial step), so an orbit found by shooting is a fixed point of the map that sweeps and simulate iterate."""
    r = engine.run_batch([params], [0.0], [0.0], transient=40, periods=20)
    final, _M, status = engine.monodromy([params], [0.0], [0.0], periods=60)
    assert status[0] == 0 and r["redo"][0, 1] > 20
    assert final[0, 0] == r["final"][0, 0] and final[0, 1] == r["final"][0, 1]


def test_lyapunov_final_state_is_the_sweep_kernels():
    """engine.lyapunov_many(final=True): the state after the exponent's periods has the bits run_batch gives,
    on chaotic points too (where any other arithmetic would show at once), so the scorecard's consecutive
    exponent blocks go on from it without integrating the trajectory again."""
    pts = Points.of(LIGHT, Omega=np.array([0.5686, 1.2, 1.83, 2.1]))
    lle, fin = engine.lyapunov_many(pts, 0.0, 0.0, transient=30, periods=50, final=True)
    r = engine.run_batch(pts, 0.0, 0.0, transient=79, periods=1)
    assert np.isfinite(lle).all() and r["redo"][:, 1].sum() > 100
    np.testing.assert_array_equal(fin, r["final"])
    np.testing.assert_array_equal(lle, engine.lyapunov_many(pts, 0.0, 0.0, transient=30, periods=50))


@njit(cache=False)
def _acc_min(acc, x):
    for p in range(acc.size):
        acc[p] = min(acc[p], x[p])


@njit(cache=False)
def _acc_minnum(acc, x):
    for p in range(acc.size):
        acc[p] = steps._minnum(acc[p], x[p])


@njit(cache=False)
def _acc_maxnum(acc, x):
    for p in range(acc.size):
        acc[p] = steps._maxnum(acc[p], x[p])


def _masked_stores(asm):
    """Vector stores under a mask in an x86 listing (``bench.masked_store``)."""
    return sum(bench.masked_store(ln) for ln in asm.splitlines())


def test_running_extremes_keep_plain_vector_stores():
    """The sweep kernel's running extremes use steps._minnum / _maxnum: the same numbers as min / max, and a
    plain vector store. acc[p] = min(acc[p], x) is a select of the loaded value, which LLVM turns into a
    masked store (on AMD Zen 3 VMASKMOVPD made the recorded periods twice as expensive as the transient
    ones, docs/engine.md §2)."""
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.normal(size=1021), [np.inf, -np.inf, 1e300]])
    acc0 = np.concatenate([rng.normal(size=1021), [1.0, 2.0, np.inf]])
    a, b = acc0.copy(), acc0.copy()
    _acc_min(a, x)
    _acc_minnum(b, x)
    assert a.tobytes() == b.tobytes()
    c = acc0.copy()
    _acc_maxnum(c, x)
    assert c.tobytes() == np.maximum(acc0, x).tobytes()
    asm = _acc_minnum.inspect_asm(_acc_minnum.signatures[0])
    if not any(r in asm for r in ("ymm", "zmm")):
        pytest.skip("the loop is not vectorised with 256- or 512-bit registers on this host")
    assert "vminpd" in asm and _masked_stores(asm) == 0
    # the reason for the intrinsic (a compiler fact; if this fails, min would do and _minnum can go)
    assert _masked_stores(_acc_min.inspect_asm(_acc_min.signatures[0])) > 0
