"""The phase-aligned step grid and the coefficient tables the kernels read.

The step grid (``phase_grid``) splits each mesh period into the smooth segments between the mesh
breakpoints (engagement, disengagement, pitch point of every pair) and gives each segment a whole number of
equal steps, so no step straddles a jump of the coefficients: RK4 keeps its fourth order (Hairer, Norsett &
Wanner, "Solving ODEs I", Sec. II.6 on discontinuities). The phase of a step is its integer index ``j`` in
the grid, never ``tau % period``. Coefficients come from tables on the grid: per step the value just after
its start, at its midpoint and just before its end (``coefficient_tables``).
"""
from __future__ import annotations

import numpy as np

#: Largest number of points per chunk in the parallel sweep kernel (the vectorised inner loop runs over a
#: chunk; chunks are spread over the threads). Results do not depend on the chunking.
CHUNK = 128


#: Chunks are a multiple of this many points (the sweep kernel's vector loop takes 16 points per iteration;
#: it pads a chunk to a multiple of 16 with copies of its last point).
CHUNK_LANES = 16

#: Fewest points per chunk: a step of a chunk of up to 32 points costs the same time, the latency of one RK4
#: step's dependent chain (docs/engine.md section 1, "Chunks and lanes"), so smaller chunks only add steps.
CHUNK_MIN = 32


def chunk_size(P, threads):
    """Points per chunk of the parallel sweep kernel.

    Enough chunks for every thread (four each: the engine hands them out one at a time, so a thread that got
    cheap chunks takes more), at least CHUNK_MIN and at most CHUNK, a multiple of CHUNK_LANES.

    Parameters
    ----------
    P : int
        Points of the kernel call.
    threads : int
        Threads of the parallel loop.

    Returns
    -------
    int
        Points per chunk.
    """
    c = -(-P // max(1, 4 * threads))
    c = -(-c // CHUNK_LANES) * CHUNK_LANES
    return int(min(CHUNK, max(CHUNK_MIN, c)))


#: Offset [mesh periods] used to take a coefficient just after / before a breakpoint.
EDGE_OFFSET = 1e-12


def phase_grid(breakpoints, steps_per_period):
    """The phase-aligned step grid of a mesh period: no step straddles a mesh breakpoint.

    Each smooth segment between consecutive breakpoints gets a whole number (>= 1) of equal steps; the numbers
    follow the segment lengths (largest-remainder rounding) and sum to ``steps_per_period``, so RK4 keeps its
    fourth order [1]_.

    Parameters
    ----------
    breakpoints : array_like
        The mesh breakpoints in [0, 1), sorted (``GearPair.mesh_breakpoints``, which start at 0).
    steps_per_period : int
        S, the steps per mesh period (at least one per segment).

    Returns
    -------
    ndarray of shape (S + 1,)
        The mesh phases of the step ends, from 0 to 1.

    Raises
    ------
    ValueError
        When ``steps_per_period`` is smaller than the number of segments.

    References
    ----------
    .. [1] E. Hairer, S. P. Norsett and G. Wanner, "Solving Ordinary Differential Equations I", Sec. II.6 (on
           discontinuities).
    """
    S = int(steps_per_period)
    edges = np.append(np.asarray(breakpoints, dtype=float), 1.0)
    lengths = np.diff(edges)
    if S < lengths.size:
        raise ValueError(f"steps_per_period={steps_per_period!r} is out of range, allowed range "
                         f"[{lengths.size}, 65536] (at least one step per smooth segment)")
    ideal = lengths * S
    n = np.maximum(1, np.floor(ideal).astype(int))
    while n.sum() < S:
        n[np.argmax(ideal - n)] += 1
    while n.sum() > S:
        k = np.argmax(np.where(n > 1, n - ideal, -np.inf))
        n[k] -= 1
    pieces = [edges[k] + (edges[k + 1] - edges[k]) * np.arange(n[k]) / n[k] for k in range(lengths.size)]
    return np.append(np.concatenate(pieces), 1.0)


def coefficient_tables(coeff_fn, grid, offset=EDGE_OFFSET):
    """The coefficient tables the kernels read: K, D and the forcing phase of every step of the grid.

    For every step j: the stiffness term K and the damping multiplier D just after the step start, at its
    midpoint and just before its end (``coeff_fn``, from ``model.coefficients``), and cos / sin(2 pi u) at the
    exact start, midpoint and end (the forcing of eq. (17) [1]_).

    Parameters
    ----------
    coeff_fn : callable
        ``coeff_fn(u) -> (K, D)`` at mesh phases ``u``.
    grid : ndarray of shape (S + 1,)
        The step grid (``phase_grid``).
    offset : float, default EDGE_OFFSET
        How far inside a step [mesh periods] K and D are taken at its ends (1e-12).

    Returns
    -------
    K, D, C, Sn : ndarray of shape (S, 3)
        K, D, cos and sin of the phase at each step's start, midpoint and end.

    References
    ----------
    .. [1] "Bifurcation and chaos analysis for a spur gear pair system with friction" (the paper), eq. (17).
    """
    g0, g1 = grid[:-1], grid[1:]
    gm = 0.5 * (g0 + g1)
    us = np.stack([g0 + offset, gm, g1 - offset], axis=1)
    ue = np.stack([g0, gm, g1], axis=1)
    K, D = coeff_fn(us.ravel())
    S = g0.size
    return (np.ascontiguousarray(K.reshape(S, 3)), np.ascontiguousarray(D.reshape(S, 3)),
            np.cos(2 * np.pi * ue), np.sin(2 * np.pi * ue))


def sample_positions(grid, samples_per_period):
    """The step and the fraction of it of Q uniform samples u = q/Q per mesh period.

    Parameters
    ----------
    grid : ndarray of shape (S + 1,)
        The step grid (``phase_grid``).
    samples_per_period : int
        Q.

    Returns
    -------
    j : ndarray of int64, shape (Q,)
        The step containing each sample.
    theta : ndarray of shape (Q,)
        The sample's fraction of its step, in [0, 1).
    """
    Q = int(samples_per_period)
    uq = np.arange(Q) / Q
    j = np.searchsorted(grid, uq, side="right") - 1
    j = np.clip(j, 0, grid.size - 2)
    theta = (uq - grid[j]) / (grid[j + 1] - grid[j])
    return j.astype(np.int64), theta


def numba_threads() -> int:
    """The number of threads the parallel kernels use.

    Returns
    -------
    int
        ``numba.get_num_threads()``.
    """
    import numba
    return int(numba.get_num_threads())
