"""Fastest local mode of the plant: the spectral radius of ``d xdot / d x`` at many states.

The divergence check (:mod:`models.sim.simulator`) asks, at every sample of a run, whether
``|lambda| <= below`` for the spectral radius ``|lambda|`` (1/s) of the plant Jacobian ``A``.
Any induced norm bounds the spectral radius (Horn & Johnson, *Matrix Analysis*, 2nd ed.,
Thm. 5.6.9), so with ``T`` the diagonal balancing of the upright Jacobian (scipy
``matrix_balance``, Parlett & Reinsch 1969; its entries are powers of two)

    |lambda| <= ||T^-1 A T||_inf = max_i sum_j |A_ij| t_j / t_i.

That bound is one compiled per-state CasADi function (:func:`bound_function`), mapped over
the states after loading and evaluated into numpy buffers (:func:`models.util.buffered.map_rows`);
the eigenvalues (numpy ``eigvals`` of the Jacobian) are computed only where
the bound is not finite or above ``below``, so the verdict is that of the eigenvalues.
"""
from __future__ import annotations

import functools
import math
import os

import casadi as ca
import numpy as np
import scipy.linalg

from gyrostab.models.dynamics.model import GyroRollModel
from gyrostab.models.util.buffered import BufferedCall, map_rows
from gyrostab.models.util.compile_cache import compiled

JACOBIAN_CHUNK = 256   # states per call of the compiled, mapped plant Jacobian
SCREEN_THREADS = 2     # CPU threads of a large screening call (at most the machine's cores)


def _symbols(model: GyroRollModel):
    """(x, d, p) symbols and the plant Jacobian ``A = d xdot / d x`` there (``u`` enters
    additively, so ``A`` does not depend on it)."""
    x = ca.SX.sym("x", model.nx)
    d = ca.SX.sym("d", model.nd)
    p = ca.SX.sym("p", model.p.numel())
    return x, d, p, model.jacobians(x, 0.0, d, p)[0]


@functools.lru_cache(maxsize=16)
def bound_expression(model: GyroRollModel) -> ca.Function:
    """``(x, d, p, t) -> [||T^-1 A T||_inf, sum_ij |A_ij| t_j / t_i]`` (1/s) at one state, ``t``
    (nx) the diagonal of ``T``; only ``A``'s structural nonzeros enter. The sum is finite
    exactly when every entry of ``A`` is (a NaN entry may not reach the max: C's ``fmax``
    drops NaN). An SX function, for use inside other functions; :func:`bound_function` is
    it compiled."""
    x, d, p, A = _symbols(model)
    t = ca.SX.sym("t", model.nx)
    rows = ca.mtimes(ca.fabs(A), t) / t
    return ca.Function("local_mode_bound", [x, d, p, t], [ca.vertcat(ca.mmax(rows),
                                                                    ca.sum1(rows))])


@functools.lru_cache(maxsize=16)
def bound_function(model: GyroRollModel) -> ca.Function:
    """:func:`bound_expression` compiled."""
    return compiled(bound_expression(model))


def bound_values(out: np.ndarray) -> np.ndarray:
    """``||T^-1 A T||_inf`` from the rows ``[bound, sum]`` of :func:`bound_expression`'s
    outputs (n x 2): NaN where an entry of ``A`` is not finite."""
    return np.where(np.isfinite(out[:, 1]), out[:, 0], np.nan)


def balanced_bounds(model: GyroRollModel, p, X: np.ndarray, d: np.ndarray) -> np.ndarray:
    """``||T^-1 A T||_inf`` (1/s) at the rows of ``X`` (n x nx) with the disturbance ``d``
    (n x nd), ``T`` from :func:`balancing`; NaN where an entry of ``A`` is not finite."""
    p = np.asarray(p, float).ravel()
    t = balancing(model, tuple(p))
    threads = max(1, min(SCREEN_THREADS, os.cpu_count() or 1))
    return bound_values(map_rows(bound_function(model), (X, d), (p, t), threads))


@functools.lru_cache(maxsize=16)
def _jacobian_chunk(model: GyroRollModel):
    """The model's ``d xdot / d x`` mapped over :data:`JACOBIAN_CHUNK` states, compiled."""
    x, d, p, A = _symbols(model)
    if model.hydro is not None:
        # With the radiation states: only the structural nonzeros (the memory blocks are
        # sparse), evaluated by CasADi's virtual machine (compiling the mapped nx^2 Jacobian
        # takes minutes); rows and columns of the nonzeros returned beside it.
        rows, cols = A.sparsity().get_triplet()
        one = ca.Function("plant_jacobian_nz", [x, d, p], [ca.vertcat(*A.nonzeros())])
        return one.map(JACOBIAN_CHUNK), np.asarray(rows), np.asarray(cols)
    one = ca.Function("plant_jacobian", [x, d, p], [ca.reshape(A, model.nx ** 2, 1)])
    return compiled(one.map(JACOBIAN_CHUNK))


