"""Structure-exploiting interior-point solver for the RTI's quadratic program, compiled.

The QP is the one OSQP solves (:class:`mpc.nmpc.ocp.QPStructure` with slack bound rows, values
``Px, Ax, q, l, u`` from :mod:`mpc.nmpc.qp_build`): stage Hessian blocks on ``[dz_k, dv_k]``,
linearised dynamics ``dz_{k+1} = A_k dz_k + B_k dv_k + c_k``, the fixed initial step ``dz_0``,
the applied-torque bounds, the soft state bounds with their slacks ``ds_k`` (nodes 1..N) and
the first stage's inner precession bounds, which share stage 1's slacks.

Method: Mehrotra's predictor-corrector primal-dual interior point (S. Mehrotra, "On the
implementation of a primal-dual interior point method", SIAM J. Optim. 2(4), 1992) with the
Newton system of each step solved by a Riccati recursion over the stages (C. V. Rao, S. J.
Wright and J. B. Rawlings, "Application of interior-point methods to model predictive
control", J. Optim. Theory Appl. 99(3), 1998; the approach of HPIPM, G. Frison and M. Diehl,
"HPIPM: a high-performance quadratic programming framework for model predictive control",
IFAC 2020). The inequalities of a stage touch only that stage's variables, so their barrier
terms add to the stage's blocks; each node's two slacks are eliminated on the spot (a 2 x 2
Schur complement), and the recursion runs on ``nx = 4``, ``nu = 1``. Two couplings are
handled exactly: ``dz_0`` is fixed, so stage 0 reduces to the scalar ``dv_0``; the inner rows
couple ``dv_0`` with stage 1's slacks, whose elimination leaves a ``dv_0``-``dz_1`` cross term
that stage 0's scalar solve takes (``dz_1 = B_0 dv_0 + e_0`` there).

Each iteration is one compiled CasADi function (stage functions in SX, mapped over the
horizon, the recursion as ``mapaccum``) evaluated in place; the loop and its stopping test
are the only Python. Same QP, same solution as OSQP's to its tolerance (tested).
"""
from __future__ import annotations

import functools
import math

import casadi as ca
import numpy as np

from gyrostab.models.util.buffered import BufferedCall
from gyrostab.models.util.compile_cache import compiled
from gyrostab.mpc.nmpc.ocp import NS, NX, NZ, Layout, QPStructure

#: Largest number of interior-point iterations; more is a failed solve.
MAX_ITER = 40
#: Stopping test (scaled units): dynamics and inequality residuals (inf-norm) at most
#: ``TOL``; the stationarity residual at most ``TOL`` and the duality gap ``t' mu`` (the
#: objective's distance from the optimum of a convex QP) at most ``GAP_TOL``, both relative to
#: ``1 + max |q|`` (the multipliers of the soft bounds reach the exact-penalty weight, 1000:
#: stationarity is then only good to about 1e-12 of it, measured).
TOL = 1e-8
GAP_TOL = 1e-10
#: A run that ends without meeting the test returns its best iterate as "solved inaccurate"
#: when that one meets this looser one (the same test with every tolerance times 100).
LOOSE = 100.0
#: Fraction of the step to the boundary taken (Mehrotra 1992 sec. 7: 0.95-0.9999).
STEP_FRACTION = 0.995
#: Starting inequality slack and multiplier (scaled units: the data are of order one).
START = 1.0
#: Warm start: the interior point starts from the previous interior-point solution's
#: inequality slacks and multipliers, each raised to at least this (a floor that keeps the
#: start off the boundary; E. A. Yildirim and S. J. Wright, "Warm-start strategies in
#: interior-point methods for linear programming", SIAM J. Optim. 12(3), 2002), the primal
#: step from zero. Measured over 10 s with a 40 deg limit active (50 stages): median
#: iterations 14 -> 6, QP median 2.0 -> 0.68 ms; in the overwhelmed 1.5 m case 17 -> 6; costs
#: equal to 1e-6 relative, no failure, with floors from 1e-4 to 1e-1.
WARM_FLOOR = 1e-3
#: Rows per stage: torque (2), soft bounds (4), slack bounds (2); the terminal node has no
#: torque rows.
M_MID, M_TERM = 8, 6


def _inf_norm(x):
    return ca.mmax(ca.fabs(x))


def _max_step(v, dv):
    """Largest ``a <= 1`` with ``v + a dv >= 0`` (``v > 0``)."""
    return ca.fmin(1.0, ca.mmin(ca.if_else(dv < 0, -v / ca.if_else(dv < 0, dv, -1.0), 1.0)))


