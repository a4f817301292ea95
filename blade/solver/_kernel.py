"""The numba time-stepping kernel of the blade model: the only hot loop of the package.

Discretisation (see docs/numerics.md for the derivation)
--------------------------------------------------------
* The blade is ``N`` straight segments of length ``h = 1/N`` with angles ``theta_k`` at the segment
  midpoints ``s_k = (k + 1/2) h``. Positions follow exactly from the angles (inextensible):
  ``x_k = sum_{j<k} h i e^{-i theta_j} + (h/2) i e^{-i theta_k}``.
* The governing equation is used in its integrated form: integrating Eq. (governing) of Luhar &
  Nepf (2016) from ``s`` to the free tip gives the internal force ``(V + iT) e^{-i theta} = G(s)``,
  ``G(s) = int_s^1 f ds'``, with ``f`` the external force density (buoyancy, drag, skin friction,
  added mass, Froude-Krylov, minus blade inertia). With ``V = -theta_ss`` the normal part is

      theta_ss + Re(e^{i theta} G) = 0,    theta(0) = 0,  theta_s(1) = 0,

  and the tension is ``T = Im(e^{i theta} G)``, so the blade-parallel balance is satisfied exactly
  and no separate tension solve is needed.
* Time: BDF2 on the positions (``x_t``, ``x_tt`` are BDF2 differences of the exact positions, so
  centripetal terms come for free); BDF1 on the very first step. Each step is solved by a
  quasi-Newton iteration on the angles: quadratic drag and friction are linearised exactly in the
  relative velocity (Newton), the tension enters through the rotation of the internal force, and
  each segment's own force turns with it (``D = df/dtheta``); only the depth variation of the flow
  (``du/dz``) and compression (left out of the iteration matrix) are missing from the Jacobian.
* The linearised system couples every segment to all others through two cumulative integrals:
  ``W(s) = int_0^s e^{-i theta} dtheta`` (displacement, from the base) and ``H(s) = int_s^1 df``
  (force, from the tip). Its matrix is tridiagonal plus a rank-2 semiseparable part
  (``cos(a - b) = cos a cos b + sin a sin b``). The solver eliminates it in O(N) with one sweep
  from the tip (keeping the affine maps ``theta_{k+1}(theta_k, W_{k+1})`` and
  ``H_{k+1}(theta_k, W_{k+1})``, 3x3 real) and one sweep from the base. This is Gaussian
  elimination in a stable order, not shooting: no exponentially growing modes are propagated.

All quantities are dimensionless as in the paper: ``s`` and ``x`` over ``l``, time ``omega t``,
velocity over ``U_w``, forces per length over ``EI/l^3``.

One time step, pass by pass (``run_blade``)
-------------------------------------------
A step is two evaluations of a state and one O(N) solve; everything else rides along in their
passes. Only the iterate's evaluation calls ``sincos`` (once per segment): the accepted state
takes its cos/sin rotated by the last correction in the sweep. The step is bound by the
``sincos`` calls, the chain of dependent divisions in the elimination and the traffic through
some 20 arrays of N values, not by arithmetic (docs/performance.md, "Where the time goes").

1. :func:`_newton`, per iteration:

   * :func:`_evaluate_iterate` (base to tip): cos/sin of the angles (:func:`_cos_sin`),
     positions, velocities and accelerations from the BDF history, the flow, the force density
     (:func:`_segment_force`) and what the iteration matrix needs of it (``D = df/dtheta``,
     the bed stiffness, the diagonals A, Bt);
   * :func:`_sweep`: tip to base the internal force G, the residual and the tension of each
     segment together with the elimination; base to tip the correction y, its largest entry,
     and the cos/sin rotated by it;
   * the update of the angles (trust region).

2. :func:`_evaluate_accepted` (base to tip) at the converged angles: the same force law, and in
   the same pass the step's diagnostics, the tip and the bed check, the stored row of the cycle,
   and the BDF2 history and predictor of the next step. The levels it reads are left alone, so a
   step that went through the bed can be redone from them.
3. The new level becomes the last one by swapping buffers (no copies); :func:`_tip_tension`
   (tip to base) gives the base force and the stored tension row; O(1) per step: the rigid
   reference and the record row.

Sub-cycling (a step whose Newton iteration fails or ends below the bed) redoes step 1 as
backward-Euler sub-steps from the last accepted level before step 2.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

# status codes returned by run_blade
OK = 0
CYCLE_CAP = 1
DIVERGED = 2
NEWTON_FAILED = 3
TIME_LIMIT = 4
THROUGH_BED = 5
TOO_COARSE = 6   # the predictor error says the time step does not resolve the motion

# indices into the per-step record array
REC_FX, REC_FZ, REC_TIPX, REC_TIPZ, REC_FRIG, REC_POWER, REC_PRIG, REC_U0, \
    REC_FDRAG, REC_FAM, REC_FFK, REC_FINERTIA, REC_FFRIC, REC_DISS, REC_DRIG = range(15)
NREC = 15

# columns of the per-cycle metrics
CYC_RMS, CYC_EXC, CYC_POWER, CYC_PRED, CYC_FMAX, CYC_TIPMIN, CYC_TIPMAX, CYC_DISS, \
    CYC_PERIOD = range(9)
NCYC = 9
#: longest subharmonic response recognised as periodic (in wave periods)
MAX_PERIOD_MULTIPLE = 3

#: floor of the relative speed in the drag Jacobian (units of U_w)
JAC_FLOOR = 0.02
#: largest angle change [rad] one Newton iteration may take (a trust region)
NEWTON_MAX_STEP = 0.5
#: bed penalty stiffness per unit of the largest load scale (quadratic penalty):
#: the bed carries the full load at a penetration of about 1e-2 l
BED_STIFFNESS = 1.0e2
#: penetration (over l) at which the bed pushes back with BED_STIFFNESS x 1e-2 of the load
BED_INV_DEPTH = 1.0e2
#: a blade more than this (over l) below the bed has tunnelled through it: reported, not used
BED_TOLERANCE = 0.05
#: damping of the bed contact per unit approach speed (in U_w): the Hunt-Crossley factor
#: 1 + BED_DAMPING v multiplies the penalty while the blade moves into the bed. Their relation
#: BED_DAMPING = 3 (1 - e) / (2 v_i) gives restitution e = 0 at v_i = 0.19 U_w; faster impacts
#: are over-damped, i.e. fully inelastic too (sediment and other blades do not bounce a tip back)
BED_DAMPING = 8.0


@njit(cache=True)
def _flow(z, t_cos, t_sin, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp):
    """Dimensionless (u, w, u_t, w_t) at height z, with the harmonic factors of the current time."""
    if nz == 1:
        i = 0
        wt = 0.0
    else:
        p = (z - z0) / dz
        if p <= 0.0:
            i = 0
            wt = 0.0
        elif p >= nz - 1:
            i = nz - 2
            wt = 1.0
        else:
            i = int(p)
            wt = p - i
    u = 0.0
    w = 0.0
    ut = 0.0
    wtt = 0.0
    for n in range(nh + 1):
        if nz == 1:
            uc = ucos[0, n]
            us = usin[0, n]
            wc = wcos[0, n]
            ws = wsin[0, n]
        else:
            uc = ucos[i, n] + wt * (ucos[i + 1, n] - ucos[i, n])
            us = usin[i, n] + wt * (usin[i + 1, n] - usin[i, n])
            wc = wcos[i, n] + wt * (wcos[i + 1, n] - wcos[i, n])
            ws = wsin[i, n] + wt * (wsin[i + 1, n] - wsin[i, n])
        c = t_cos[n]
        s = t_sin[n]
        u += uc * c + us * s
        w += wc * c + ws * s
        ut += n * (us * c - uc * s)
        wtt += n * (ws * c - wc * s)
    return ramp * u, ramp * w, ramp * ut + dramp * u, ramp * wtt + dramp * w


@njit(cache=True)
def _ramp(t, t_ramp):
    """Smooth start from rest: r = (1 - cos(pi t / t_ramp)) / 2 until t_ramp, then 1."""
    if t_ramp <= 0.0 or t >= t_ramp:
        return 1.0, 0.0
    a = math.pi / t_ramp
    return 0.5 * (1.0 - math.cos(a * t)), 0.5 * a * math.sin(a * t)


@njit(cache=True)
def _positions(theta, N, h, xr, xi, cth, sth):
    """Midpoint positions from angles (exact for straight segments); returns the tip position."""
    ar = 0.0
    ai = 0.0
    for k in range(N):
        c = math.cos(theta[k])
        s = math.sin(theta[k])
        cth[k] = c
        sth[k] = s
        xr[k] = ar + 0.5 * h * s
        xi[k] = ai + 0.5 * h * c
        ar += h * s
        ai += h * c
    return ar, ai


@njit(cache=True)
def _cos_sin(N, theta, cth, sth):
    """cos and sin of every angle, in a loop of their own (one ``sincos`` call each): the call
    clobbers every floating-point register, so inside the force loop each segment would spill
    and reload the loop's constants around it (measured: 3-4 ns per segment of an evaluation's
    ~25 at N = 512, of which the ``sincos`` itself is ~14)."""
    for k in range(N):
        cth[k] = math.cos(theta[k])
        sth[k] = math.sin(theta[k])


@njit(cache=True, inline="always")
def _segment_force(c, s, zk, vx, vz, ax, az, tht, u, w, ut, wt, a,
                   cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr):
    """The external force density on one segment (angle with cosine c and sine s, height zk,
    velocity (vx, vz), acceleration (ax, az), angular velocity tht) in the flow (u, w, ut, wt).

    Returns (fr, fi, hr, hi, n, tg, na, Dr, Di, Kb): the force f (complex), its hydrodynamic part
    h (for the power), the normal and tangential relative velocities n and tg, the normal relative
    acceleration na, ``D = df/dtheta`` (the change of the segment's own force when it rotates at
    a fixed position) and the bed stiffness Kb. The one statement of the force law: the Newton
    iterates and the accepted state both take it from here, so their forces are the same numbers.
    """
    urr = u - L * vx
    uri = w - L * vz
    n = urr * c - uri * s
    tg = urr * s + uri * c
    atr = ut - L * ax
    ati = wt - L * az
    # added mass on the rate of change of the normal relative velocity,
    # d(u_r.n)/dt = (du_r/dt).n - theta_t (u_r.t) (amr = 1), or on the normal projection of
    # the relative acceleration as the paper writes it (amr = 0); see docs/numerics.md
    na = atr * c - ati * s - amr * tht * tg
    ta = atr * s + ati * c
    fn = cD * abs(n) * n + cAM * na
    ft = cF * abs(tg) * tg
    # rotating the segment turns the force and the projections: dn/dtheta = -t, dt/dtheta = n
    dfn = -2.0 * cD * abs(n) * tg - cAM * ta - amr * cAM * (a * tg + tht * n)
    dft = 2.0 * cF * abs(tg) * n
    Dr = c * (dfn + ft) + s * (dft - fn)
    Di = -s * (dfn + ft) + c * (dft - fn)
    # E fn + i E ft with E = c - i s
    hr = fn * c + ft * s + cFK * ut
    hi = -fn * s + ft * c + cFK * wt
    fr = hr - mI * ax
    fi = hi + B - mI * az
    # the bed: a stiff penalty keeps the blade from passing below it (a flexible blade
    # pushed over by the flow lies on the bed instead of wrapping through it)
    pen = zbed - zk
    Kb = 0.0
    if pen > 0.0:
        # quadratic in the penetration so that force and Jacobian switch on smoothly, and
        # damped while the blade moves into the bed (Hunt & Crossley 1975): an impact is
        # inelastic, as on sediment, instead of bouncing the tip back into a whip
        kp = kbed * pen * BED_INV_DEPTH
        vin = -L * vz
        damp = 1.0
        ddamp = 0.0   # pen x d(damp)/d(penetration), through the velocity (BDF: dv/dz = a)
        if vin > 0.0:
            damp += BED_DAMPING * vin
            ddamp = pen * BED_DAMPING * L * a
        fi += kp * pen * damp
        Kb = kp * (2.0 * damp + ddamp)
    return fr, fi, hr, hi, n, tg, na, Dr, Di, Kb


@njit(cache=True)
def _evaluate_iterate(N, h, ths, a, hvr, hvi, har, hai, hth,
                      tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp,
                      cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr,
                      cth, sth, fr, fi, Dr, Di, Kb, A, Bt):
    """What a Newton iteration needs of a state of the angles: ``cos``/``sin`` of the angles
    (:func:`_cos_sin`), then in one pass from the base the force density f and its Jacobian:
    ``D = df/dtheta``, the bed stiffness and the diagonals A, Bt of the (negative) force response
    to a displacement in the segment frame. Positions, velocities and accelerations
    (``v = a x + hv``, ``acc = a^2 x + ha`` with the BDF history) stay in registers: only the
    accepted state is kept (:func:`_evaluate_accepted`), so an iterate writes 9 arrays, not 21."""
    a2 = a * a
    u = 0.0
    w = 0.0
    ut = 0.0
    wt = 0.0
    if nz == 1:
        # a uniform flow is the same at every height: one evaluation for the whole blade
        u, w, ut, wt = _flow(0.0, tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp)
    _cos_sin(N, ths, cth, sth)
    xr_acc = 0.0
    xi_acc = 0.0
    for k in range(N):
        c = cth[k]
        s = sth[k]
        xk = xr_acc + 0.5 * h * s
        zk = xi_acc + 0.5 * h * c
        xr_acc += h * s
        xi_acc += h * c
        if nz != 1:
            u, w, ut, wt = _flow(zk, tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp)
        frk, fik, hr, hi, n, tg, na, Drk, Dik, Kbk = _segment_force(
            c, s, zk, a * xk + hvr[k], a * zk + hvi[k], a2 * xk + har[k], a2 * zk + hai[k],
            a * ths[k] + hth[k], u, w, ut, wt, a, cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr)
        fr[k] = frk
        fi[k] = fik
        Dr[k] = Drk
        Di[k] = Dik
        Kb[k] = Kbk
        # d(|n| n)/dn = 2|n| vanishes where the blade moves with the water; a floor keeps
        # the iteration matrix well conditioned there (only the iteration changes, not the
        # converged answer)
        A[k] = 2.0 * cD * max(abs(n), JAC_FLOOR) * L * a + cAM * L * a2 + mI * a2
        Bt[k] = 2.0 * cF * max(abs(tg), JAC_FLOOR) * L * a + mI * a2


@njit(cache=True)
def _evaluate_accepted(N, h, ths, a, hvr, hvi, har, hai, hth,
                       tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp,
                       cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr,
                       cth, sth, fr, fi, xr, xi, vr, vi,
                       x1r, x1i, v1r, v1i, theta, th_old, an, q, linear, thp,
                       th_row, xr_row, xi_row, rotated):
    """The state at the converged angles ``ths``, and everything the step keeps of it, in one
    pass from the base (the state is computed once and used while it is in registers):

    * the forces (``fr``, ``fi``, with ``cth``, ``sth``, for the tip integral of
      :func:`_tip_tension`), the new positions and velocities (``xr``, ``xi``, ``vr``,
      ``vi``);
    * the step's diagnostics (power taken from the flow, drag dissipation and the horizontal
      force components), the tip position, and whether the blade went through the bed;
    * the stored row of the cycle (angles, positions);
    * the BDF2 history of the *next* step (``hvr``, ``hvi``, ``har``, ``hai``, ``hth``
      overwritten in place, with its ``an = 1.5/dt``, ``q = 0.5/dt``) and its predictor
      ``thp``: linear if ``linear``, else the quadratic extrapolation
      ``3 (theta^{n+1} - theta^n) + theta^{n-1}``. The levels before (``x1r``, ``x1i``,
      ``v1r``, ``v1i``, ``theta``, ``th_old``) are only read, so a step that went through the
      bed can still be redone from them (sub-cycling rewrites the history it uses).

    ``rotated``: ``cth``, ``sth`` already hold the cos/sin of ``ths`` (after a converged Newton
    iteration the sweep rotated them by the correction, :func:`_sweep`); else they are computed.

    Returns (tip x, tip z, through the bed, power, dissipation, drag, friction, added mass,
    Froude-Krylov, inertia)."""
    a2 = a * a
    u = 0.0
    w = 0.0
    ut = 0.0
    wt = 0.0
    if nz == 1:
        u, w, ut, wt = _flow(0.0, tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp)
    deep = False
    power = 0.0
    diss = 0.0
    fdrag = 0.0
    fam = 0.0
    ffk = 0.0
    fin = 0.0
    ffric = 0.0
    if not rotated:   # else the sweep left the cos/sin of the accepted angles (_sweep)
        _cos_sin(N, ths, cth, sth)
    xr_acc = 0.0
    xi_acc = 0.0
    for k in range(N):
        thk = ths[k]
        c = cth[k]
        s = sth[k]
        xk = xr_acc + 0.5 * h * s
        zk = xi_acc + 0.5 * h * c
        xr_acc += h * s
        xi_acc += h * c
        vx = a * xk + hvr[k]
        vz = a * zk + hvi[k]
        ax = a2 * xk + har[k]
        az = a2 * zk + hai[k]
        if nz != 1:
            u, w, ut, wt = _flow(zk, tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp)
        frk, fik, hr, hi, n, tg, na, _, _, _ = _segment_force(
            c, s, zk, vx, vz, ax, az, a * thk + hth[k], u, w, ut, wt, a,
            cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr)
        fr[k] = frk
        fi[k] = fik
        xr[k] = xk
        xi[k] = zk
        vr[k] = vx
        vi[k] = vz
        if zk < zbed - BED_TOLERANCE:
            deep = True
        # diagnostics
        power += h * (hr * u + hi * w)
        ann = abs(n)
        atg = abs(tg)
        fdrag += h * cD * ann * n * c
        ffric += h * cF * atg * tg * s
        diss += h * (cD * ann * n * n + cF * atg * tg * tg)
        fam += h * cAM * na * c
        ffk += h * cFK * ut
        fin -= h * mI * ax
        # the stored cycle
        th_row[k] = thk
        xr_row[k] = xk
        xi_row[k] = zk
        # the next step's BDF2 history (x_t = a x + hv, x_tt = a^2 x + ha) and predictor
        hx = (-4.0 * xk + x1r[k]) * q
        hz = (-4.0 * zk + x1i[k]) * q
        hvr[k] = hx
        hvi[k] = hz
        har[k] = an * hx + (-4.0 * vx + v1r[k]) * q
        hai[k] = an * hz + (-4.0 * vz + v1i[k]) * q
        hth[k] = (-4.0 * thk + theta[k]) * q
        if linear:
            thp[k] = 2.0 * thk - theta[k]
        else:
            # quadratic extrapolation: O(dt^3) predictor, so one or two Newton steps do
            thp[k] = 3.0 * (thk - theta[k]) + th_old[k]
    return xr_acc, xi_acc, deep, power, diss, fdrag, ffric, fam, ffk, fin


@njit(cache=True)
def _sweep(N, h, ths, cth, sth, fr, fi, A, Bt, Dr, Di, Kb, y, alpha, betar, betai, gamma):
    """The residual of the angles ``ths`` and the Newton correction y for it, in O(N) (see module
    docstring); returns the largest ``|y_k|``. The forward pass also rotates ``cth``, ``sth``
    by the correction (``cos(t + y) = cos t cos y - sin t sin y``, with ``cos y``, ``sin y`` by
    their series to ``y^4`` and ``y^5``): they are the cos/sin of ``ths + y``, which the
    accepted state uses when the iteration converged with the full step (``|y| < 1e-3`` at the
    default ``newton_tol``, where the series is exact to rounding; at any larger accepted
    correction its error ``y^6/720`` is far below the iteration's own, ``y^2``). Any other
    caller recomputes them (:func:`_cos_sin`). This rides along in the forward pass, whose
    chain of dependent operations leaves the arithmetic units idle, and saves the accepted
    state its ``sincos`` calls (docs/performance.md).

    The backward pass runs from the tip, as the internal force does: it integrates
    ``G = int_s^1 f ds'`` (midpoint rule, as :func:`_tip_tension`), forms the residual
    ``R_k = theta_ss + Re(e^{i theta} G)`` and the tension ``T_k = Im(e^{i theta} G)`` of each
    segment and eliminates it at once. (The elimination is a chain of dependent divisions, so the
    integral and the residual ride along at no cost, and no G, T, R arrays are written.)

    Equation per segment k:
        (y_{k+1} - 2 y_k + y_{k-1}) / h^2 - T_k y_k + Re(dG_k e^{i theta_k}) = -R_k
    with ghosts y_{-1} = -y_0 (clamped base) and y_N = y_{N-1} (moment-free tip),
    dG_k = H_{k+1} + (h/2) J_k dx_k, dx_k = W_k + (h/2) E_k y_k, H_k = H_{k+1} + h J_k dx_k,
    W_{k+1} = W_k + h E_k y_k, and J_k the (negative definite) force Jacobian in the rotated frame.
    Compression (T < 0) is left out of the iteration matrix: it would make it nearly singular where
    a flexible blade is pushed along its length (grid-scale buckling), and leaving it out changes
    only the convergence rate, not the converged answer (the residual keeps it).
    """
    ih2 = 1.0 / (h * h)
    # affine maps at k+1: y_{k+1} = a y_k + b.W_{k+1} + g ; H_{k+1} = Py y_k + PW W_{k+1} + p
    a = 1.0
    br = 0.0
    bi = 0.0
    g = 0.0
    Pyr = 0.0
    Pyi = 0.0
    P00 = 0.0
    P01 = 0.0
    P10 = 0.0
    P11 = 0.0
    pr = 0.0
    pi_ = 0.0
    Gx = 0.0
    Gz = 0.0
    for k in range(N - 1, -1, -1):
        c = cth[k]
        s = sth[k]
        # G at the midpoint, the residual and the tension of segment k
        gr = Gx + 0.5 * h * fr[k]
        gi = Gz + 0.5 * h * fi[k]
        Gx += h * fr[k]
        Gz += h * fi[k]
        V = gr * c - gi * s
        Tk = gr * s + gi * c
        tm = -ths[0] if k == 0 else ths[k - 1]
        tp = ths[N - 1] if k == N - 1 else ths[k + 1]
        Rk = (tp - 2.0 * ths[k] + tm) * ih2 + V
        er = c
        ei = -s
        Ak = A[k]
        Bk = Bt[k]
        # J = -[[A c^2 + B s^2, (B - A) c s], [(B - A) c s, B c^2 + A s^2]]
        J00 = -(Ak * c * c + Bk * s * s)
        J01 = -(Bk - Ak) * c * s
        J11 = -(Bk * c * c + Ak * s * s) - Kb[k]
        # substitute W_{k+1} = W_k + h e y_k
        a1 = a + h * (br * er + bi * ei)
        Hyr = Pyr + h * (P00 * er + P01 * ei)
        Hyi = Pyi + h * (P10 * er + P11 * ei)
        # dG_mid = [Hy - h^2/4 A e] y_k + [HW + h/2 J] W_k + Hp
        M00 = P00 + 0.5 * h * J00
        M01 = P01 + 0.5 * h * J01
        M10 = P10 + 0.5 * h * J01
        M11 = P11 + 0.5 * h * J11
        # J e: the force response to the segment's own displacement (h/2 e y_k)
        Jer = J00 * er + J01 * ei
        Jei = J01 * er + J11 * ei
        d = ((a1 - 2.0) * ih2 - max(Tk, 0.0) + (er * Hyr + ei * Hyi) + 0.25 * h * h * (er * Jer + ei * Jei)
             + 0.5 * h * (er * Dr[k] + ei * Di[k]))
        cWr = br * ih2 + (er * M00 + ei * M10)
        cWi = bi * ih2 + (er * M01 + ei * M11)
        c0 = g * ih2 + (er * pr + ei * pi_) + Rk
        inv = -1.0 / d
        ak = ih2 * inv
        bkr = cWr * inv
        bki = cWi * inv
        gk = c0 * inv
        alpha[k] = ak
        betar[k] = bkr
        betai[k] = bki
        gamma[k] = gk
        # H_k = hh y_k + (HW + h J) W_k + Hp, then y_k -> (y_{k-1}, W_k)
        hhr = Hyr + 0.5 * h * h * Jer + h * Dr[k]
        hhi = Hyi + 0.5 * h * h * Jei + h * Di[k]
        N00 = P00 + h * J00
        N01 = P01 + h * J01
        N10 = P10 + h * J01
        N11 = P11 + h * J11
        Pyr = hhr * ak
        Pyi = hhi * ak
        P00 = N00 + hhr * bkr
        P01 = N01 + hhr * bki
        P10 = N10 + hhi * bkr
        P11 = N11 + hhi * bki
        pr = pr + hhr * gk
        pi_ = pi_ + hhi * gk
        a = ak
        br = bkr
        bi = bki
        g = gk
    # forward: y_0 = alpha_0 (-y_0) + gamma_0 (W_0 = 0)
    y0 = gamma[0] / (1.0 + alpha[0])
    y[0] = y0
    ymax = 0.0
    ay = abs(y0)
    if ay > ymax:
        ymax = ay
    Wr = h * cth[0] * y0
    Wi = -h * sth[0] * y0
    _rotate(cth, sth, 0, y0)
    for k in range(1, N):
        yk = alpha[k] * y[k - 1] + betar[k] * Wr + betai[k] * Wi + gamma[k]
        y[k] = yk
        ay = abs(yk)
        if ay > ymax:   # (a NaN never passes: the caller's blow-up test sees the rest)
            ymax = ay
        Wr += h * cth[k] * yk
        Wi -= h * sth[k] * yk
        _rotate(cth, sth, k, yk)
    return ymax


@njit(cache=True, inline="always")
def _rotate(cth, sth, k, y):
    """``cth[k], sth[k]`` <- cos, sin of ``theta_k + y``, with ``cos y``, ``sin y`` by their series
    to ``y^4`` and ``y^5`` (see :func:`_sweep` for when that is exact enough)."""
    c = cth[k]
    s = sth[k]
    d2 = y * y
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0))
    sd = y * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0)))
    cth[k] = c * cd - s * sd
    sth[k] = s * cd + c * sd


@njit(cache=True)
def _tip_tension(N, h, fr, fi, cth, sth, ten):
    """The internal force of the accepted state from the tip, ``G = sum_{m>k} h f_m + (h/2) f_k``
    at the midpoints, as the tension ``ten_k = Im(e^{i theta_k} G_k)``; returns G at the base
    (the base force)."""
    ar = 0.0
    ai = 0.0
    for k in range(N - 1, -1, -1):
        gr = ar + 0.5 * h * fr[k]
        gi = ai + 0.5 * h * fi[k]
        ten[k] = gr * sth[k] + gi * cth[k]
        ar += h * fr[k]
        ai += h * fi[k]
    return ar, ai


@njit(cache=True)
def _harmonic_factors(t, nh, tc, ts):
    for n in range(nh + 1):
        tc[n] = math.cos(n * t)
        ts[n] = math.sin(n * t)


@njit(cache=True)
def _rigid_reference(N, h, tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp,
                     cD, cF, cAM, cFK):
    """The same blade held rigid and upright (paper Eq. Fxrig): base force, power taken from the
    flow, and drag dissipation (normal velocity u, tangential w)."""
    F = 0.0
    P = 0.0
    D = 0.0
    if nz == 1:
        u, w, ut, wt = _flow(0.0, tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp)
        fx = cD * abs(u) * u + (cAM + cFK) * ut
        fz = cF * abs(w) * w + cFK * wt
        return fx, fx * u + fz * w, cD * abs(u) * u * u + cF * abs(w) * w * w
    for k in range(N):
        u, w, ut, wt = _flow((k + 0.5) * h, tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin,
                             ramp, dramp)
        fx = cD * abs(u) * u + (cAM + cFK) * ut
        fz = cF * abs(w) * w + cFK * wt
        F += h * fx
        P += h * (fx * u + fz * w)
        D += h * (cD * abs(u) * u * u + cF * abs(w) * w * w)
    return F, P, D


@njit(cache=True)
def _history_bdf1(N, a, xr, xi, vr, vi, hvr, hvi, har, hai):
    """BDF1 (backward Euler) history terms from the last state (x, v): with a = 1/dt,
    v_new = a x_new - a x and acc_new = (v_new - v) a = a^2 x_new + a hv - a v."""
    for k in range(N):
        hvr[k] = -xr[k] * a
        hvi[k] = -xi[k] * a
        har[k] = a * hvr[k] - vr[k] * a
        hai[k] = a * hvi[k] - vi[k] * a


@njit(cache=True)
def _newton(N, h, ths, a, hvr, hvi, har, hai, hth, tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin,
            ramp, dramp, cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr, newton_tol, max_newton,
            cth, sth, fr, fi, Dr, Di, Kb, A, Bt, y, alpha, betar, betai, gamma):
    """Quasi-Newton iterations for the angles at the new time level, from the guess in ths.

    Each iteration is two kernels: :func:`_evaluate_iterate` (from the base) and :func:`_sweep`
    (the tip integral, residual and elimination from the tip, the correction from the base).
    Returns (code, iterations, y1): code 0 converged, 1 not converged, 2 blew up; y1 is the first
    correction, i.e. the predictor's error (an O(dt^3) local error indicator). The state at the
    converged angles is not evaluated here (:func:`_evaluate_accepted`).
    """
    y1 = 0.0
    for it in range(max_newton):
        _evaluate_iterate(N, h, ths, a, hvr, hvi, har, hai, hth,
                          tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp,
                          cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr,
                          cth, sth, fr, fi, Dr, Di, Kb, A, Bt)
        ymax = _sweep(N, h, ths, cth, sth, fr, fi, A, Bt, Dr, Di, Kb, y, alpha, betar, betai,
                      gamma)
        if it == 0:
            y1 = ymax
        if not (ymax < 1e3):  # NaN or blow-up
            return 2, it + 1, y1
        # trust region: no iteration turns a segment by more than NEWTON_MAX_STEP
        lam = 1.0
        if ymax > NEWTON_MAX_STEP:
            lam = NEWTON_MAX_STEP / ymax
        for k in range(N):
            ths[k] += lam * y[k]
        # newton_tol bounds the estimated remaining error: ymax^2 after the first correction
        # (quadratic convergence from the O(dt^3) predictor), ymax after later ones
        if lam == 1.0 and (ymax < newton_tol or (it == 0 and ymax * ymax < newton_tol)):
            return 0, it + 1, y1
    return 1, max_newton, y1


@njit(cache=True)
def run_blade(N, steps, max_cycles, ramp_cycles, tol, newton_tol, max_newton,
              Ca, B, KC, L, S, rho_ratio, CD, CM, CF,
              z0, dz, nz, ucos, usin, wcos, wsin, theta_init, still_water, zbed,
              rec, th_hist, xr_hist, xi_hist, ten_hist, cyc_metrics, work_cap,
              predictor_limit, warm_levels, amr):
    """Time-march one blade from rest (or from a given moving state) to a periodic state.

    Returns (status, cycles, step_of_failure, newton_iterations_total, max_newton_used,
    backward-Euler sub-steps taken).
    ``rec`` (steps x NREC), ``th_hist``/``xr_hist``/``xi_hist``/``ten_hist`` (steps x N) hold the
    last completed cycle (a run that fails mid-cycle leaves rows of two cycles, and the row of the
    failing step may hold its unusable state); ``cyc_metrics`` (max_cycles x NCYC) the force RMS, tip excursion,
    absorbed power, largest predictor correction [rad], largest |Fx|, tip x range, drag
    dissipation of every cycle, and in the last one the period of the state found (in wave
    periods: 1, or 2..MAX_PERIOD_MULTIPLE for a subharmonic response that repeats every k
    waves). With ``predictor_limit > 0`` a cycle whose largest correction exceeds it ends the
    run with TOO_COARSE.
    ``warm_levels`` (4 x N, or 0 x N for a start from rest at ``theta_init``) holds the angles of
    the last four steps of a run on another grid, interpolated to this one: the march then
    continues a moving blade with full BDF2 history at t = 0 (a whole number of periods).
    ``amr`` selects the added-mass form: 1.0 the rate of change of the normal relative velocity,
    0.0 the projected relative acceleration of the paper.
    """
    nh = ucos.shape[1] - 1
    h = 1.0 / N
    dt = 2.0 * math.pi / steps
    t_ramp = ramp_cycles * 2.0 * math.pi
    cD = 0.5 * CD * Ca
    cF = 0.5 * CF * Ca
    cAM = 0.5 * math.pi * math.pi * CM * Ca / KC
    cFK = 2.0 * math.pi * Ca * S / KC
    mI = cFK * rho_ratio * L

    # Angle levels: theta = theta^n (last accepted), th_old = theta^{n-1}; ths is the Newton
    # iterate (starting from the predictor), thp receives the next step's predictor. Positions
    # and velocities: x1, v1 of the last accepted level, xr, vr receive the new one. On
    # acceptance the buffers change roles instead of being copied (see the step's end).
    theta = theta_init.copy()
    th_old = theta.copy()
    ths = np.empty(N)
    thp = np.empty(N)
    y = np.empty(N)
    cth = np.empty(N)
    sth = np.empty(N)
    xr = np.empty(N)
    xi = np.empty(N)
    vr = np.zeros(N)
    vi = np.zeros(N)
    fr = np.empty(N)
    fi = np.empty(N)
    Dr = np.empty(N)
    Di = np.empty(N)
    Kb = np.zeros(N)
    kbed = BED_STIFFNESS * (1.0 + cD + abs(B))
    A = np.empty(N)
    Bt = np.empty(N)
    alpha = np.empty(N)
    betar = np.empty(N)
    betai = np.empty(N)
    gamma = np.empty(N)
    tc = np.empty(nh + 1)
    ts = np.empty(nh + 1)
    thsub = np.empty(N)
    xsr = np.empty(N)
    xsi = np.empty(N)
    vsr = np.empty(N)
    vsi = np.empty(N)
    substeps = 0
    # the BDF history of the coming step: x_t = a x + hv, x_tt = a^2 x + ha, theta_t = a theta + hth
    hvr = np.empty(N)
    hvi = np.empty(N)
    har = np.empty(N)
    hai = np.empty(N)
    hth = np.zeros(N)

    _positions(theta, N, h, xr, xi, cth, sth)
    x1r = xr.copy()   # x^n
    x1i = xi.copy()
    v1r = np.zeros(N)
    v1i = np.zeros(N)
    warm = warm_levels.shape[0] == 4
    age0 = 0
    if warm:
        # levels n-3 .. n: positions of each, BDF2 velocities at n-1 and n, and from them the
        # first step's BDF2 history and quadratic predictor
        age0 = 3
        for k in range(N):
            theta[k] = warm_levels[3, k]
            th_old[k] = warm_levels[2, k]
        xmr = np.empty((4, N))
        xmi = np.empty((4, N))
        for lev in range(4):
            _positions(warm_levels[lev], N, h, xr, xi, cth, sth)
            for k in range(N):
                xmr[lev, k] = xr[k]
                xmi[lev, k] = xi[k]
        q = 0.5 / dt
        a = 1.5 / dt
        for k in range(N):
            x1r[k] = xmr[3, k]
            x1i[k] = xmi[3, k]
            v1r[k] = (3.0 * xmr[3, k] - 4.0 * xmr[2, k] + xmr[1, k]) * q
            v1i[k] = (3.0 * xmi[3, k] - 4.0 * xmi[2, k] + xmi[1, k]) * q
            v0r = (3.0 * xmr[2, k] - 4.0 * xmr[1, k] + xmr[0, k]) * q
            v0i = (3.0 * xmi[2, k] - 4.0 * xmi[1, k] + xmi[0, k]) * q
            hvr[k] = (-4.0 * x1r[k] + xmr[2, k]) * q
            hvi[k] = (-4.0 * x1i[k] + xmi[2, k]) * q
            har[k] = a * hvr[k] + (-4.0 * v1r[k] + v0r) * q
            hai[k] = a * hvi[k] + (-4.0 * v1i[k] + v0i) * q
            hth[k] = (-4.0 * theta[k] + th_old[k]) * q
            ths[k] = 3.0 * (theta[k] - th_old[k]) + warm_levels[1, k]
    else:
        # from rest: the first step is BDF1 (backward Euler), from the angles it starts at
        a = 1.0 / dt
        _history_bdf1(N, a, x1r, x1i, v1r, v1i, hvr, hvi, har, hai)
        for k in range(N):
            ths[k] = theta[k]
            hth[k] = -a * theta[k]

    total_newton = 0
    max_used = 0
    step = 0
    prev_rms = -1.0
    prev_exc = -1.0
    for cycle in range(max_cycles):
        sum_f2 = 0.0
        pred_max = 0.0
        tip_min = 1e300
        tip_max = -1e300
        pow_sum = 0.0
        diss_sum = 0.0
        fmax = 0.0
        for j in range(steps):
            step += 1
            # wall-time guard, counted in Newton passes (each costs ~N segment updates), which
            # includes the extra work of sub-steps and difficult steps
            if work_cap > 0 and total_newton + step > work_cap:
                return TIME_LIMIT, cycle, step, total_newton, max_used, substeps
            t = step * dt
            if still_water:
                ramp, dramp = 0.0, 0.0
            else:
                ramp, dramp = _ramp(t, t_ramp)
            _harmonic_factors(t, nh, tc, ts)
            age = step + age0   # steps of history behind this one (sets the scheme)
            # BDF1 on the very first step from rest, BDF2 after; the history and the predictor
            # were prepared by the step before (or above, for the first)
            a = 1.0 / dt if age == 1 else 1.5 / dt
            code, its, y1 = _newton(
                N, h, ths, a, hvr, hvi, har, hai, hth, tc, ts, nh, z0, dz, nz, ucos, usin, wcos,
                wsin, ramp, dramp, cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr, newton_tol,
                max_newton, cth, sth, fr, fi, Dr, Di, Kb, A, Bt, y, alpha, betar, betai, gamma)
            total_newton += its
            if its > max_used:
                max_used = its
            if age > 3 and y1 > pred_max:
                pred_max = y1
            if code == 0:
                # the state at the converged angles, kept if the blade stays above the bed. (The
                # last iterate is not good enough for the diagnostics: the inertia terms carry
                # 1/dt^2, so an angle error of newton_tol can move the force by a percent at fine
                # steps.)
                tipr, tipi, deep, power, diss, fdrag, ffric, fam, ffk, fin = _evaluate_accepted(
                    N, h, ths, a, hvr, hvi, har, hai, hth,
                    tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp,
                    cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr, cth, sth, fr, fi, xr, xi, vr, vi,
                    x1r, x1i, v1r, v1i, theta, th_old, 1.5 / dt, 0.5 / dt, age == 1, thp,
                    th_hist[j], xr_hist[j], xi_hist[j], True)
                if deep:
                    code = 3  # converged, but through the bed: the step is too long
            if code != 0:
                # sub-cycling: redo the step as m backward-Euler sub-steps from the last accepted
                # state (fast transients such as a whipping tip); BDF2 resumes afterwards, since
                # the history stays on the uniform grid
                done = False
                for m in (4, 16, 64):
                    for k in range(N):
                        thsub[k] = theta[k]
                        xsr[k] = x1r[k]
                        xsi[k] = x1i[k]
                        vsr[k] = v1r[k]
                        vsi[k] = v1i[k]
                    good = True
                    for sub in range(m):
                        tsub = t - dt + (sub + 1) * dt / m
                        if still_water:
                            ramp, dramp = 0.0, 0.0
                        else:
                            ramp, dramp = _ramp(tsub, t_ramp)
                        _harmonic_factors(tsub, nh, tc, ts)
                        a = m / dt
                        _history_bdf1(N, a, xsr, xsi, vsr, vsi, hvr, hvi, har, hai)
                        for k in range(N):
                            ths[k] = thsub[k]
                            hth[k] = -a * thsub[k]
                        code, its, y1s = _newton(
                            N, h, ths, a, hvr, hvi, har, hai, hth, tc, ts, nh, z0, dz, nz, ucos,
                            usin, wcos, wsin, ramp, dramp, cD, cF, cAM, cFK, mI, B, L, zbed, kbed,
                            amr, newton_tol, max_newton, cth, sth, fr, fi, Dr, Di, Kb, A, Bt, y,
                            alpha, betar, betai, gamma)
                        total_newton += its
                        if code != 0:
                            good = False
                            break
                        _positions(ths, N, h, xsr, xsi, cth, sth)
                        deep = False
                        for k in range(N):
                            if xsi[k] < zbed - BED_TOLERANCE:
                                deep = True
                        if deep:
                            code = 3
                            good = False
                            break
                        for k in range(N):
                            thsub[k] = ths[k]
                            vsr[k] = a * xsr[k] + hvr[k]
                            vsi[k] = a * xsi[k] + hvi[k]
                    if good:
                        done = True
                        substeps += m
                        break
                if not done:
                    if code == 2:
                        return DIVERGED, cycle, step, total_newton, max_used, substeps
                    if code == 3:
                        return THROUGH_BED, cycle, step, total_newton, max_used, substeps
                    return NEWTON_FAILED, cycle, step, total_newton, max_used, substeps
                # the state at the end of the last sub-step (its backward-Euler kinematics)
                tipr, tipi, deep, power, diss, fdrag, ffric, fam, ffk, fin = _evaluate_accepted(
                    N, h, ths, a, hvr, hvi, har, hai, hth,
                    tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin, ramp, dramp,
                    cD, cF, cAM, cFK, mI, B, L, zbed, kbed, amr, cth, sth, fr, fi, xr, xi, vr, vi,
                    x1r, x1i, v1r, v1i, theta, th_old, 1.5 / dt, 0.5 / dt, age == 1, thp,
                    th_hist[j], xr_hist[j], xi_hist[j], False)
            # accept the step: the new level becomes the last one and the predictor the next
            # iterate by swapping the buffers' roles (no copies)
            x1r, xr = xr, x1r
            x1i, xi = xi, x1i
            v1r, vr = vr, v1r
            v1i, vi = vi, v1i
            th_old, theta, ths, thp = theta, ths, thp, th_old
            Fx, Fz = _tip_tension(N, h, fr, fi, cth, sth, ten_hist[j])
            if not (abs(Fx) < 1e300 and abs(tipr) < 1e300):
                return DIVERGED, cycle, step, total_newton, max_used, substeps
            Frig, Prig, Drig = _rigid_reference(N, h, tc, ts, nh, z0, dz, nz, ucos, usin, wcos,
                                                wsin, ramp, dramp, cD, cF, cAM, cFK)
            u0, w0, ut0, wt0 = _flow(0.0, tc, ts, nh, z0, dz, nz, ucos, usin, wcos, wsin,
                                     ramp, dramp)
            rec[j, REC_FX] = Fx
            rec[j, REC_FZ] = Fz
            rec[j, REC_TIPX] = tipr
            rec[j, REC_TIPZ] = tipi
            rec[j, REC_FRIG] = Frig
            rec[j, REC_POWER] = power
            rec[j, REC_PRIG] = Prig
            rec[j, REC_DISS] = diss
            rec[j, REC_DRIG] = Drig
            rec[j, REC_U0] = u0
            rec[j, REC_FDRAG] = fdrag
            rec[j, REC_FAM] = fam
            rec[j, REC_FFK] = ffk
            rec[j, REC_FINERTIA] = fin
            rec[j, REC_FFRIC] = ffric
            sum_f2 += Fx * Fx
            pow_sum += power
            diss_sum += diss
            if abs(Fx) > fmax:
                fmax = abs(Fx)
            if tipr < tip_min:
                tip_min = tipr
            if tipr > tip_max:
                tip_max = tipr
        rms = math.sqrt(sum_f2 / steps)
        exc = tip_max - tip_min
        pw = pow_sum / steps
        cyc_metrics[cycle, CYC_RMS] = rms
        cyc_metrics[cycle, CYC_EXC] = exc
        cyc_metrics[cycle, CYC_POWER] = pw
        cyc_metrics[cycle, CYC_PRED] = pred_max
        cyc_metrics[cycle, CYC_FMAX] = fmax
        cyc_metrics[cycle, CYC_TIPMIN] = tip_min
        cyc_metrics[cycle, CYC_TIPMAX] = tip_max
        cyc_metrics[cycle, CYC_DISS] = diss_sum / steps
        cyc_metrics[cycle, CYC_PERIOD] = 1.0
        # accuracy control: the first Newton correction is the predictor's error; a fast event
        # the step cannot resolve (a blade flipping over) shows as a correction of order 0.1 rad
        # (not in the first wave after a warm start: the interpolated state settles onto the
        # finer grid there, a jolt of the start, not of the motion)
        if predictor_limit > 0.0 and pred_max > predictor_limit and not still_water \
                and not (warm and cycle == 0):
            return TOO_COARSE, cycle + 1, step, total_newton, max_used, substeps
        if cycle >= ramp_cycles + 1 and prev_rms >= 0.0:
            d1 = abs(rms - prev_rms) <= tol * max(abs(rms), 1e-12)
            d2 = abs(exc - prev_exc) <= tol * max(abs(exc), 1e-6 / L)
            if still_water:
                d1 = True
                d2 = True
            if d1 and d2:
                return OK, cycle + 1, step, total_newton, max_used, substeps
            # a subharmonic response (the blade repeats every k waves, e.g. a flip every other
            # wave) never passes the test above: compare each of the last k cycles with the one
            # k waves earlier. (A decaying alternation would pass too, late; its k-cycle average
            # is then as close to the period-1 state as the tolerance.)
            for k in range(2, MAX_PERIOD_MULTIPLE + 1):
                if cycle < ramp_cycles + 2 * k or still_water:
                    continue
                same = True
                for i in range(k):
                    r1 = cyc_metrics[cycle - i, CYC_RMS]
                    r0 = cyc_metrics[cycle - i - k, CYC_RMS]
                    e1 = cyc_metrics[cycle - i, CYC_EXC]
                    e0 = cyc_metrics[cycle - i - k, CYC_EXC]
                    if (abs(r1 - r0) > tol * max(abs(r1), 1e-12)
                            or abs(e1 - e0) > tol * max(abs(e1), 1e-6 / L)):
                        same = False
                        break
                if same:
                    cyc_metrics[cycle, CYC_PERIOD] = k
                    return OK, cycle + 1, step, total_newton, max_used, substeps
        prev_rms = rms
        prev_exc = exc
    return CYCLE_CAP, max_cycles, step, total_newton, max_used, substeps
