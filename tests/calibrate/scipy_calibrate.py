#!/usr/bin/env python3
"""Independent reference for lindelta's geometric calibration (scipy).

    scipy_calibrate.py IN OUT

IN (whitespace-separated numbers, one record a line):
    mode                       0: --frame base, 1: --frame external
    3 × nominal chain          f0x f0y f0z sx sy sz bx by bz l home dmin dmax
    N × row                    rho1 rho2 rho3 mx my mz  (encoder readings d − home [m], measured [m])
OUT: the identified numbers, one a line, in lindelta's order (per chain
c_x c_y c_z [mm], inclination, azimuth [deg], l [mm]; then the device origin
[mm] and roll, pitch, yaw [deg] with --frame external), then the residual RMS [mm].

Its own parameterisation: per chain the sphere centre at count 0 (c_i, 3),
the rail direction by two angles about the nominal (normalised), the link
length; the device frame as a rotation vector and a shift. Its own forward
kinematics (trilateration), scipy.optimize.least_squares ('trf', numerical
Jacobian), and the frame convention (the rails' travel ends aligned to the
drawing's, Kabsch) applied afterwards.
Exits non-zero (with the reason) if scipy is missing: the test then fails."""
import sys

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation


def fk(c, s, l, rho):
    """Platform centres (N×3) for readings rho (N×3): the mode below the centres' plane."""
    C = [c[i] + rho[:, i:i + 1] * s[i] for i in range(3)]
    ex = C[1] - C[0]
    d = np.linalg.norm(ex, axis=1, keepdims=True)
    ex = ex / d
    i_ = np.sum(ex * (C[2] - C[0]), axis=1, keepdims=True)
    ey = C[2] - C[0] - i_ * ex
    j = np.linalg.norm(ey, axis=1, keepdims=True)
    ey = ey / j
    ez = np.cross(ex, ey)
    ez = np.where(ez[:, 2:3] > 0, -ez, ez)
    x = (l[0] ** 2 - l[1] ** 2 + d ** 2) / (2 * d)
    y = (l[0] ** 2 - l[2] ** 2 + i_ ** 2 + j ** 2) / (2 * j) - i_ * x / j
    z = np.sqrt(np.maximum(l[0] ** 2 - x ** 2 - y ** 2, 0))
    return C[0] + x * ex + y * ey + z * ez


def tangents(s):
    h = np.cross([0, 0, 1.0], s)
    h /= np.linalg.norm(h)
    return h, np.cross(s, h) / np.linalg.norm(np.cross(s, h))


def unpack(x, c0, s0, l0, ext, R0, t0):
    c, s, l = [], [], []
    for i in range(3):
        p = x[6 * i:6 * i + 6]
        u, w = tangents(s0[i])
        v = s0[i] + p[3] * u + p[4] * w
        c.append(c0[i] + p[0:3])
        s.append(v / np.linalg.norm(v))
        l.append(l0[i] + p[5])
    if ext:
        R = Rotation.from_rotvec(x[18:21]).as_matrix() @ R0
        t = t0 + x[21:24]
    else:
        R, t = np.eye(3), np.zeros(3)
    return c, s, l, R, t


def kabsch(a, b):
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    U, _, Vt = np.linalg.svd((a - ca).T @ (b - cb))
    D = np.diag([1, 1, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, cb - R @ ca


def main(argv):
    with open(argv[1]) as f:
        vals = [list(map(float, line.split())) for line in f if line.strip()]
    ext = vals[0][0] > 0.5
    chains = np.array(vals[1:4])
    f0, s0, b0, l0, home = chains[:, 0:3], chains[:, 3:6], chains[:, 6:9], chains[:, 9], chains[:, 10]
    dmin, dmax = chains[:, 11], chains[:, 12]
    rows = np.array(vals[4:])
    rho, m = rows[:, 0:3], rows[:, 3:6]
    c0 = [f0[i] + home[i] * s0[i] - b0[i] for i in range(3)]
    # The device frame to start from: the rigid fit of the measurements to the drawing.
    R0, t0 = kabsch(m, fk(c0, s0, l0, rho)) if ext else (np.eye(3), np.zeros(3))

    def residuals(x):
        c, s, l, R, t = unpack(x, c0, s0, l0, ext, R0, t0)
        return (fk(c, s, l, rho) - (m @ R.T + t)).ravel()

    x0 = np.zeros(24 if ext else 18)
    sol = least_squares(residuals, x0, method="trf", jac="3-point", x_scale=1e-3, xtol=1e-15, ftol=1e-15, gtol=1e-15,
                        max_nfev=2000)
    c, s, l, R, t = unpack(sol.x, c0, s0, l0, ext, R0, t0)
    if ext:  # the frame convention: the rails' travel ends closest to the drawing's
        ends = lambda cc, ss: np.array([cc[i] + (d - home[i]) * ss[i] for i in range(3) for d in (dmin[i], dmax[i])])
        Rg, tg = kabsch(ends(c, s), ends(c0, s0))
        c = [Rg @ ci + tg for ci in c]
        s = [Rg @ si for si in s]
        R, t = Rg @ R, Rg @ t + tg
    out = []
    for i in range(3):
        out += list(c[i] * 1e3)
        out += [np.degrees(np.arcsin(-s[i][2])), np.degrees(np.arctan2(-s[i][1], -s[i][0])), l[i] * 1e3]
    if ext:
        out += list(t * 1e3)
        out += list(np.degrees([np.arctan2(R[2, 1], R[2, 2]), np.arcsin(-R[2, 0]), np.arctan2(R[1, 0], R[0, 0])]))
    res = sol.fun.reshape(-1, 3)
    out.append(np.sqrt(np.mean(np.sum(res ** 2, axis=1))) * 1e3)
    with open(argv[2], "w") as f:
        for v in out:
            f.write(repr(float(v)) + "\n")
    return 0 if sol.success else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