class _Stage:
    """Symbols and rows ``G y <= h`` of one stage type (SX), shared by its functions.

    ``kind``: ``"mid"`` (variables ``[dz, dv, ds]``, rows torque, soft, slack bounds) or
    ``"term"`` (``[dz, ds]``, soft and slack bounds)."""

    def __init__(self, kind: str):
        self.kind = kind
        self.nr = NZ if kind == "mid" else NX          # Riccati variables [dz, dv] or [dz]
        n = self.nr + NS
        self.y = ca.SX.sym("y", n)
        self.H = ca.SX.sym("H", self.nr, self.nr)      # cost Hessian on the Riccati variables
        self.q = ca.SX.sym("q", self.nr)
        self.hs = ca.SX.sym("hs", NS)                  # slack Hessian diagonal
        self.gs = ca.SX.sym("gs", NS)                  # slack gradient
        self.U = ca.SX.sym("U", NS)                    # dz_i - ds_i <= U_i
        self.L = ca.SX.sym("L", NS)                    # dz_i + ds_i >= L_i
        self.Sm = ca.SX.sym("Sm", NS)                  # ds_i >= Sm_i
        z, s = self.y[:NX], self.y[self.nr:]
        rows, h = [], []
        if kind == "mid":
            self.g = ca.SX.sym("g")                     # applied torque v - g z_1
            self.tl, self.tu = ca.SX.sym("tl"), ca.SX.sym("tu")
            tq = self.y[NX] - self.g * z[1]
            rows += [tq, -tq]
            h += [self.tu, -self.tl]
        for i in range(NS):
            rows += [z[i] - s[i], -z[i] - s[i]]
            h += [self.U[i], -self.L[i]]
        for i in range(NS):
            rows += [-s[i]]
            h += [-self.Sm[i]]
        self.Gy = ca.vertcat(*rows)
        self.h = ca.vertcat(*h)
        self.G = ca.jacobian(self.Gy, self.y)          # constant in y
        self.m = self.Gy.numel()
        self.t = ca.SX.sym("t", self.m)
        self.mu = ca.SX.sym("mu", self.m)
        self.rc = ca.SX.sym("rc", self.m)              # complementarity right-hand side
        self.data = [ca.reshape(self.H, self.nr * self.nr, 1), self.q, self.hs, self.gs,
                     self.U, self.L, self.Sm]
        if kind == "mid":
            self.data += [self.g, self.tl, self.tu]

    def cost_gradient(self):
        nr = self.nr
        s = self.y[nr:]
        return ca.vertcat(ca.mtimes(self.H, self.y[:nr]) + self.q, self.hs * s + self.gs)

    def residual(self):
        """The rows' residual ``G y + t - h`` at the iterate."""
        return self.Gy + self.t - self.h

    def reduced(self, ess):
        """The Newton system's blocks with the slacks eliminated, which do not depend on the
        complementarity right-hand side: ``(Red, Ainv, Ars)`` (``ess``: diagonal added to the
        slacks from outside)."""
        G, mu, t = self.G, self.mu, self.t
        Ht = ca.diagcat(self.H, ca.diag(self.hs)) + ca.mtimes([G.T, ca.diag(mu / t), G])
        nr = self.nr
        Arr, Ars = Ht[:nr, :nr], Ht[:nr, nr:]
        Ainv = ca.inv(Ht[nr:, nr:] + ca.diag(ess))
        Red = Arr - ca.mtimes([Ars, Ainv, Ars.T])
        return Red, Ainv, Ars

    def reduced_rhs(self, egs, Ainv, Ars):
        """The reduced gradient ``(gred, gsl)`` for the right-hand side ``rc`` (``egs``:
        gradient added to the slacks from outside; ``Ainv``, ``Ars`` of :meth:`reduced`)."""
        t, mu, rc = self.t, self.mu, self.rc
        gt = self.cost_gradient() + ca.mtimes(self.G.T, mu + (rc + mu * self.residual()) / t)
        nr = self.nr
        gsl = gt[nr:] + egs
        gred = gt[:nr] - ca.mtimes([Ars, Ainv, gsl])
        return gred, gsl

    def recover(self, dr, Ainv, Ars, gsl, xs, ri):
        """Slack step, then the inequality slack and multiplier steps, from ``dr``."""
        ds = -ca.mtimes(Ainv, gsl + ca.mtimes(Ars.T, dr) + xs)
        dy = ca.vertcat(dr, ds)
        dt = -ri - ca.mtimes(self.G, dy)
        dmu = (self.rc - self.mu * dt) / self.t
        return dy, dt, dmu


def _mid_functions():
    """The SX functions of a middle stage (1..N-1): ``prep`` (the reduced blocks, which the
    predictor and the corrector share, and the iterate's residuals), ``rhs`` (the reduced
    gradient of one right-hand side), ``rec`` (the steps from the Riccati solution), the
    Riccati step ``back`` and its vector part ``back_rhs`` (for a second right-hand side on the
    same factorisation), and the forward step ``fwd``."""
    st = _Stage("mid")
    ess, egs, ems = ca.SX.sym("ess", NS), ca.SX.sym("egs", NS), ca.SX.sym("ems", NS)
    J = ca.SX.sym("J", NX, NZ)
    c = ca.SX.sym("c", NX)
    znext = ca.SX.sym("zn", NX)
    lam_prev, lam = ca.SX.sym("lp", NX), ca.SX.sym("l", NX)
    Red, Ainv, Ars = st.reduced(ess)
    ri = st.residual()
    y = st.y
    e = ca.mtimes(J, y[:NZ]) + c - znext               # dynamics residual of the iterate
    stat = st.cost_gradient() + ca.mtimes(st.G.T, st.mu)
    stat = stat + ca.vertcat(ca.mtimes(J.T, lam) - ca.vertcat(lam_prev, 0), ems)
    res = ca.vertcat(_inf_norm(e), _inf_norm(ri), _inf_norm(stat), ca.dot(st.t, st.mu))
    ins = st.data + [y, st.t, st.mu, ess, ems, ca.reshape(J, NX * NZ, 1), c, znext,
                     lam_prev, lam]
    prep = ca.Function("ipm_mid_prep", ins,
                       [ca.reshape(Red, NZ * NZ, 1), ca.reshape(Ainv, 4, 1),
                        ca.reshape(Ars, NZ * NS, 1), e, res])
    Ainv_s, Ars_s, gsl_s = ca.SX.sym("Ai", NS, NS), ca.SX.sym("Ars", NZ, NS), ca.SX.sym("gsl", NS)
    gred, gsl = st.reduced_rhs(egs, Ainv_s, Ars_s)
    rhs = ca.Function("ipm_mid_rhs", st.data + [y, st.t, st.mu, st.rc, egs,
                                                ca.reshape(Ainv_s, 4, 1),
                                                ca.reshape(Ars_s, NZ * NS, 1)], [gred, gsl])
    dr, xs = ca.SX.sym("dr", NZ), ca.SX.sym("xs", NS)
    dy, dt, dmu = st.recover(dr, Ainv_s, Ars_s, gsl_s, xs, ri)
    rec_ins = st.data + [y, st.t, st.mu, st.rc, dr, ca.reshape(Ainv_s, 4, 1),
                         ca.reshape(Ars_s, NZ * NS, 1), gsl_s, xs]
    rec = ca.Function("ipm_mid_rec", rec_ins,
                      [dy, dt, dmu, ca.fmin(_max_step(st.t, dt), _max_step(st.mu, dmu))])
    # Riccati step (backward): V_{k+1} = 1/2 z'Pz + p'z -> V_k; accumulator [P(16); p(4)]
    # P is symmetric: it is read from its upper triangle and only the upper triangle of the
    # next one is computed (mirrored), and 1 / Rb is taken once
    acc = ca.SX.sym("acc", NX * NX + NX)
    P = _symmetric(acc[:NX * NX])
    p = acc[NX * NX:]
    Rd, gr = ca.SX.sym("Red", NZ, NZ), ca.SX.sym("gred", NZ)
    ek = ca.SX.sym("e", NX)
    A, B = J[:, :NX], J[:, NX]
    Q, S, R = Rd[:NX, :NX], Rd[NX, :NX], Rd[NX, NX]
    PB = ca.mtimes(P, B)
    Rb = R + ca.dot(B, PB)
    iRb = 1.0 / Rb
    Sb = S + ca.mtimes(PB.T, A)
    K = -Sb * iRb
    PA = ca.mtimes(P, A)
    upper = {}
    for i in range(NX):
        for j in range(i, NX):
            q_ij = Q[i, j] if i == j else 0.5 * (Q[i, j] + Q[j, i])
            upper[i, j] = q_ij + ca.dot(A[:, i], PA[:, j]) - Sb[i] * Sb[j] * iRb
    Pn = ca.SX(NX, NX)
    for i in range(NX):
        for j in range(NX):
            Pn[i, j] = upper[min(i, j), max(i, j)]

    def vector_step(p_next, Sb_, iRb_):
        """``(p_k, kf)``: the value function's linear term and the feedforward."""
        pc = ca.mtimes(P, ek) + p_next
        kf = -(gr[NX] + ca.dot(B, pc)) * iRb_
        return gr[:NX] + ca.mtimes(A.T, pc) + Sb_.T * kf, kf

    pn, kf = vector_step(p, Sb, iRb)
    back = ca.Function("ipm_riccati", [acc, ca.reshape(Rd, NZ * NZ, 1), gr,
                                       ca.reshape(J, NX * NZ, 1), ek],
                       [ca.vertcat(ca.reshape(Pn, NX * NX, 1), pn), ca.vertcat(K.T, kf),
                        ca.vertcat(Sb.T, iRb)])
    # the vector part alone, on the matrices of a previous ``back``: P_{k+1} (in ``acc``'s
    # leading entries) and ``fac = [Sb; 1 / Rb]``
    p_acc, fac = ca.SX.sym("p", NX), ca.SX.sym("fac", NZ)
    pn2, kf2 = vector_step(p_acc, fac[:NX].T, fac[NX])
    back_rhs = ca.Function("ipm_riccati_rhs", [p_acc, acc[:NX * NX], gr,
                                               ca.reshape(J, NX * NZ, 1), ek, fac],
                           [pn2, kf2])
    # forward: dz_{k+1} = A dz + B dv + e, dv = K dz + kf, lam_k = P_{k+1} dz_{k+1} + p_{k+1}
    dz = ca.SX.sym("dz", NX)
    gain = ca.SX.sym("gain", NX + 1)
    accn = ca.SX.sym("accn", NX * NX + NX)
    dv = ca.dot(gain[:NX], dz) + gain[NX]
    dzn = ca.mtimes(A, dz) + B * dv + ek
    lam_k = ca.mtimes(ca.reshape(accn[:NX * NX], NX, NX), dzn) + accn[NX * NX:]
    fwd = ca.Function("ipm_forward", [dz, gain, ca.reshape(J, NX * NZ, 1), ek, accn],
                      [dzn, dv, lam_k])
    return prep, rhs, rec, back, back_rhs, fwd, st


