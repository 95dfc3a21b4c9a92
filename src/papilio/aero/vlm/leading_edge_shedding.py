"""Leading-edge vortex shedding triggered by the leading-edge suction parameter (LESP).

``leading_edge = "shedding"`` of :class:`papilio.aero.vlm.VortexLatticeModel`: the discrete-vortex
model of Ramesh, Gopalarathnam, Granlund, Ol & Edwards (2014, J. Fluid Mech. 751, 500-538, the
"LDVM") carried to the vortex-ring lattice strip by strip, as Hirato, Shen, Gopalarathnam &
Edwards do for finite wings (AIAA papers 2019-2021 and J. Aircraft, "vortex-sheet representation
of leading-edge vortex shedding from finite wings"). What follows is papilio's reading of the
idea; no code of those works is used.

The leading-edge suction parameter of a strip
---------------------------------------------
Thin-airfoil theory writes the bound vortex sheet of a chord ``c`` in a stream ``U`` as
``gamma(theta) = 2 U [A_0 (1 + cos theta) / sin theta + sum_n A_n sin(n theta)]`` with
``x = c (1 - cos theta) / 2``. Only the ``A_0`` term is singular at the leading edge; ``A_0`` is
the LESP (Ramesh et al. 2014: the flow round the edge stays attached while ``|A_0|`` is below a
critical value set by the edge's shape and the Reynolds number). Near the edge the ``A_0`` term
dominates, so the circulation of the first chordwise panel ``0 <= x <= d`` is

    ``Gamma_1 = int_0^d gamma dx = U c A_0 int_0^theta_1 (1 + cos theta) dtheta
    = U c A_0 (theta_1 + sin theta_1)``,  ``theta_1 = arccos(1 - 2 d / c)``.

a fraction ``(theta_1 + sin theta_1) / pi`` of the flat plate's total ``pi U c A_0`` (for a flat
plate ``gamma`` is the ``A_0`` term alone). The lattice lumps panel 1's vorticity on its
quarter-chord line, the leading segment of the first ring row, and its lumped vortices do not
converge to those integrals at the singular edge: the 2D lumped-vortex flat plate (vortices at
the panels' quarter chords, collocation at three quarters, Katz & Plotkin 2001 sec. 11.1) has the
exact total circulation, but its first vortex holds 0.893 of the integral for 6 equal panels
and 0.886-0.898 for 4 to 16 (the empirical factor 1.13 of the UVLM-with-LESP literature is
1 / 0.886). papilio therefore uses the discrete fraction: with ``f_j`` the first lumped vortex's
share of the total circulation of a 2D lumped-vortex flat plate on strip j's chordwise panel
division (:func:`first_panel_factor`), the strip's LESP is

    ``LESP_j = Gamma_le,j / (U_j c_j pi f_j)``,

exact for the discrete 2D flat plate, with ``Gamma_le,j`` the net circulation of strip j's
leading-edge segment (its first bound ring plus the attached segment of its leading-edge sheet,
below), ``c_j`` the strip's chord and ``U_j`` the speed of the air relative to the wing at the
strip's leading edge from the free stream and the wing's motion alone (no induced velocity: it is
fixed within the step, so that the LESP is linear in the circulations). On a flat wing a strip's
LESP is then ``Gamma_strip / (pi U c)``, its total bound circulation over ``pi U c``, whatever
the local downwash (``tests/aero/test_aero_vlm_shedding.py`` checks the 3D lattice against it).
The sign is the circulation's: positive where the strip's bound circulation is positive.

The leading-edge sheet
----------------------
Each surface carries a second wake, a ring lattice whose node row 0 lies on the first ring row's
leading segment (the ring nodes' row 0) and whose rows run away from the edge, newest first: the
same structure as the trailing-edge wake (:class:`~papilio.aero.vlm.wake.Wake`), convected by the
same integrator with the same cores, ages and age limit. Every step a row is shed. Its strength
on strip j is

- the previous newest strength where ``|LESP_j|`` stays at or below ``LESP_crit``: no new free
  vorticity leaves the edge (the segment between rows 0 and 1 carries nothing); the attached
  segment keeps the circulation that earlier shedding left bound at the edge;
- an unknown where ``|LESP_j|`` would exceed ``LESP_crit``, fixed by ``LESP_j = +-LESP_crit``
  (the sign of the would-be value): the vorticity above the critical value leaves the edge as
  the free segment between rows 0 and 1, a leading-edge vortex that rolls up in the free flow.

A strip's sheet therefore holds free spanwise vorticity only where it shed, and Kelvin's theorem
holds strip by strip: bound circulation plus the free circulation of both sheets is zero (every
ring is closed). Sheets that carry no circulation are cut back to their newest row, so a model
that never sheds does the same work as ``"lesp"`` and gives bit-identical results.

Where a new vortex is born
--------------------------
The vortex shed in a step is born *on the edge*: node rows 0 and 1 of the sheet both lie on the
leading-edge segment (the newest ring has no area), and the newborn free segment has the
attached segment's core wherever the wings see it (:func:`shed_sheet_row`; the solver's cores).
The newborn and the bound vorticity it leaves then coincide, so the wing's no-penetration
solution is the one with the sheets held, and the newborn's strength is exactly the excess of
the would-be leading-edge circulation over the limit, ``e_j - Gamma_le,j``: the vorticity above
the critical value leaves the edge, and in the limit of small steps the shed circulation per
step is the flux over that step (it halves when the step halves). In the next step the newborn
leaves the edge with the edge's relative wind (the free stream minus the edge's motion) and
takes the sheet's core; from then on it is a free vortex of the sheet like any other.

Why not a vortex placed off the edge, as the trailing-edge wake's newest row is (a quarter of the
way along the local wind, papilio's placement before) or as Ramesh et al. 2014 place each new
discrete vortex (a third of the way to the previous one): the lattice lumps the bound
vorticity near the edge on one vortex a quarter panel behind it, and a newborn a fraction of a
millimetre from that vortex, inside a core of the sheet's size, hardly changes the flow at the
collocation points. The limit then needs a newborn many times the excess (its strength scales
like its distance over the core squared, so it grows as the step shrinks); a step later the
same vortex, further off, acts with its full strength, the limit is overshot and the strip
stops shedding, and the next steps repeat it. That was the step-to-step roughness of the loads
at stroke reversal and at the ends of the shedding intervals, and the divergence at small
steps (docs/aerodynamics.md, "Leading-edge vortex shedding", has the measurements, the
third-of-the-way rule included).

The solve
---------
With the geometry fixed in the step, ``LESP_j = +-crit`` reads ``Gamma_0j + G_j = e_j``,
``e_j = +-crit U_j pi c_j f_j``. Substituting ``G_j = e_j - Gamma_0j`` into the
no-penetration rows removes the extra unknowns: the column of ring ``(0, j)`` loses the newest
sheet ring's influence column and the right-hand side loses ``e_j`` times it (the bordered system
reduced by its Schur complement, one dense solve of the lattice's size). Which strips shed is
found by a solve with the sheets' strengths held, then solves with the flagged strips
constrained, adding strips whose LESP now exceeds the critical value, at most
:data:`MAX_FLAG_ITERATIONS` times; a flag is never dropped within a step (shedding lowers the
neighbours' LESP far less than the edge's own).

Loads
-----
The segment forces (Kutta-Joukowski with the local velocity, which now includes the sheets'
induction, and the attached sheet segment's circulation on the leading-edge segment) plus
``rho dGamma/dt A n`` of the bound rings, then the ``"lesp"`` force model's rule
(:func:`papilio.aero.vlm.leading_edge.apply`): the normal parts, plus the suction the LESP limit
allows.

Frames: everything is in the inertial frame.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from papilio.aero.vlm.wake import Wake

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: Smallest core radius of the sheets' free segments, in mean chords: the solver's default
#: (``VortexLatticeModel(leading_edge_core_radius=...)``) and the animal cases' (set by
#: :class:`papilio.simulate.runs.Simulation` from the wing's area over its length). A length
#: of the wing, not of the mesh, so that the model is the same on every mesh; a real
#: leading-edge vortex grows to the chord's size within a stroke. Why not thinner: the sheet
#: leaves the edge along the plate and lies 1-3 mm above the panels (no roll-up at these
#: cores), where the lattice holds no-penetration only at the collocation points. With thinner
#: cores the loads turn rough as the step shrinks: an AR 4 plate started at 30 deg
#: (docs/aerodynamics.md) stays smooth at U dt = c/6, c/12 and c/24 with 0.45 and 0.6 mean
#: chords, not with 0.3 (rough at c/24) or 0.1-0.2 (rough at c/12); the prescribed butterfly
#: on 4 x 8 panels diverged with 0.1, was rough with 0.3 (lift roughness 0.99 over its second
#: flap) and smoothest with 0.6 (0.22 over its third; 0.9 gave 0.42 in a trial that kept the
#: whole wake).
SHEET_CORE_CHORDS = 0.6
#: Solves per step after the first one (each may add shedding strips).
MAX_FLAG_ITERATIONS = 5


def first_panel_factor(node_fractions: FloatArray) -> FloatArray:
    """``pi f``: the first lumped vortex's circulation over ``U c A_0`` on a flat plate.

    ``f`` is the first vortex's share of the total circulation of the 2D lumped-vortex flat
    plate (vortex at each panel's quarter chord, collocation at its three-quarter chord) on
    the given chordwise division (see the module docstring).

    Parameters
    ----------
    node_fractions
        (..., nc + 1) chordwise panel nodes of each strip as fractions of its chord, from 0
        (leading edge) to 1, increasing.

    Returns
    -------
    numpy.ndarray
        (...,) ``pi f`` (``pi`` for one panel; ``(theta_1 + sin theta_1)`` times 0.893 for six
        equal panels).
    """
    x = np.asarray(node_fractions, dtype=float)
    flat = x.reshape(-1, x.shape[-1])
    out = np.empty(flat.shape[0])
    for k, nodes in enumerate(flat):
        h = np.diff(nodes)
        vortex = nodes[:-1] + 0.25 * h
        colloc = nodes[:-1] + 0.75 * h
        influence = 1.0 / (2.0 * np.pi * (colloc[:, None] - vortex[None, :]))
        gamma = np.linalg.solve(influence, np.ones(h.size))  # unit downwash: alpha U = 1
        out[k] = np.pi * gamma[0] / gamma.sum()
    return out.reshape(x.shape[:-1])


def strip_lesp(le_circulation: FloatArray, speed: FloatArray, scale: FloatArray) -> FloatArray:
    """``LESP_j = Gamma_le,j / (U_j s_j)`` with ``s_j = pi c_j f_j``.

    Parameters
    ----------
    le_circulation
        (ns,) net circulation [m^2/s] of each strip's leading-edge segment.
    speed
        (ns,) relative air speed [m/s] at each strip's leading edge.
    scale
        (ns,) ``pi c_j f_j`` [m] (:func:`first_panel_factor` times the chord).

    Returns
    -------
    numpy.ndarray
        (ns,) LESP, 0 where the speed is 0.
    """
    denominator = speed * scale
    out = np.zeros_like(np.asarray(le_circulation, dtype=float))
    ok = denominator > 0
    out[ok] = le_circulation[ok] / denominator[ok]
    return out


def shed_sheet_row(sheet: Wake, leading_edge: FloatArray, displacement: FloatArray, dt: float,
                   max_age: float | None) -> None:
    """Convect a leading-edge sheet and shed a new row whose strength holds the previous one's.

    The newest ring is born with no area: its two node rows (0 and 1) both lie on the leading
    edge, so the vortex this step sheds starts on the edge (module docstring, "Where a new
    vortex is born"). The row that was on the edge one step ago has moved with the edge's
    relative wind (the sheet's row-0 and row-1 velocities are the free stream's) and is now
    row 2.

    Parameters
    ----------
    sheet
        The sheet (changed in place).
    leading_edge
        (ns + 1, 3) the first ring row's leading nodes [m] now.
    displacement
        Displacement [m] of the sheet's nodes over the step (its shape).
    dt
        Step [s].
    max_age
        Age limit [s] of the rows (None: keep all).
    """
    sheet.advance(displacement, dt)
    # rows 0 and 1 moved together; row 0 returns to the edge, the newborn row joins it there
    sheet.nodes[0] = leading_edge
    sheet.ages[0] = 0.0
    sheet.shed_row(leading_edge)
    if sheet.n_rows > 1:
        sheet.strengths[0] = sheet.strengths[1]
    sheet.truncate(max_age)
    cut_back(sheet)


def cut_back(sheet: Wake) -> None:
    """Drop every row of a sheet that carries no circulation at all but the newest one.

    The newest ring stays (both its node rows on the edge, where the next shedding's vortex is
    born).

    Parameters
    ----------
    sheet
        The sheet (changed in place).
    """
    if sheet.n_rows > 1 and not np.any(sheet.strengths):
        sheet.nodes = sheet.nodes[:2]
        sheet.strengths = sheet.strengths[:1]
        sheet.ages = sheet.ages[:2]


def constrained_solve(
    solve: Callable[[FloatArray, FloatArray], FloatArray],
    matrix: FloatArray,
    rhs: FloatArray,
    le_columns: NDArray[np.int64],
    held: FloatArray,
    newest_influence: Callable[[], FloatArray],
    speed: FloatArray,
    scale: FloatArray,
    critical: float,
) -> tuple[FloatArray, FloatArray, BoolArray, FloatArray]:
    """Circulations with the LESP limit on every strip (module docstring, "The solve").

    Parameters
    ----------
    solve
        ``solve(A, b)``: the dense solver.
    matrix, rhs
        (P, P) and (P,) no-penetration system of the bound rings, every known strength (the
        older sheet rows included, the newest sheet rows excluded) on the right-hand side.
    le_columns
        (S,) index of each strip's leading-edge ring in the unknown vector (all surfaces).
    held
        (S,) newest sheet ring strengths [m^2/s] where a strip does not shed.
    newest_influence
        Returns the (P, S) normal-velocity influence [1/m] of the newest sheet rings (called
        only where needed).
    speed, scale
        (S,) ``U_j`` [m/s] and ``pi c_j f_j`` [m] (:func:`strip_lesp`).
    critical
        ``LESP_crit`` (> 0).

    Returns
    -------
    gamma
        (P,) bound ring circulations [m^2/s].
    newest
        (S,) newest sheet ring strengths [m^2/s].
    shedding
        (S,) strips that shed this step.
    effective_matrix
        The (P, P) matrix of the last solve: the circulations' response to the collocation
        points' normal velocity (the added-mass operator's influence).
    """
    held = np.asarray(held, dtype=float)
    influence: FloatArray | None = None
    base_rhs = rhs
    if np.any(held):
        influence = newest_influence()
        base_rhs = rhs - influence @ held
    gamma = solve(matrix, base_rhs)
    lesp = strip_lesp(gamma[le_columns] + held, speed, scale)
    shedding = np.abs(lesp) > critical
    if not np.any(shedding):
        return gamma, held.copy(), shedding, matrix
    target = np.zeros_like(held)
    newest = held.copy()
    effective = matrix
    for _ in range(MAX_FLAG_ITERATIONS):
        new = shedding & (target == 0.0)
        target[new] = np.sign(lesp[new]) * critical * speed[new] * scale[new]
        if influence is None:
            influence = newest_influence()
        effective = matrix.copy()
        cols = le_columns[shedding]
        effective[:, cols] -= influence[:, shedding]
        strengths = np.where(shedding, target, held)
        gamma = solve(effective, rhs - influence @ strengths)
        newest = np.where(shedding, target - gamma[le_columns], held)
        lesp = strip_lesp(gamma[le_columns] + newest, speed, scale)
        more = ~shedding & (np.abs(lesp) > critical)
        if not np.any(more):
            break
        shedding = shedding | more
    return gamma, newest, shedding, effective
