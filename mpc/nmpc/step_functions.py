"""The compiled functions of one ``riccati-rti`` step besides the observer's: the shift of the
iterate, the QP's build and unpacking in one call, and the accept of a QP step.

Together with the observer's update and prediction (:mod:`mpc.observer.step`) and the Riccati
QP's guess, interior-point iteration and solution (:mod:`mpc.nmpc.riccati_qp`) they are the
whole numerical step of the controller: :class:`mpc.nmpc.rti.RTISolver` evaluates them in
place from Python, and the exported C library (:mod:`mpc.nmpc.export`) calls the same
functions, generated to C, from its driver, so both give the same numbers.
"""
from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from gyrostab.models.dynamics.model import ND, NP
from gyrostab.mpc.nmpc.ocp import NS, NX, NZ, Layout, QPStructure

#: Shift lengths accepted by :func:`shift_function`, as multiples of the stage length: up to
#: one stage, and a rounding's worth more (``t - t_prev`` of a period equal to the stage).
SHIFT_SLACK = 1e-9


def shift_function(N: int, h: float) -> ca.Function:
    """``(w, lam, s) -> (w_s, lam_s)``: the iterate advanced by ``s`` seconds on ``N`` stages
    of ``h`` s, for ``0 <= s <= h (1 + SHIFT_SLACK)``: node, stage and slack values each
    interpolated linearly on their own grid, ``(1 - a) x_j + a x_{j+1}`` with ``a = min(s /
    h, 1)``, the last one held (:class:`mpc.nmpc.rti.FlatShift` on a uniform grid, to
    rounding). ``lam`` (4N) the dynamics multipliers stage by stage."""
    L = Layout(N)
    w, lam, s = ca.SX.sym("w", L.nw), ca.SX.sym("lam", NX * N), ca.SX.sym("s")
    a = ca.fmin(s / h, 1.0)
    b = 1.0 - a
    out = [w[i] for i in range(L.nw)]

    def shift(values, target, rows):
        """Rows ``rows`` (index array, one row per grid point) of ``values`` shifted into
        ``target`` (a list)."""
        n = len(rows)
        for j in range(n - 1):
            for i0, i1 in zip(rows[j], rows[j + 1], strict=True):
                target[int(i0)] = b * values[int(i0)] + a * values[int(i1)]

    shift(w, out, L.z_all)
    shift(w, out, L.v_all.reshape(-1, 1))
    shift(w, out, L.s_all)
    lam_out = [lam[i] for i in range(NX * N)]
    shift(lam, lam_out, [[NX * k + i for i in range(NX)] for k in range(N)])
    return ca.Function("rti_shift", [w, lam, s], [ca.vertcat(*out), ca.vertcat(*lam_out)],
                       ["w", "lam", "s"], ["w_s", "lam_s"])


@functools.lru_cache(maxsize=16)
def _with_cse(fn: ca.Function) -> ca.Function:
    """The SX function ``fn`` rebuilt with common-subexpression elimination (what
    :func:`models.util.compile_cache.compiled` compiles), so an MX function that calls it
    generates the same code for it. Kept per function: the controller's stage functions are
    cached per prediction, and their rebuild takes a quarter of a second per controller of
    ``newt-stockholm`` (measured)."""
    ins = [fn.sx_in(i) for i in range(fn.n_in())]
    return ca.Function(fn.name(), ins, fn.call(ins), fn.name_in(), fn.name_out(), {"cse": True})


#: The Riccati solver's stage data (:func:`mpc.nmpc.riccati_qp._unpack_function`'s outputs),
#: in its order; ``g`` (the damping) follows ``d0`` as an input of its functions.
RICCATI_DATA = ("Hm", "qm", "H0", "q0", "Pt", "qN", "hs", "gs", "U", "L", "Sm", "tl", "tu", "J",
                "c", "d0", "Jr", "Uin", "Lin")
#: Inputs of :func:`rti_qp_function`, in order (scaled units, see :mod:`mpc.nmpc.ocp`).
QP_INPUTS = ("w", "lam", "z0", "d", "p", "zref", "hc", "term", "cvec")