def _term_functions():
    """``prep`` (the reduced blocks and residuals), ``rhs`` and ``rec`` of the terminal node
    (SX)."""
    st = _Stage("term")
    lam_prev = ca.SX.sym("lp", NX)
    zero = ca.DM.zeros(NS)
    Red, Ainv, Ars = st.reduced(zero)
    ri = st.residual()
    stat = st.cost_gradient() + ca.mtimes(st.G.T, st.mu) - ca.vertcat(lam_prev, zero)
    res = ca.vertcat(0.0, _inf_norm(ri), _inf_norm(stat), ca.dot(st.t, st.mu))
    ins = st.data + [st.y, st.t, st.mu, lam_prev]
    prep = ca.Function("ipm_term_prep", ins, [
        ca.reshape(0.5 * (Red + Red.T), NX * NX, 1), ca.reshape(Ainv, 4, 1),
        ca.reshape(Ars, NX * NS, 1), res])
    Ainv_s, Ars_s, gsl_s = ca.SX.sym("Ai", NS, NS), ca.SX.sym("Ars", NX, NS), ca.SX.sym("gsl", NS)
    gred, gsl = st.reduced_rhs(zero, Ainv_s, Ars_s)
    rhs = ca.Function("ipm_term_rhs", st.data + [st.y, st.t, st.mu, st.rc,
                                                 ca.reshape(Ainv_s, 4, 1),
                                                 ca.reshape(Ars_s, NX * NS, 1)], [gred, gsl])
    dr = ca.SX.sym("dr", NX)
    dy, dt, dmu = st.recover(dr, Ainv_s, Ars_s, gsl_s, zero, ri)
    rec = ca.Function("ipm_term_rec", st.data + [st.y, st.t, st.mu, st.rc, dr,
                                                 ca.reshape(Ainv_s, 4, 1),
                                                 ca.reshape(Ars_s, NX * NS, 1), gsl_s],
                      [dy, dt, dmu, ca.fmin(_max_step(st.t, dt), _max_step(st.mu, dmu))])
    return prep, rhs, rec, st