def jacobians(model: GyroRollModel, p, X: np.ndarray, d: np.ndarray) -> np.ndarray:
    """``d xdot / d x`` (n x nx x nx, 1/s and mixed units) at the rows of ``X`` (n x nx) and
    ``d`` (n x nd)."""
    n, nx = X.shape[0], model.nx
    if n == 1:  # one state (the controller loop's check): no padded chunk
        return np.array(model.jacobians(X[0], 0.0, d[0], p)[0])[None, :, :]
    pad = -n % JACOBIAN_CHUNK
    Xp = np.vstack([X, np.zeros((pad, nx))]).T
    dp = np.vstack([d, np.zeros((pad, model.nd))]).T
    jac = _jacobian_chunk(model)
    if model.hydro is not None:
        jac, rows, cols = jac
        nz = np.hstack([np.array(jac(Xp[:, i:i + JACOBIAN_CHUNK], dp[:, i:i + JACOBIAN_CHUNK],
                                     p)) for i in range(0, n + pad, JACOBIAN_CHUNK)])[:, :n]
        out = np.zeros((n, nx, nx))
        out[:, rows, cols] = nz.T
        return out
    out = [np.array(jac(Xp[:, i:i + JACOBIAN_CHUNK], dp[:, i:i + JACOBIAN_CHUNK], p))
           for i in range(0, n + pad, JACOBIAN_CHUNK)]
    # column j holds A(x_j) column-major (CasADi reshape)
    return np.hstack(out)[:, :n].T.reshape(n, nx, nx).transpose(0, 2, 1)


@functools.lru_cache(maxsize=64)
def balancing(model: GyroRollModel, p: tuple) -> np.ndarray:
    """Diagonal ``T`` (nx) balancing the upright Jacobian (scipy ``matrix_balance``)."""
    _, (scale, _) = scipy.linalg.matrix_balance(model.linearise(np.array(p))[0], permute=False,
                                                separate=True)
    return scale


def fastest_local_modes(model: GyroRollModel, p, X: np.ndarray, d: np.ndarray,
                        below: float | None = None,
                        bounds: np.ndarray | None = None) -> np.ndarray:
    """Spectral radius ``|lambda|`` (1/s) of the plant Jacobian ``d xdot / d x`` at each state
    (rows of ``X``, n x nx) with the disturbance ``d`` (n x nd) there; inf where the state or
    its Jacobian is not finite.

    With ``below`` (1/s), states whose bound ``|lambda| <= ||T^-1 A T||_inf``
    (:func:`balanced_bounds`) is already below it get that bound instead of the eigenvalues:
    the verdict ``|lambda| <= below`` is the same and the Jacobian and its eigenvalues are
    computed only where they matter. ``bounds`` (n) are those bounds when the caller has
    them already (computed with the same function, e.g. inside a batch of runs)."""
    n = X.shape[0]
    lam = np.full(n, np.inf)
    ok = np.isfinite(X).all(axis=1) & np.isfinite(d).all(axis=1)
    if not ok.any():
        return lam
    need = ok.copy()
    if below is not None:
        idx = np.nonzero(ok)[0]
        every = idx.size == n  # no copy of a large batch's states
        if bounds is not None:
            bound = np.asarray(bounds, float)[idx]
        else:
            with np.errstate(all="ignore"):
                bound = balanced_bounds(model, p, X if every else X[idx],
                                        d if every else d[idx])
        small = bound <= below  # False for NaN: a non-finite Jacobian goes the exact way
        lam[idx[small]] = bound[small]
        need[idx[small]] = False
    if need.any():
        with np.errstate(all="ignore"):
            A = jacobians(model, p, X[need], d[need])
        good = np.isfinite(A).all(axis=(1, 2))
        rad = np.full(A.shape[0], np.inf)
        if good.any():
            rad[good] = np.max(np.abs(np.linalg.eigvals(A[good])), axis=1)
        lam[need] = rad
    return lam


class StateScreen:
    """:func:`fastest_local_modes` with ``below`` at one state at a time, for a loop that checks
    its states as it goes (the simulator's loop): the compiled bound function of
    :func:`balanced_bounds` evaluated in place on one state (the same function as the mapped
    call's, so the same numbers, without a padded chunk and its buffers per call), the
    Jacobian's eigenvalues only where the bound is not below."""

    def __init__(self, model: GyroRollModel, p):
        self.model, self.p = model, np.asarray(p, float).ravel()
        self._call = BufferedCall(bound_function(model))
        self._x, self._d, p_in, t_in = self._call.inputs
        p_in[:] = self.p
        t_in[:] = balancing(model, tuple(self.p))
        self._out = self._call.outputs[0]

    def fastest(self, x, d, below: float) -> float:
        """``fastest_local_modes(model, p, x[None], d[None], below)[0]`` (1/s)."""
        x, d = np.asarray(x, float), np.asarray(d, float)
        if not (np.isfinite(x).all() and np.isfinite(d).all()):
            return math.inf
        self._x[:] = x
        self._d[:] = d
        self._call.evaluate()
        bound, total = self._out.tolist()
        if math.isfinite(total) and bound <= below:
            return bound
        return float(fastest_local_modes(self.model, self.p, x[None, :], d[None, :])[0])