def mirrored_block(n: int) -> list:
    """Column-major indices of an ``n x n`` block whose entries are read from its upper
    triangle (row-major source): entry ``(a, b)`` from ``min(a, b) n + max(a, b)`` (what the
    unpacking of OSQP's upper-triangular Hessian gives)."""
    return [min(a, b) * n + max(a, b) for b in range(n) for a in range(n)]


def constant_riccati_data(cost_blocks: np.ndarray, term: np.ndarray, slack_hessian: float,
                          N: int) -> dict:
    """The stage data that do not change between steps, as arrays: ``Pt`` (``term`` = 2P,
    row-major), ``hs``, and for the Gauss-Newton Hessian ``Hm``, ``H0`` (``cost_blocks``
    (N, 5, 5) the projected cost blocks, read from their upper triangles as the unpacking
    does)."""
    idx5, idx4 = mirrored_block(NZ), mirrored_block(NX)
    blocks = np.asarray(cost_blocks, float).reshape(N, NZ * NZ)   # row-major blocks
    # OSQP's pattern holds each block's upper triangle of the column-major (transposed) copy
    upper = blocks.reshape(N, NZ, NZ).transpose(0, 2, 1).reshape(N, NZ * NZ)
    H = upper[:, idx5]
    return {"Hm": H[1:].ravel(), "H0": H[0].copy(),
            "Pt": np.asarray(term, float).ravel()[idx4].copy(),
            "hs": np.full(NS * N, float(slack_hessian))}