def _zero_functions(ni: int):
    """Stage 0: the scalar ``dv_0`` (``dz_0 = d0`` fixed) with its torque rows and the
    ``2 ni`` inner rows, which also hold stage 1's slacks ``s1`` (SX).

    ``pre`` gives the stage's own Newton terms and what it adds to stage 1's slacks;
    ``solve`` takes stage 1's slack elimination and the cost-to-go ``V_1`` and returns
    ``dv_0``, ``dz_1``, the multiplier ``lam_0`` and the slack term ``X dv_0`` for stage 1;
    ``rec`` gives the rows' slack and multiplier steps."""
    H0, q0 = ca.SX.sym("H0", NZ, NZ), ca.SX.sym("q0", NZ)
    d0, g = ca.SX.sym("d0", NX), ca.SX.sym("g")
    tl, tu = ca.SX.sym("tl"), ca.SX.sym("tu")
    Jr = ca.SX.sym("Jr", 2 * ni, NZ)
    Uin, Lin = ca.SX.sym("Uin", 2 * ni), ca.SX.sym("Lin", 2 * ni)
    J0, c0 = ca.SX.sym("J0", NX, NZ), ca.SX.sym("c0", NX)
    v0, s1, z1 = ca.SX.sym("v0"), ca.SX.sym("s1", NS), ca.SX.sym("z1", NX)
    lam0 = ca.SX.sym("lam0", NX)
    # rows over u = [v0, s1_0, s1_1]
    u = ca.vertcat(v0, s1)
    rows = [v0 - g * d0[1], -(v0 - g * d0[1])]
    h = [tu, -tl]
    # inner rows: rates use the rate slack, then angles the angle's
    vals = [ca.dot(Jr[j, :NX].T, d0) + Jr[j, NX] * v0 for j in range(2 * ni)]
    slacks = [s1[1] if j < ni else s1[0] for j in range(2 * ni)]
    rows += [val - sj for val, sj in zip(vals, slacks, strict=True)]
    h += [Uin[j] for j in range(2 * ni)]
    rows += [-val - sj for val, sj in zip(vals, slacks, strict=True)]
    h += [-Lin[j] for j in range(2 * ni)]
    Gu, hv = ca.vertcat(*rows), ca.vertcat(*h)
    G = ca.jacobian(Gu, u)
    m = Gu.numel()
    t, mu, rc = ca.SX.sym("t", m), ca.SX.sym("mu", m), ca.SX.sym("rc", m)
    ri = Gu + t - hv
    Ht = ca.mtimes([G.T, ca.diag(mu / t), G])
    gt = ca.mtimes(G.T, mu + (rc + mu * ri) / t)
    w0 = ca.vertcat(d0, v0)
    cost_v = ca.mtimes(H0[NX, :], w0) + q0[NX]
    hvv = H0[NX, NX] + Ht[0, 0]
    gv = cost_v + gt[0]
    X = Ht[0, 1:].T                                  # dv_0 - s1 cross terms
    ess = ca.diag(Ht[1:, 1:])
    egs = gt[1:]
    ems = ca.mtimes(G[:, 1:].T, mu)
    e0 = ca.mtimes(J0, w0) + c0 - z1
    stat_v = cost_v + ca.dot(G[:, 0], mu) + ca.dot(J0[:, NX], lam0)
    res = ca.vertcat(_inf_norm(e0), _inf_norm(ri), ca.fabs(stat_v), ca.dot(t, mu))
    data = [H0, q0, d0, g, tl, tu, Jr, Uin, Lin, J0, c0]
    pre = ca.Function("ipm_zero_pre", data + [v0, s1, z1, lam0, t, mu, rc],
                      [ca.vertcat(hvv, gv, X), ess, egs, ems, e0, res])
    # the solve of dv_0 with stage 1's slacks eliminated and V_1 (see the module docstring)
    own = ca.SX.sym("own", 1 + 1 + NS)
    hvv_s, gv_s, X_s = own[0], own[1], own[2:]
    Ainv1, Ars1, gsl1 = ca.SX.sym("Ai", NS, NS), ca.SX.sym("Ars", NZ, NS), ca.SX.sym("gsl", NS)
    acc1 = ca.SX.sym("acc1", NX * NX + NX)
    P1, p1 = ca.reshape(acc1[:NX * NX], NX, NX), acc1[NX * NX:]
    e0s = ca.SX.sym("e0", NX)
    B0 = J0[:, NX]
    a = hvv_s - ca.mtimes([X_s.T, Ainv1, X_s])
    b = gv_s - ca.mtimes([X_s.T, Ainv1, gsl1])
    Xz = -ca.mtimes([X_s.T, Ainv1, Ars1[:NX, :].T])          # 1 x 4: dv_0 dz_1 cross term
    PB = ca.mtimes(P1, B0)
    dv0 = -(b + ca.mtimes(Xz, e0s) + ca.dot(B0, ca.mtimes(P1, e0s) + p1)) / (
        a + 2 * ca.mtimes(Xz, B0) + ca.dot(B0, PB))
    dz1 = B0 * dv0 + e0s
    lam = ca.mtimes(P1, dz1) + p1 + Xz.T * dv0
    solve = ca.Function("ipm_zero_solve", [own, ca.reshape(Ainv1, 4, 1),
                                           ca.reshape(Ars1, NZ * NS, 1), gsl1, acc1,
                                           ca.reshape(J0, NX * NZ, 1), e0s],
                        [dv0, dz1, lam, X_s * dv0])
    du = ca.SX.sym("du", 1 + NS)
    dt = -ri - ca.mtimes(G, du)
    dmu = (rc - mu * dt) / t
    rec = ca.Function("ipm_zero_rec", data + [v0, s1, z1, lam0, t, mu, rc, du],
                      [dt, dmu, ca.fmin(_max_step(t, dt), _max_step(mu, dmu))])
    return pre, solve, rec, m


def _symmetric(flat):
    """The symmetric ``NX x NX`` matrix whose upper triangle is that of the column-major
    ``flat`` (its lower triangle is not read)."""
    n = int(round(flat.numel() ** 0.5))
    M = ca.SX(n, n)
    for i in range(n):
        for j in range(n):
            M[i, j] = flat[min(i, j) + n * max(i, j)]
    return M


def _cols(x, idx):
    return x[:, [int(i) for i in idx]] if len(idx) else ca.MX(x.size1(), 0)


