"""Kernel interpolation at arbitrary points (probes), over the owned fluid rows of a rank.

For a point M, with V_b = m_b / rho_b over fluid particles b:

    phi_M = sum_b V_b W(|r_M - r_b|)                  (fluid fraction, 1 inside the fluid)
    psi_M = sum_w V_w W(|r_M - r_w|), w wall rows      (solid fraction, 1 inside a wall)
    <f>_M = sum_b V_b f_b W(|r_M - r_b|) / phi_M     (Shepard-normalised value)

Each rank returns its partial sums over the rows it owns, one per cell column of the slab
axis that the point's support spans (the point's column and the one on either side): a
column belongs to one rank and its rows are in the same (cell, id) order on any
decomposition, so each partial sum has the same bits on any number of ranks. The global
sum (one Allreduce) adds only exact zeros to each of them, and the three columns are then
added in order: a point's value has the same bits on any number of ranks.
"""

import math

import numba as nb

from ..kernels import w
from ..neighbours import point_cell
from ..particles import FLUID


@nb.njit(cache=True)
def point_sums(points, x, v, rho, p, mass, kind, owned, start, lo, dims,
               origin, size, dim, h, kern, sig, axis, out):
    """out[m, s] = (sum V W, sum V W p, sum V W u_x, u_y, u_z over fluid rows; sum V W over
    wall rows) at points[m] over the owned rows in the cell column s - 1 along `axis` (the
    slab axis) from the point's own."""
    r2max = 4.0 * h * h
    for m in range(points.shape[0]):
        for s in range(3):
            for q in range(6):
                out[m, s, q] = 0.0
        px, py, pz = point_cell(points[m, 0], points[m, 1], points[m, 2], lo, origin, size,
                                dim)
        zr = 1 if dim == 3 else 0
        for cz in range(pz - zr, pz + zr + 1):
            if cz < 0 or cz >= dims[2]:
                continue
            for cy in range(py - 1, py + 2):
                if cy < 0 or cy >= dims[1]:
                    continue
                for cx in range(max(px - 1, 0), min(px + 1, dims[0] - 1) + 1):
                    cell = cx + dims[0] * (cy + dims[1] * cz)
                    if axis == 0:
                        s = cx - px + 1
                    elif axis == 1:
                        s = cy - py + 1
                    else:
                        s = cz - pz + 1
                    for b in range(start[cell], start[cell + 1]):
                        if not owned[b]:
                            continue
                        rx = points[m, 0] - x[b, 0]
                        ry = points[m, 1] - x[b, 1]
                        rz = points[m, 2] - x[b, 2]
                        r2 = rx * rx + ry * ry + rz * rz
                        if r2 >= r2max:
                            continue
                        vw = mass[b] / rho[b] * w(math.sqrt(r2), h, kern, sig)
                        if kind[b] != FLUID:
                            out[m, s, 5] += vw
                            continue
                        out[m, s, 0] += vw
                        out[m, s, 1] += vw * p[b]
                        out[m, s, 2] += vw * v[b, 0]
                        out[m, s, 3] += vw * v[b, 1]
                        out[m, s, 4] += vw * v[b, 2]