def rti_qp_function(stage: ca.Function, inner: ca.Function | None, qs: QPStructure) -> ca.Function:
    """The QP of the RTI step as the Riccati solver takes it, in one call: the stage data of
    :func:`mpc.nmpc.riccati_qp._unpack_function` straight from the iterate, with the numbers
    of :func:`mpc.nmpc.qp_build.qp_build_function` and that unpacking (the same expressions,
    without OSQP's pattern in between). ``stage``, ``inner`` the uncompiled SX functions of
    :func:`mpc.nmpc.qp_build.stage_qp_function` and :func:`mpc.nmpc.qp_build.inner_qp_function`.

    Inputs :data:`QP_INPUTS`: ``w`` (nw) the iterate, ``lam`` (4N) the dynamics multipliers
    (unused by the Gauss-Newton stage), ``z0`` (4) the measured state, ``d`` (6N) the
    disturbance ``D`` (2 x 3N) row by row, ``p`` the model parameters, ``zref`` (4), ``hc``
    (25N) the stage cost Hessians ``2 h_k M``, ``term`` (16) ``2 P``, ``cvec = [l1, l2,
    b_theta, b_rate, g, umax, slack_hessian]``. Outputs: the entries of :data:`RICCATI_DATA`
    that change with the iterate (all but ``Pt`` and ``hs``; ``Hm`` and ``H0`` only with the
    projected Hessian), the stopping test's scale ``1 + max |q|`` and ``check = [sum of the
    Hessian, constraint and gradient values, sum of the bounds]`` (not finite where those
    data are not: a NaN or an infinity in the first, a NaN in the second)."""
    N, L, ni = qs.N, qs.layout, qs.n_inner
    stage, inner = _with_cse(stage), (_with_cse(inner) if inner is not None else None)
    w = ca.MX.sym("w", L.nw)
    lam = ca.MX.sym("lam", NX * N)
    z0 = ca.MX.sym("z0", NX)
    d = ca.MX.sym("d", ND * 3 * N)
    p = ca.MX.sym("p", NP)
    zref = ca.MX.sym("zref", NX)
    hc = ca.MX.sym("hc", NZ * NZ * N)
    term = ca.MX.sym("term", NX * NX)
    cvec = ca.MX.sym("cvec", 7)
    l1, l2, b0, b1, g, umax, _ = (cvec[i] for i in range(7))
    W = ca.reshape(w[:NZ * N], NZ, N)
    Zn = ca.reshape(_take(w, L.z_all[1:]), NX, N)
    D = ca.reshape(d, 3 * N, ND).T
    common = (D, ca.repmat(p, 1, N), ca.reshape(hc, NZ, NZ * N), ca.repmat(zref, 1, N))
    projected = stage.n_in() != 6
    if projected:
        Hp, J, dfc, qb = stage.map(N)(W, Zn, ca.reshape(lam, NX, N), *common)
        H = _take(ca.reshape(Hp, NZ * NZ * N, 1),
                  [k * NZ * NZ + i for k in range(N) for i in mirrored_block(NZ)])
        H = ca.reshape(H, NZ * NZ, N)
    else:
        J, dfc, qb = stage.map(N)(W, Zn, *common)
    S = w[NZ * N + NX:]                                   # slacks, (k, i) stage by stage
    zN = w[NZ * N:NZ * N + NX]
    qN = ca.mtimes(ca.reshape(term, NX, NX), zN - zref)
    gs = l1 + 2 * l2 * S
    bt = ca.repmat(ca.vertcat(b0, b1), N, 1)
    zb = _take(w, L.z_all[1:, :NS])
    tq = (_take(w, L.v_all) - g * _take(w, L.z_all[:N, 1])).T
    out = {"qm": qb[:, 1:], "q0": qb[:, 0], "qN": qN, "gs": ca.reshape(gs, NS, N),
           "U": ca.reshape(bt - zb + S, NS, N), "L": ca.reshape(-bt - zb - S, NS, N),
           "Sm": ca.reshape(-S, NS, N), "tl": -umax - tq, "tu": umax - tq, "J": J,
           "c": dfc, "d0": z0 - w[:NX]}
    if ni:
        r_in, Jr = inner(W[:, 0], D[:, :3], p)
        b_in = ca.vertcat(ca.repmat(b1, ni, 1), ca.repmat(b0, ni, 1))
        s_in = ca.vertcat(ca.repmat(S[1], ni, 1), ca.repmat(S[0], ni, 1))
        out.update(Jr=Jr, Uin=b_in - r_in + s_in, Lin=-b_in - r_in - s_in)
    else:
        out.update(Jr=ca.MX(0, 1), Uin=ca.MX(0, 1), Lin=ca.MX(0, 1))
    if projected:
        out.update(Hm=H[:, 1:], H0=H[:, 0])
    q = ca.vertcat(ca.reshape(qb, NZ * N, 1), qN, gs)
    scale = 1.0 + ca.mmax(ca.fabs(q))
    values = [ca.sum1(ca.vec(x)) for x in (J, out["Jr"], q)]
    if projected:
        values.append(ca.sum1(ca.vec(H)))
    bounds = [ca.sum1(ca.vec(out[k])) for k in ("c", "d0", "U", "L", "Sm", "tl", "tu", "Uin",
                                                   "Lin")]
    check = ca.vertcat(sum(values[1:], values[0]), sum(bounds[1:], bounds[0]))
    names = [k for k in RICCATI_DATA if k in out]
    return ca.Function("rti_qp", [w, lam, z0, d, p, zref, hc, term, cvec],
                       [out[k] for k in names] + [scale, check], list(QP_INPUTS),
                       names + ["scale", "check"])


def _take(x: ca.MX, idx) -> ca.MX:
    """The entries ``idx`` (integer array) of the column ``x``."""
    return x[[int(i) for i in np.asarray(idx).ravel()]]


def accept_function(nw: int, nlam: int, slack_start: int) -> ca.Function:
    """``(w, dx, lam) -> (w + dx, info)``: the iterate after a QP step ``dx`` whose dynamics
    multipliers are ``lam`` (the next multipliers, taken as they are); ``info = [sum dx +
    sum lam, largest slack of w + dx]`` (the slacks from ``slack_start`` to the end), its first
    entry not finite when either is not (the step is then refused)."""
    w, dx, lam = ca.SX.sym("w", nw), ca.SX.sym("dx", nw), ca.SX.sym("lam", nlam)
    new = w + dx
    info = ca.vertcat(ca.sum1(dx) + ca.sum1(lam), ca.mmax(new[slack_start:]))
    return ca.Function("rti_accept", [w, dx, lam], [new, info], ["w", "dx", "lam"],
                       ["w_new", "info"])