@functools.lru_cache(maxsize=16)
def _functions(N: int, ni: int):
    """The unpacking and iteration functions for ``N`` stages and ``ni`` inner periods
    (MX around the SX stage functions; compiled by the caller)."""
    if N < 2:
        raise ValueError("the Riccati QP solver needs at least 2 stages")
    prep_m, rhs_m, rec_m, back, back_rhs, fwd, _ = _mid_functions()
    prep_t, rhs_t, rec_t, _ = _term_functions()
    pre0, solve0, rec0, m0 = _zero_functions(ni)
    n = N - 1
    # -- problem data -------------------------------------------------------------------
    Hm, qm = ca.MX.sym("Hm", NZ * NZ, n), ca.MX.sym("qm", NZ, n)
    H0, q0 = ca.MX.sym("H0", NZ * NZ), ca.MX.sym("q0", NZ)
    Pt, qN = ca.MX.sym("Pt", NX * NX), ca.MX.sym("qN", NX)
    hs, gs = ca.MX.sym("hs", NS, N), ca.MX.sym("gs", NS, N)
    U, L, Sm = ca.MX.sym("U", NS, N), ca.MX.sym("L", NS, N), ca.MX.sym("Sm", NS, N)
    tl, tu = ca.MX.sym("tl", 1, N), ca.MX.sym("tu", 1, N)
    J, c = ca.MX.sym("J", NX * NZ, N), ca.MX.sym("c", NX, N)
    d0, g = ca.MX.sym("d0", NX), ca.MX.sym("g")
    Jr, Uin, Lin = ca.MX.sym("Jr", 2 * ni * NZ), ca.MX.sym("Uin", 2 * ni), ca.MX.sym("Lin", 2 * ni)
    data = [Hm, qm, H0, q0, Pt, qN, hs, gs, U, L, Sm, tl, tu, J, c, d0, g, Jr, Uin, Lin]
    # -- iterate, flat: v (N), z (4N), s (2N), lam (4N), t0, mu0 (m0), tm, mum (8n), tN, muN (6)
    sizes = [N, NX * N, NS * N, NX * N, m0, m0, M_MID * n, M_MID * n, M_TERM, M_TERM]
    it = ca.MX.sym("it", sum(sizes))
    parts = ca.vertsplit(it, list(np.cumsum([0] + sizes)))
    v = parts[0].T
    z = ca.reshape(parts[1], NX, N)
    s = ca.reshape(parts[2], NS, N)
    lam = ca.reshape(parts[3], NX, N)
    t0, mu0 = parts[4], parts[5]
    tm, mum = ca.reshape(parts[6], M_MID, n), ca.reshape(parts[7], M_MID, n)
    tN, muN = parts[8], parts[9]
    Jr_m = ca.reshape(Jr, 2 * ni, NZ)
    data0 = [ca.reshape(H0, NZ, NZ), q0, d0, g, tl[0], tu[0], Jr_m, Uin, Lin,
             ca.reshape(J[:, 0], NX, NZ), c[:, 0]]
    iter0 = [v[0], s[:, 0], z[:, 0], lam[:, 0], t0, mu0]
    ym = ca.vertcat(z[:, :n], v[1:N], s[:, :n])
    mid_data = [Hm, qm, hs[:, :n], gs[:, :n], U[:, :n], L[:, :n], Sm[:, :n],
                ca.repmat(g, 1, n), tl[1:N], tu[1:N]]
    term_data = [Pt, qN, hs[:, n], gs[:, n], U[:, n], L[:, n], Sm[:, n]]
    yN = ca.vertcat(z[:, n], s[:, n])
    rev = list(range(n - 1, -1, -1))
    pad = ca.MX.zeros(NS, n - 1)

    # the reduced blocks and residuals of every stage (no right-hand side in them): one
    # evaluation serves the predictor and the corrector
    own_a, ess, egs_a, ems, e0, res0 = pre0(*data0, *iter0, -t0 * mu0)
    Red, Ainv, Ars, em, resm = prep_m.map(n)(
        *mid_data, ym, tm, mum, ca.horzcat(ess, pad), ca.horzcat(ems, pad), J[:, 1:],
        c[:, 1:], z[:, 1:], lam[:, :n], lam[:, 1:])
    RedN, AinvN, ArsN, resN = prep_t(*term_data, yN, tN, muN, lam[:, n])
    res = ca.vertcat(*[ca.fmax(ca.fmax(res0[i], resN[i]), ca.mmax(resm[i, :]))
                       for i in range(3)], res0[3] + resN[3] + ca.sum2(resm[3, :]))
    Red_rev, J_rev, e_rev = _cols(Red, rev), _cols(J[:, 1:], rev), _cols(em, rev)
    factor = {}

    def newton(own, egs, rc0, rcm, rcN):
        """One Newton step for the complementarity right-hand sides (stage 0's ``own`` and
        ``egs`` from ``pre0`` with ``rc0``): (DZ, DV, DS, LAM, steps of t and mu, largest
        step). The first call factorises (the Riccati recursion's matrices), a second one
        reuses that factorisation and runs only the recursion's vector part."""
        gred, gsl = rhs_m.map(n)(*mid_data, ym, tm, mum, rcm, ca.horzcat(egs, pad), Ainv, Ars)
        gredN, gslN = rhs_t(*term_data, yN, tN, muN, rcN, AinvN, ArsN)
        accN = ca.vertcat(RedN, gredN)
        if not factor:
            accs, gains_rev, facs_rev = back.mapaccum(n)(accN, Red_rev, _cols(gred, rev),
                                                         J_rev, e_rev)
            factor.update(P=accs[:NX * NX, :], K=gains_rev[:NX, :], fac=facs_rev)
        else:
            P_next = ca.horzcat(RedN, factor["P"][:, :n - 1])
            ps, kfs = back_rhs.mapaccum(n)(gredN, P_next, _cols(gred, rev), J_rev, e_rev,
                                            factor["fac"])
            accs = ca.vertcat(factor["P"], ps)
            gains_rev = ca.vertcat(factor["K"], kfs)
        acc_next = ca.horzcat(_cols(accs, list(range(n - 2, -1, -1))), accN)
        dv0, dz1, lam0, xs1 = solve0(own, Ainv[:, 0], Ars[:, 0], gsl[:, 0], accs[:, n - 1],
                                     J[:, 0], e0)
        dzs, dvs, lams = fwd.mapaccum(n)(dz1, _cols(gains_rev, rev), J[:, 1:], em, acc_next)
        DZ = ca.horzcat(dz1, dzs)
        DV = ca.horzcat(dv0, dvs)
        LAM = ca.horzcat(lam0, lams)
        dr = ca.vertcat(DZ[:, :n], DV[1:N])
        dym, dtm, dmum, am = rec_m.map(n)(*mid_data, ym, tm, mum, rcm, dr, Ainv, Ars, gsl,
                                           ca.horzcat(xs1, pad))
        dyN, dtN, dmuN, aN = rec_t(*term_data, yN, tN, muN, rcN, DZ[:, n], AinvN, ArsN,
                                   gslN)
        DS = ca.horzcat(dym[NZ:, :], dyN[NX:])
        dt0, dmu0, a0 = rec0(*data0, *iter0, rc0, ca.vertcat(dv0, DS[:, 0]))
        alpha = ca.fmin(ca.fmin(a0, aN), ca.mmin(am))
        return DZ, DV, DS, LAM, (dt0, dmu0, dtm, dmum, dtN, dmuN), alpha

    m_total = m0 + M_MID * n + M_TERM
    tmu0, tmum, tmuN = -t0 * mu0, -tm * mum, -tN * muN
    _, _, _, _, daff, a_aff = newton(own_a, egs_a, tmu0, tmum, tmuN)
    dt0a, dmu0a, dtma, dmuma, dtNa, dmuNa = daff
    mu_bar = res[3] / m_total

    def comp(t_, mu_, dt_, dmu_):
        return ca.sum1(ca.vec((t_ + a_aff * dt_) * (mu_ + a_aff * dmu_)))

    mu_aff = (comp(t0, mu0, dt0a, dmu0a) + comp(tm, mum, dtma, dmuma)
              + comp(tN, muN, dtNa, dmuNa)) / m_total
    sigma = ca.fmin(1.0, (mu_aff / mu_bar) ** 3)
    tgt = sigma * mu_bar
    rc0 = tmu0 + tgt - dt0a * dmu0a
    own_c, _, egs_c, _, _, _ = pre0(*data0, *iter0, rc0)
    DZ, DV, DS, LAM, d, amax = newton(own_c, egs_c, rc0, tmum + tgt - dtma * dmuma,
                                      tmuN + tgt - dtNa * dmuNa)
    a = ca.fmin(1.0, STEP_FRACTION * amax)
    dt0, dmu0, dtm, dmum, dtN, dmuN = d
    new = ca.vertcat(
        (v + a * DV).T, ca.vec(z + a * DZ), ca.vec(s + a * DS), ca.vec(lam + a * (LAM - lam)),
        t0 + a * dt0, mu0 + a * dmu0, ca.vec(tm + a * dtm), ca.vec(mum + a * dmum),
        tN + a * dtN, muN + a * dmuN)
    step = ca.Function("ipm_iteration", data + [it], [new, ca.vertcat(res[:3], mu_bar, a, sigma)])
    guess = _guess_function(data, back, fwd, solve0)
    return step, guess, sizes, m_total


