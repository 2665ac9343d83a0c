"""Compiled (numba) kernels of the Hexa kinematics. Internal: use :class:`hexa_kinematics.HexaKinematics`.

All arrays are float64, lengths in m, angles in rad. ``geo`` stands for the packed geometry
``(C, cos_lambda, sin_lambda, l, h, A_P, axis_P, limits)`` built by :mod:`hexa_kinematics.kinematics`, with
``limits = [theta_min, theta_max, cos(Psi), cos(phi_max), cos(phi_min), d_min]``.

Status bit layout (int64 per pose), ``bit(chain i, condition k) = 1 << (4 i + k)``:
k = 0 mathematical limit (eq. 11), 1 arm-angle range, 2 spherical cone (Fig. 2), 3 universal-joint angle
(eqs. 12-13); bits 24..38 one per rod pair (i < j) closer than d_min; bit 39 a non-finite input.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

N = 6
PAIRS = np.array([(i, j) for i in range(N) for j in range(i + 1, N)], dtype=np.int64)  # 15 rod pairs
COLLISION_BIT0 = 24
NONFINITE_BIT = 39
CHUNK = 4096  # poses per task in the parallel drivers
# fast-math without 'nnan'/'ninf', so the NaN and infinity checks stay exact
FAST = {"nsz", "arcp", "contract", "afn", "reassoc"}


@njit(cache=True, inline="always")
def rotation(al, be, ga, R):
    """R = Rz(alpha) Ry(beta) Rx(gamma), eq. (1)."""
    ca, sa = math.cos(al), math.sin(al)
    cb, sb = math.cos(be), math.sin(be)
    cg, sg = math.cos(ga), math.sin(ga)
    R[0, 0] = ca * cb
    R[0, 1] = ca * sb * sg - sa * cg
    R[0, 2] = ca * sb * cg + sa * sg
    R[1, 0] = sa * cb
    R[1, 1] = sa * sb * sg + ca * cg
    R[1, 2] = sa * sb * cg - ca * sg
    R[2, 0] = -sb
    R[2, 1] = cb * sg
    R[2, 2] = cb * cg


@njit(cache=True, inline="always")
def plate_points(pose, AP, R, A):
    """A_i^O = P^O + R A_i^P, eq. (2)."""
    rotation(pose[3], pose[4], pose[5], R)
    for i in range(N):
        for r in range(3):
            A[i, r] = pose[r] + R[r, 0] * AP[i, 0] + R[r, 1] * AP[i, 1] + R[r, 2] * AP[i, 2]


@njit(cache=True, inline="always")
def arm_tip(C, cl, sl, l, i, ct, st, B):
    """B_i = C_i + l_i [cos(lambda) cos(theta), -sin(lambda) cos(theta), -sin(theta)], eq. (3), from
    ct = cos(theta_i) and st = sin(theta_i).
    """
    B[i, 0] = C[i, 0] + l[i] * cl[i] * ct
    B[i, 1] = C[i, 1] - l[i] * sl[i] * ct
    B[i, 2] = C[i, 2] - l[i] * st


@njit(cache=True, inline="always")
def seg_dist2(P, Q, i, p2, Q2, j):
    """Squared distance between segments P[i]Q[i] and p2[j]Q2[j] (Ericson, Real-Time Collision Detection,
    sec. 5.1.9). Replaces eq. (14), which is the distance of the infinite lines through the rods.
    """
    d1x, d1y, d1z = Q[i, 0] - P[i, 0], Q[i, 1] - P[i, 1], Q[i, 2] - P[i, 2]
    d2x, d2y, d2z = Q2[j, 0] - p2[j, 0], Q2[j, 1] - p2[j, 1], Q2[j, 2] - p2[j, 2]
    rx, ry, rz = P[i, 0] - p2[j, 0], P[i, 1] - p2[j, 1], P[i, 2] - p2[j, 2]
    a = d1x * d1x + d1y * d1y + d1z * d1z
    e = d2x * d2x + d2y * d2y + d2z * d2z
    f = d2x * rx + d2y * ry + d2z * rz
    c = d1x * rx + d1y * ry + d1z * rz
    b = d1x * d2x + d1y * d2y + d1z * d2z
    denom = a * e - b * b
    s = 0.0
    if denom > 1e-15 * a * e:  # not parallel
        s = min(max((b * f - c * e) / denom, 0.0), 1.0)
    t = (b * s + f) / e
    if t < 0.0:
        t = 0.0
        s = min(max(-c / a, 0.0), 1.0)
    elif t > 1.0:
        t = 1.0
        s = min(max((b - c) / a, 0.0), 1.0)
    dx = rx + d1x * s - d2x * t
    dy = ry + d1y * s - d2y * t
    dz = rz + d1z * s - d2z * t
    return dx * dx + dy * dy + dz * dz


@njit(cache=True, inline="always")
def rod_dist2_if_close(A, B, i, j, d2min):
    """Squared distance of rods i and j, or any value >= d2min when they are surely farther apart than that.

    Early out: the distance of the infinite lines (the paper's eq. 14) bounds the segment distance from below,
    so |r . (d1 x d2)|^2 >= d2min |d1 x d2|^2 proves the rods clear without the full segment test.
    """
    d1x, d1y, d1z = B[i, 0] - A[i, 0], B[i, 1] - A[i, 1], B[i, 2] - A[i, 2]
    d2x, d2y, d2z = B[j, 0] - A[j, 0], B[j, 1] - A[j, 1], B[j, 2] - A[j, 2]
    nx, ny, nz = d1y * d2z - d1z * d2y, d1z * d2x - d1x * d2z, d1x * d2y - d1y * d2x
    rn = (A[i, 0] - A[j, 0]) * nx + (A[i, 1] - A[j, 1]) * ny + (A[i, 2] - A[j, 2]) * nz
    if rn * rn >= d2min * (nx * nx + ny * ny + nz * nz) * 1.0000001:
        return d2min
    return seg_dist2(A, B, i, A, B, j)


@njit(cache=True, fastmath=FAST)
def ik_range(start, stop, poses, C, cl, sl, l, h, AP, axP, lim, detail, theta, status, ratio, cos_cone,
             cos_u, dist):
    """Inverse kinematics and the workspace conditions of Section II.A for poses[start:stop].

    Writes theta (N, 6) and status (N,); with ``detail`` also ratio = |a|/sqrt(b^2+c^2) (eq. 11),
    cos_cone, cos_u (cosines of the cone and universal angles) and dist (N, 15) rod-pair distances.
    """
    R = np.empty((3, 3))
    A = np.empty((N, 3))
    B = np.empty((N, 3))
    d2min = lim[5] * lim[5]
    for k in range(start, stop):
        pose = poses[k]
        st = np.int64(0)
        finite = True
        for r in range(6):
            if not math.isfinite(pose[r]):
                finite = False
        if not finite:
            status[k] = np.int64(1) << NONFINITE_BIT
            for i in range(N):
                theta[k, i] = math.nan
            continue
        plate_points(pose, AP, R, A)
        for i in range(N):
            dx, dy, dz = C[i, 0] - A[i, 0], C[i, 1] - A[i, 1], C[i, 2] - A[i, 2]
            # eq. (6) a = b cos(theta) + c sin(theta), coefficients derived from eq. (3) (see module doc of
            # hexa_kinematics.kinematics: they differ from the paper's eqs. (8)-(10) in the sign of the y terms).
            a = (h[i] * h[i] - l[i] * l[i] - (dx * dx + dy * dy + dz * dz)) / (2.0 * l[i])
            b = cl[i] * dx - sl[i] * dy
            c = -dz
            r2 = b * b + c * c
            disc = r2 - a * a
            if detail:
                ratio[k, i] = abs(a) / math.sqrt(r2)
            if not disc >= 0.0:  # eq. (11) violated: |a| > sqrt(b^2 + c^2) (or NaN: a pose too far to square)
                st |= np.int64(1) << (4 * i)
                theta[k, i] = math.nan
                B[i, 0] = math.nan
                continue
            # eq. (7), in atan2 form, knee-out branch (s = +1, see hexa_kinematics.kinematics):
            # cos(theta) = (a b - c sqrt(D)) / r2, sin(theta) = (a c + b sqrt(D)) / r2
            sq = math.sqrt(disc)
            cth, sth = (a * b - c * sq) / r2, (a * c + b * sq) / r2
            th = math.atan(sth / cth) if cth > 0.0 else math.atan2(sth, cth)  # atan is the cheaper
            theta[k, i] = th
            if th < lim[0] or th > lim[1]:
                st |= np.int64(1) << (4 * i + 1)
            arm_tip(C, cl, sl, l, i, cth, sth, B)
            # rod direction A -> B, unit (|B - A| = h_i by construction)
            wx, wy, wz = (B[i, 0] - A[i, 0]) / h[i], (B[i, 1] - A[i, 1]) / h[i], (B[i, 2] - A[i, 2]) / h[i]
            # spherical cone, Fig. 2 with eq. (13): angle between the rod and the joint axis R axis_P
            ax = R[0, 0] * axP[i, 0] + R[0, 1] * axP[i, 1] + R[0, 2] * axP[i, 2]
            ay = R[1, 0] * axP[i, 0] + R[1, 1] * axP[i, 1] + R[1, 2] * axP[i, 2]
            az = R[2, 0] * axP[i, 0] + R[2, 1] * axP[i, 1] + R[2, 2] * axP[i, 2]
            cc = wx * ax + wy * ay + wz * az
            if cc < lim[2]:
                st |= np.int64(1) << (4 * i + 2)
            # universal joint, eqs. (12)-(13): angle between the arm (C -> B) and the rod (B -> A)
            ux, uy, uz = (B[i, 0] - C[i, 0]) / l[i], (B[i, 1] - C[i, 1]) / l[i], (B[i, 2] - C[i, 2]) / l[i]
            cu = -(ux * wx + uy * wy + uz * wz)
            if cu < lim[3] or cu > lim[4]:
                st |= np.int64(1) << (4 * i + 3)
            if detail:
                cos_cone[k, i] = cc
                cos_u[k, i] = cu
        for p in range(PAIRS.shape[0]):
            i, j = PAIRS[p, 0], PAIRS[p, 1]
            if math.isnan(B[i, 0]) or math.isnan(B[j, 0]):
                if detail:
                    dist[k, p] = math.nan
                continue
            dd = seg_dist2(A, B, i, A, B, j) if detail else rod_dist2_if_close(A, B, i, j, d2min)
            if dd < d2min:
                st |= np.int64(1) << (COLLISION_BIT0 + p)
            if detail:
                dist[k, p] = math.sqrt(dd)
        status[k] = st


@njit(cache=True, parallel=True)
def ik_parallel(poses, C, cl, sl, l, h, AP, axP, lim, theta, status):
    n = poses.shape[0]
    dummy = np.empty((1, 1))
    nchunks = (n + CHUNK - 1) // CHUNK
    for ch in prange(nchunks):
        ik_range(ch * CHUNK, min(n, (ch + 1) * CHUNK), poses, C, cl, sl, l, h, AP, axP, lim, False, theta,
                 status, dummy, dummy, dummy, dummy)


@njit(cache=True)
def ik_serial(poses, C, cl, sl, l, h, AP, axP, lim, detail, theta, status, ratio, cos_cone, cos_u, dist):
    ik_range(0, poses.shape[0], poses, C, cl, sl, l, h, AP, axP, lim, detail, theta, status, ratio, cos_cone,
             cos_u, dist)


FK_OK, FK_NOT_CONVERGED, FK_SINGULAR, FK_OTHER_BRANCH, FK_NONFINITE = 0, 1, 2, 3, 4


@njit(cache=True, inline="always")
def closure_rows(pose, theta, C, cl, sl, l, AP, R, A, B, W, M):
    """Rod vectors w_i = B_i - A_i (W) and moment arms m_i = (R A_i^P) x w_i (M) at (pose, theta).

    The velocity relation of the closure |B_i - A_i| = h_i is J_x [v; omega] = J_theta theta_dot with
    J_x rows [w_i^T, m_i^T] and J_theta = diag(w_i . dB_i/dtheta_i) (see jacobian_kernel()).
    """
    plate_points(pose, AP, R, A)
    for i in range(N):
        arm_tip(C, cl, sl, l, i, math.cos(theta[i]), math.sin(theta[i]), B)
        for r in range(3):
            W[i, r] = B[i, r] - A[i, r]
        rx, ry, rz = A[i, 0] - pose[0], A[i, 1] - pose[1], A[i, 2] - pose[2]
        M[i, 0] = ry * W[i, 2] - rz * W[i, 1]
        M[i, 1] = rz * W[i, 0] - rx * W[i, 2]
        M[i, 2] = rx * W[i, 1] - ry * W[i, 0]


@njit(cache=True)
def jacobian_kernel(pose, theta, C, cl, sl, l, AP, Jx, jt):
    """J_x (6, 6) and the diagonal of J_theta (6,) of J_x [v; omega] = J_theta theta_dot at (pose, theta).

    Differentiating |B_i - A_i|^2 = h_i^2 (eq. 5): w_i . (dB_i/dtheta_i) theta_dot_i = w_i . v + m_i . omega.
    """
    R = np.empty((3, 3))
    A = np.empty((N, 3))
    B = np.empty((N, 3))
    W = np.empty((N, 3))
    M = np.empty((N, 3))
    closure_rows(pose, theta, C, cl, sl, l, AP, R, A, B, W, M)
    for i in range(N):
        for r in range(3):
            Jx[i, r] = W[i, r]
            Jx[i, 3 + r] = M[i, r]
        ct, st = math.cos(theta[i]), math.sin(theta[i])
        # dB_i/dtheta_i = l_i [-cos(lambda) sin(theta), sin(lambda) sin(theta), -cos(theta)], from eq. (3)
        jt[i] = l[i] * (-W[i, 0] * cl[i] * st + W[i, 1] * sl[i] * st - W[i, 2] * ct)


@njit(cache=True, inline="always")
def solve6(J, f, x):
    """Solve J x = f for a 6x6 system by Gaussian elimination with partial pivoting (J, f overwritten).

    Returns False when a pivot is zero or negligible (singular J).
    """
    scale = 0.0
    for r in range(N):
        for c in range(N):
            scale = max(scale, abs(J[r, c]))
    for c in range(N):
        p = c
        for r in range(c + 1, N):
            if abs(J[r, c]) > abs(J[p, c]):
                p = r
        if abs(J[p, c]) <= 1e-14 * scale:
            return False
        if p != c:
            for k in range(N):
                J[c, k], J[p, k] = J[p, k], J[c, k]
            f[c], f[p] = f[p], f[c]
        for r in range(c + 1, N):
            m = J[r, c] / J[c, c]
            for k in range(c, N):
                J[r, k] -= m * J[c, k]
            f[r] -= m * f[c]
    for r in range(N - 1, -1, -1):
        s = f[r]
        for k in range(r + 1, N):
            s -= J[r, k] * x[k]
        x[r] = s / J[r, r]
    return True


@njit(cache=True, inline="always")
def ann_guess(theta, in_mean, in_std, W1, b1, W2, b2, W3, b3, Ws, out_mean, out_std, q, x, h1, h2):
    """The forward-kinematics network (Section II.B): q = out_std * (W3 tanh(W2 tanh(W1 x + b1) + b2) + b3
    + Ws x) + out_mean, with x = (theta - in_mean) / in_std.
    """
    for i in range(N):
        x[i] = (theta[i] - in_mean[i]) / in_std[i]
    for j in range(W1.shape[0]):
        s = b1[j]
        for i in range(N):
            s += W1[j, i] * x[i]
        h1[j] = math.tanh(s)
    for j in range(W2.shape[0]):
        s = b2[j]
        for i in range(W2.shape[1]):
            s += W2[j, i] * h1[i]
        h2[j] = math.tanh(s)
    for j in range(N):
        s = b3[j]
        for i in range(W3.shape[1]):
            s += W3[j, i] * h2[i]
        for i in range(N):
            s += Ws[j, i] * x[i]
        q[j] = s * out_std[j] + out_mean[j]


@njit(cache=True)
def fk_range(start, stop, thetas, guesses, use_guess, C, cl, sl, l, h, AP, in_mean, in_std, W1, b1, W2, b2,
             W3, b3, Ws, out_mean, out_std, tol, max_iter, poses, status, iters):
    """Forward kinematics of thetas[start:stop]: ANN guess (or ``guesses``), then Newton-Raphson on the
    closure residuals f_i = |B_i - A_i|^2 - h_i^2 (eq. 5) with the analytic Jacobian
    df/dq = -2 [w_i^T, m_i^T E(alpha, beta)], E mapping Euler-angle rates to angular velocity.
    """
    R = np.empty((3, 3))
    A = np.empty((N, 3))
    B = np.empty((N, 3))
    W = np.empty((N, 3))
    M = np.empty((N, 3))
    J = np.empty((N, N))
    f = np.empty(N)
    dq = np.empty(N)
    q = np.empty(N)
    x = np.empty(N)
    h1 = np.empty(W1.shape[0])
    h2 = np.empty(W2.shape[0])
    for k in range(start, stop):
        theta = thetas[k]
        finite = True
        for i in range(N):
            if not math.isfinite(theta[i]):
                finite = False
        if not finite:
            status[k] = FK_NONFINITE
            iters[k] = 0
            for r in range(N):
                poses[k, r] = math.nan
            continue
        if use_guess:
            for r in range(N):
                q[r] = guesses[k, r]
        else:
            ann_guess(theta, in_mean, in_std, W1, b1, W2, b2, W3, b3, Ws, out_mean, out_std, q, x, h1, h2)
        st = FK_NOT_CONVERGED
        it = 0
        while it < max_iter:
            it += 1
            closure_rows(q, theta, C, cl, sl, l, AP, R, A, B, W, M)
            sa, ca = math.sin(q[3]), math.cos(q[3])
            sb, cb = math.sin(q[4]), math.cos(q[4])
            for i in range(N):
                f[i] = -(W[i, 0] * W[i, 0] + W[i, 1] * W[i, 1] + W[i, 2] * W[i, 2] - h[i] * h[i])
                J[i, 0] = -2.0 * W[i, 0]
                J[i, 1] = -2.0 * W[i, 1]
                J[i, 2] = -2.0 * W[i, 2]
                # omega = E [alpha_dot, beta_dot, gamma_dot]; E columns z, Rz(alpha) y, Rz(alpha) Ry(beta) x
                J[i, 3] = -2.0 * M[i, 2]
                J[i, 4] = -2.0 * (-sa * M[i, 0] + ca * M[i, 1])
                J[i, 5] = -2.0 * (ca * cb * M[i, 0] + sa * cb * M[i, 1] - sb * M[i, 2])
            if not solve6(J, f, dq):
                st = FK_SINGULAR
                break
            step = 0.0
            for r in range(N):
                q[r] += dq[r]
                step = max(step, abs(dq[r]))
            if not math.isfinite(step):
                break
            if step < tol:
                st = FK_OK
                break
        if st == FK_OK:
            # the knee-out branch of eq. (7) must hold at the solution, else Newton found another assembly
            plate_points(q, AP, R, A)
            for i in range(N):
                dx, dy, dz = C[i, 0] - A[i, 0], C[i, 1] - A[i, 1], C[i, 2] - A[i, 2]
                b = cl[i] * dx - sl[i] * dy
                c = -dz
                if c * math.cos(theta[i]) - b * math.sin(theta[i]) > 1e-12:
                    st = FK_OTHER_BRANCH
        for r in range(N):
            poses[k, r] = q[r]
        status[k] = st
        iters[k] = it


@njit(cache=True, parallel=True)
def fk_parallel(thetas, guesses, use_guess, C, cl, sl, l, h, AP, in_mean, in_std, W1, b1, W2, b2, W3, b3, Ws,
                out_mean, out_std, tol, max_iter, poses, status, iters):
    n = thetas.shape[0]
    nchunks = (n + CHUNK - 1) // CHUNK
    for ch in prange(nchunks):
        fk_range(ch * CHUNK, min(n, (ch + 1) * CHUNK), thetas, guesses, use_guess, C, cl, sl, l, h, AP, in_mean,
                 in_std, W1, b1, W2, b2, W3, b3, Ws, out_mean, out_std, tol, max_iter, poses, status, iters)