def _layout_order(N: int) -> np.ndarray:
    """Indices into ``[dz_0, dv_0..dv_{N-1}, dz_1..dz_N, ds_1..ds_N]`` (the solver's own
    order, node by node) that give the QP's layout (:class:`mpc.nmpc.ocp.Layout`)."""
    lay = Layout(N)
    pos = np.concatenate([lay.z_all[0], lay.v_all, lay.z_all[1:].ravel(), lay.s_all.ravel()])
    return np.argsort(pos)


def _guess_function(data, back, fwd, solve0) -> ca.Function:
    """The active-set guess: every slack at its bound (``ds = -S``, no soft bound violated),
    every other row inactive. The equality-constrained QP that leaves is one Riccati pass
    (the same stage functions with no barrier terms); outputs the step, the multipliers,
    the largest violation of the inactive rows and the smallest multiplier of the active
    ones. Both within tolerance satisfy the QP's KKT conditions: the guess is the solution
    (Nocedal & Wright, "Numerical Optimization", 2nd ed., sec. 16.5, the working-set check of
    active-set methods). The third output is ``[worst, smallest multiplier, sum of the step]``
    (the last not finite where the step is not)."""
    Hm, qm, H0, q0, Pt, qN, hs, gs, U, L, Sm, tl, tu, J, c, d0, g, Jr, Uin, Lin = data
    N = J.size2()
    n = N - 1
    rev = list(range(n - 1, -1, -1))
    accN = ca.vertcat(Pt, qN)
    accs, gains_rev, _ = back.mapaccum(n)(accN, _cols(Hm, rev), _cols(qm, rev),
                                       _cols(J[:, 1:], rev), _cols(c[:, 1:], rev))
    acc_next = ca.horzcat(_cols(accs, list(range(n - 2, -1, -1))), accN)
    H0m = ca.reshape(H0, NZ, NZ)
    own = ca.vertcat(H0m[NX, NX], ca.mtimes(H0m[NX, :NX], d0) + q0[NX], ca.MX.zeros(NS))
    J0 = ca.reshape(J[:, 0], NX, NZ)
    e0 = ca.mtimes(J0[:, :NX], d0) + c[:, 0]
    eye = ca.MX(ca.DM.eye(NS))
    dv0, dz1, lam0, _ = solve0(own, ca.vec(eye), ca.MX.zeros(NZ * NS), ca.MX.zeros(NS),
                               accs[:, n - 1], J[:, 0], e0)
    dzs, dvs, lams = fwd.mapaccum(n)(dz1, _cols(gains_rev, rev), J[:, 1:], c[:, 1:], acc_next)
    Z = ca.horzcat(dz1, dzs)                      # dz_1 .. dz_N
    V = ca.horzcat(dv0, dvs)                      # dv_0 .. dv_{N-1}
    LAM = ca.horzcat(lam0, lams)
    ds = Sm                                       # the slacks at their bounds
    zfirst = ca.horzcat(d0[1], Z[1, :n])          # dz_k,1 for k = 0..N-1
    tq = V - g * zfirst
    viol = [tq - tu, tl - tq, Z[:NS, :] - ds - U, L - Z[:NS, :] - ds]
    ni = Jr.numel() // NZ
    if ni:
        Jrm = ca.reshape(Jr, ni, NZ)
        r_in = ca.mtimes(Jrm, ca.vertcat(d0, dv0))
        k = ni // 2
        s_in = ca.vertcat(ca.repmat(ds[1, 0], k, 1), ca.repmat(ds[0, 0], k, 1))
        viol += [r_in - s_in - Uin, Lin - r_in - s_in]
    worst = ca.mmax(ca.vertcat(*[ca.vec(x) for x in viol]))
    mu_s = hs * ds + gs                           # multipliers of the slack bounds
    # the step in the QP's own layout (mpc.nmpc.ocp.Layout), then the multipliers
    src = ca.vertcat(d0, V.T, ca.vec(Z), ca.vec(ds))
    x = src[[int(i) for i in _layout_order(N)]]
    return ca.Function("ipm_guess", data, [x, ca.vec(LAM),
                                           ca.vertcat(worst, ca.mmin(mu_s), ca.sum1(x))])


def _unpack_function(qs: QPStructure) -> ca.Function:
    """``(Px, Ax, q, l, u) -> stage data`` of :func:`_functions` (gathers on the fixed
    pattern of ``qs``, which must be OSQP's: upper-triangular Hessian, slack bound rows)."""
    if not qs.bound_rows:
        raise ValueError("the Riccati QP solver takes the QP with slack bound rows")
    N, L, ni = qs.N, qs.layout, qs.n_inner
    pos_P = {int(sv): i for i, sv in enumerate(qs.P_src)}
    pos_A = {int(sv): int(i) for i, sv in zip(np.flatnonzero(qs.A_is_jac), qs.A_jac_src,
                                              strict=True)}

    def hblock(base, k, n):
        return [pos_P[base + k * n * n + min(a, b) * n + max(a, b)]
                for b in range(n) for a in range(n)]          # column-major

    Px, Ax = ca.MX.sym("Px", qs.P_src.size), ca.MX.sym("Ax", qs.A_indices.size)
    q, lo, up = ca.MX.sym("q", qs.nw), ca.MX.sym("l", qs.m), ca.MX.sym("u", qs.m)

    def take(x, idx, shape):
        """``x[idx]`` reshaped column-major to ``shape``: ``idx`` (columns x rows) lists
        each column's entries in turn (stage by stage)."""
        idx = [int(i) for i in np.asarray(idx).ravel()]
        return ca.reshape(x[idx], *shape)

    Hm = take(Px, [hblock(0, k, NZ) for k in range(1, N)], (NZ * NZ, N - 1))
    H0 = take(Px, hblock(0, 0, NZ), (NZ * NZ, 1))
    Pt = take(Px, hblock(NZ * NZ * N, 0, NX), (NX * NX, 1))
    base = NZ * NZ * N + NX * NX
    hs = take(Px, [pos_P[base + j] for j in range(NS * N)], (NS, N))
    qb = L.stage_block
    qm = take(q, qb[1:], (NZ, N - 1))
    q0 = take(q, qb[0], (NZ, 1))
    qN = take(q, L.z_all[N], (NX, 1))
    gs = take(q, L.s_all, (NS, N))
    nJ = NX * NZ * N
    J = take(Ax, [pos_A[i] for i in range(nJ)], (NX * NZ, N))
    n_out = 2 * ni
    Jr = (take(Ax, [pos_A[nJ + i] for i in range(NZ * n_out)], (NZ * n_out, 1)) if ni
          else ca.MX(0, 1))
    c = -take(lo, qs.dyn_rows.reshape(N, NX), (NX, N))
    d0 = take(lo, qs.init_rows, (NX, 1))
    U = take(up, qs.soft_up_rows.reshape(N, NS), (NS, N))
    Lb = take(lo, qs.soft_lo_rows.reshape(N, NS), (NS, N))
    Sm = take(lo, qs.s_rows.reshape(N, NS), (NS, N))
    tl, tu = take(lo, qs.torque_rows, (1, N)), take(up, qs.torque_rows, (1, N))
    Uin = take(up, qs.inner_up_rows, (n_out, 1)) if ni else ca.MX(0, 1)
    Lin = take(lo, qs.inner_lo_rows, (n_out, 1)) if ni else ca.MX(0, 1)
    outs = [Hm, qm, H0, q0, Pt, qN, hs, gs, U, Lb, Sm, tl, tu, J, c, d0, Jr, Uin, Lin]
    scale = 1.0 + ca.mmax(ca.fabs(q))                 # the stopping test's scale
    return ca.Function("ipm_unpack", [Px, Ax, q, lo, up], outs + [scale])


def solution_function(N: int, ni: int) -> ca.Function:
    """``(it, d0) -> (x, lam)``: the step in the QP's layout (:class:`mpc.nmpc.ocp.Layout`)
    and the dynamics multipliers from the interior point's flat iterate ``it`` (v, z, s, lam
    first) and the fixed first step ``d0`` (the guess's order, :func:`_layout_order`)."""
    n, m0 = N - 1, _zero_functions(ni)[3]
    it = ca.SX.sym("it", N + 2 * NX * N + NS * N + 2 * (m0 + M_MID * n + M_TERM))
    d0 = ca.SX.sym("d0", NX)
    nv = N + NX * N + NS * N
    src = ca.vertcat(d0, it[:nv])
    x = src[[int(i) for i in _layout_order(N)]]
    return ca.Function("ipm_solution", [it, d0], [x, it[nv:nv + NX * N]], ["it", "d0"],
                       ["x", "lam"])


class RiccatiQP:
    """The RTI's QP (on the pattern of ``qs``; ``damping`` the scaled torque coefficient
    ``g``) solved by the interior point of this module: :meth:`solve` takes OSQP's value
    vectors and gives the step ``x`` (layout of :class:`mpc.nmpc.ocp.Layout`) and the dynamics
    multipliers (OSQP's sign), or None with a status.

    With ``data`` (the 19 arrays of :func:`_unpack_function`'s outputs, written by a compiled
    call that builds and unpacks the QP in one, :func:`mpc.nmpc.step_functions.rti_qp_function`)
    the solver reads them in place: :meth:`guess` and :meth:`interior_point` then solve the
    QP those arrays hold."""

    def __init__(self, qs: QPStructure, damping: float, data: list | None = None):
        self.qs, self.N, self.ni = qs, qs.N, qs.n_inner
        step, guess, self.sizes, self.m_total = _functions(qs.N, qs.n_inner)
        # loops kept (compile_cache.compiled): one library per horizon compiles in seconds
        self._unpack = None
        if data is None:
            self._unpack = BufferedCall(compiled(_unpack_function(qs), expand=False))
            data = self._unpack.outputs[:-1]
        self._data = list(data)
        self._step = BufferedCall(compiled(step, expand=False))
        self._guess = BufferedCall(compiled(guess, expand=False))
        solution = solution_function(qs.N, qs.n_inner)
        #: The uncompiled functions and whether each is compiled expanded
        #: (:func:`models.util.compile_cache.generated_form`).
        self.sources = {"ipm_guess": (guess, False), "ipm_iteration": (step, False),
                        "ipm_solution": (solution, True)}
        # the unpacked data are the iteration's and the guess's inputs (same arrays; g is
        # input 16)
        for call in (self._step, self._guess):
            outs = iter(self._data)
            for i in range(len(self._data) + 1):
                if i == 16:
                    call.inputs[i][0] = damping
                    continue
                call.bind_input(i, next(outs))
        self._solution = None
        self._it = self._step.inputs[-1]
        self._new, self._info = self._step.outputs
        off = np.cumsum([0] + self.sizes)
        self._tmu = np.concatenate([np.arange(off[i], off[i + 1]) for i in range(4, 10)])
        #: The inequality slacks and multipliers: the iterate's tail (a slice, no gather).
        self._tmu_tail = slice(int(self._tmu[0]), None)
        if not np.array_equal(self._tmu, np.arange(self._tmu[0], off[-1])):
            raise AssertionError("the slacks and multipliers are not the iterate's tail")
        N = qs.N
        self._order = _layout_order(N)
        self._off = off
        self.iterations = 0
        self.guessed = False
        self._warm = None
        self.last_info = np.zeros(6)
        self._lam_slice = slice(off[3], off[3] + NX * N)

    def reset(self) -> None:
        """Forget the warm start (a new closed-loop run starts as the first one did)."""
        self._warm = None

    def ipm_constants(self) -> dict:
        """The interior point's layout and settings for a caller of its compiled functions
        (the exported C controller): the flat iterate's length ``it_n``, where its
        inequality slacks and multipliers start (``tmu0``; they run to its end), the number
        of inequality rows ``m_total``."""
        if not np.array_equal(self._tmu, np.arange(self._tmu[0], self._off[-1])):
            raise AssertionError("the slacks and multipliers are not the iterate's tail")
        return {"it_n": int(self._off[-1]), "tmu0": int(self._tmu[0]),
                "m_total": int(self.m_total)}

    def bind(self, Px, Ax, q, lo, up) -> None:
        """Read the QP's values from these arrays (the compiled build's outputs) in place."""
        for i, a in enumerate((Px, Ax, q, lo, up)):
            self._unpack.bind_input(i, a)

    def solve(self, Px, Ax, q, lo, up) -> tuple:
        """``(ok, status, x, y_dyn, iterations)`` for the QP with these values (``x`` may be
        the solver's own buffer, valid until the next solve)."""
        un = self._unpack
        for buf, a in zip(un.inputs, (Px, Ax, q, lo, up), strict=True):
            if a is not buf:                    # bound to the build's outputs: no copy
                buf[:] = a
        un()
        scale = float(un.outputs[-1][0])
        # C's fmax skips a NaN, so q and the guess are summed to find one
        if not math.isfinite(float(q.sum())):
            return False, "non-finite QP data", None, None, 0
        x, lam = self.guess()
        if x is not None:
            return True, "solved", x, lam.copy(), 0
        ok, status, it, k = self.interior_point(scale)
        if not ok:
            return False, status, None, None, k
        return True, status, self._to_x(it), it[self._lam_slice].copy(), k

    def guess(self) -> tuple:
        """The active-set guess on the bound data: ``(x, lam)`` (the guess's own buffers)
        when it is the QP's solution, else ``(None, None)``."""
        if self.guess_holds():
            return tuple(self._guess.outputs[:2])
        return None, None

    def guess_holds(self) -> bool:
        """Evaluate the active-set guess on the bound data; whether it is the QP's solution
        (then :meth:`guess_outputs` hold its step and multipliers)."""
        self._guess.evaluate()
        worst, mu_min, total = self._guess.outputs[2].tolist()
        self.guessed = worst <= TOL and mu_min >= -TOL and math.isfinite(total)
        if self.guessed:
            self.iterations = 0
        return self.guessed

    def guess_outputs(self) -> tuple:
        """The guess's step and multiplier buffers ``(x, lam)`` (valid after a guess)."""
        return tuple(self._guess.outputs[:2])

    def interior_point(self, scale: float) -> tuple:
        """The interior point on the bound data (``scale``: the stopping test's, ``1 + max
        |q|``), warm-started as the module says: ``(ok, status, it, iterations)`` with ``it``
        the flat iterate it ends on (the solver's buffer or a copy)."""
        it = self._it
        it[:] = 0.0
        tmu = self._tmu_tail
        if self._warm is not None:     # the last interior-point solution's t and mu
            np.maximum(self._warm, WARM_FLOOR, out=it[tmu])
        else:
            it[tmu] = START
        status = "max iterations"
        t0, t1 = TOL, TOL
        t2, t3 = TOL * scale, GAP_TOL * scale / self.m_total
        best, best_it = math.inf, None
        evaluate, info, new = self._step.evaluate, self._info, self._new
        k = 0
        # the loop's arithmetic on Python floats (the four ratios are numpy's to the bit):
        # a few microseconds less per iteration than array operations
        for k in range(MAX_ITER + 1):
            self.iterations = k
            evaluate()
            r0, r1, r2, r3, a, _ = info.tolist()
            # the worst of the four tests as a multiple of its tolerance (NaN: not solved;
            # the ratios are not negative, so their sum is NaN exactly when one is)
            q0, q1, q2, q3 = r0 / t0, r1 / t1, r2 / t2, r3 / t3
            merit = max(q0, q1, q2, q3)
            if math.isnan(q0 + q1 + q2 + q3):
                merit = math.nan
            elif merit <= 1.0:
                status = "solved"
                break
            if not math.isfinite(a) or math.isnan(merit):
                status = "non-finite step"
                break
            if merit < best:
                best, best_it = merit, it.copy()
            it[:] = new
        self.last_info = info.copy()
        if status == "max iterations" and best <= LOOSE:
            status = "solved inaccurate"
            it = best_it
        if status not in ("solved", "solved inaccurate"):
            self._warm = None
            return False, status, None, k
        self._warm = it[tmu].copy()
        return True, status, it, k

    def _solution_call(self) -> BufferedCall:
        if self._solution is None:
            self._solution = BufferedCall(compiled(self.sources["ipm_solution"][0]))
            self._solution.bind_input(1, self._data[15])      # d0, the fixed first step
        return self._solution

    def solution(self, it: np.ndarray) -> tuple:
        """``(x, lam)`` of the flat iterate ``it`` from the compiled :func:`solution_function`
        (its output buffers, :meth:`solution_outputs`)."""
        sol = self._solution_call()
        sol.inputs[0][:] = it
        sol.evaluate()
        return tuple(sol.outputs)

    def solution_outputs(self) -> tuple:
        """The buffers ``(x, lam)`` that :meth:`solution` writes."""
        return tuple(self._solution_call().outputs)

    def _to_x(self, it: np.ndarray) -> np.ndarray:
        """The step in the QP's layout from the flat iterate ``it`` (v, z, s first), with the
        same order as the guess's (:func:`_layout_order`)."""
        d0 = self._data[15]                               # the fixed first step
        return np.concatenate([d0, it[:self._off[3]]])[self._order]
