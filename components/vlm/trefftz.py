"""Induced drag in the Trefftz plane, and the least induced drag a wake can have at a given lift.

The wake. Every strip of the lattice sheds, far downstream, two 2-D point vortices in the y-z plane at
its legs (its representative, last chordwise panel's a and b): -G at a and +G at b, G the strip's
circulation (the sum over its chordwise panels; rho = 1, V = 1). Coincident ends act as one vortex: two
strips of a surface share an edge, and a strut or jury ends on a strip edge of its host.

The drag is the wake's kinetic energy (Munk; Katz & Plotkin sec. 8.1):
    D = -1/(8 pi) sum_kl kappa_k kappa_l ln(|r_k - r_l|^2 + delta_kl^2),   kappa = the point vortices,
which is the Trefftz integral rho/2 sum_s G_s (flux of normal wash through strip s) evaluated exactly
through the stream function (the flux through a segment is the stream-function difference between its
ends), instead of sampling the wash at one point per strip. Two properties follow that the sampled
form lacks:
- it is symmetric in the loads, so D = G^T M G and the least drag at a lift is a linear system;
- a closed loop of constant circulation (the wing and a strut between their junctions, carrying +g
  and -g) sheds nothing and costs nothing, as in Prandtl's box-wing theorem. The sampled form charged
  it, and the loop's share is what a coarse junction mesh gets wrong: on the TBW-I it moved CDi by
  8 % between meshes x1 and x4 (e 0.924 to 1.007), and an optimiser could lower CDi below the
  least drag the wake allows (strut station driven onto a section break, e 1.28 on mesh x2).
delta: each vortex stands for the sheet its strips shed over their width; a uniform sheet of width h
has the self-energy of a point vortex with core h exp(-3/2) (the log-energy of a segment), so delta
of a node = exp(-3/2) x the mean width of the strips meeting there (half that at a free end, which
only one strip sheds to), and delta_kl^2 = (delta_k^2 + delta_l^2) / 2 between two nodes. A core per
node, not per strip, is what makes coincident ends one vortex: with a core per strip, two strips of
unequal width carrying the same load across their shared edge would not cancel, and the form would
reward saw-tooth loads.

Lift in the Trefftz plane: L = sum_s G_s (b_s - a_s)_y (Kutta-Joukowski on the wake).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SHEET_CORE = np.exp(-1.5)  # point-vortex core equivalent to a uniform sheet, per unit sheet width
MERGE = 0.05  # ends closer than this x the narrower of their strips' widths are one vortex


@dataclass(frozen=True)
class Wake:
    """Point vortices of the strips' wakes: ends (2S, 2) = [a; b] in (y, z); node (2S,) the vortex each
    end belongs to; count (nodes,) ends per node; width (S,) strip y-z widths."""

    ends: np.ndarray
    node: np.ndarray
    count: np.ndarray
    width: np.ndarray

    @property
    def n_strips(self) -> int:
        return len(self.width)


def wake_of(a: np.ndarray, b: np.ndarray) -> Wake:
    """The wake of strips with legs at a and b ((S, 3) or (S, 2): y, z taken from the last two).

    Ends are grouped by distance, not by rounding: two ends are one vortex when they are closer than
    MERGE x the narrower of their strips (a strip's own ends are a whole width apart, and a
    finite-difference step of a mesh node is far below that, so it never splits a junction's vortex).
    Each end joins the first end within reach."""
    a2, b2 = a[:, -2:], b[:, -2:]
    ends = np.concatenate([a2, b2])
    d = b2 - a2
    width = np.sqrt(np.sum(d * d, axis=1))
    real, reach = np.real(ends), MERGE * np.real(np.concatenate([width, width]))
    close = np.sum((real[:, None, :] - real[None, :, :]) ** 2, axis=-1) <= np.minimum.outer(reach, reach) ** 2
    first = np.argmax(close, axis=1)
    _, node, count = np.unique(first, return_inverse=True, return_counts=True)
    return Wake(ends, node.ravel(), count, width)


def _node_core2(wake: Wake):
    """delta^2 of every end (its node's), and d(delta_node^2)/d(width of each end's strip)."""
    widths = np.concatenate([wake.width, wake.width])
    n = len(wake.count)
    mean = np.bincount(wake.node, np.real(widths), n) / wake.count
    if np.iscomplexobj(widths):
        mean = mean + 1j * np.bincount(wake.node, widths.imag, n) / wake.count
    factor = SHEET_CORE * np.where(wake.count >= 2, 1.0, 0.5)
    delta = factor * mean
    return (delta**2)[wake.node], (2 * delta * factor / wake.count)[wake.node]


def _log_kernel(wake: Wake):
    """ln(r_kl^2 + (delta_k^2 + delta_l^2) / 2) over all ends, with the differences and denominators."""
    core2 = _node_core2(wake)[0]
    diff = wake.ends[:, None, :] - wake.ends[None, :, :]
    denominator = np.sum(diff * diff, axis=-1) + 0.5 * (core2[:, None] + core2[None, :])
    return np.log(denominator), diff, denominator


def drag_matrix(wake: Wake) -> np.ndarray:
    """M (S, S), symmetric: induced drag D = G^T M G (rho = 1, V = 1); complex-step safe."""
    return _fold(_log_kernel(wake)[0], wake.n_strips)


def _fold(L: np.ndarray, S: int) -> np.ndarray:
    """-1/(8 pi) P^T L P, P = [-I; I]: the end-pair kernel as a form in the strips' circulations."""
    return -(L[S:, S:] - L[S:, :S] - L[:S, S:] + L[:S, :S]) / (8 * np.pi)


def lift_vector(wake: Wake) -> np.ndarray:
    """The Trefftz lift of unit strip circulations (S,): L = lift_vector . G."""
    return wake.ends[wake.n_strips:, 0] - wake.ends[:wake.n_strips, 0]


def drag_gradients(wake: Wake, G: np.ndarray):
    """D and its gradients with respect to G (S,) and to each strip's legs a and b ((S, 2) each: y, z)."""
    L, diff, den = _log_kernel(wake)
    S = wake.n_strips
    kappa = np.concatenate([-G, G])
    D = -kappa @ L @ kappa / (8 * np.pi)
    M = _fold(L, S)
    weight = kappa[:, None] * kappa[None, :] / den  # (2S, 2S)
    # positions: each pair appears twice in the double sum
    dD_dend = -(1 / (2 * np.pi)) * np.einsum("kl,klc->kc", weight, diff)
    # cores: d D / d core2_k = -1/(8 pi) sum_l kappa_k kappa_l / den_kl; an end's core is its node's
    dD_dcore2 = -(1 / (8 * np.pi)) * weight.sum(axis=1)
    node_sensitivity = np.bincount(wake.node, dD_dcore2, len(wake.count))[wake.node]
    dD_dwidth_end = node_sensitivity * _node_core2(wake)[1]
    dD_dwidth = dD_dwidth_end[:S] + dD_dwidth_end[S:]
    unit = (wake.ends[S:] - wake.ends[:S]) / wake.width[:, None]
    dD_da = dD_dend[:S] - dD_dwidth[:, None] * unit
    dD_db = dD_dend[S:] + dD_dwidth[:, None] * unit
    return D, 2 * M @ G, dD_da, dD_db


@dataclass(frozen=True)
class OptimalLoad:
    CL: float               # Trefftz lift coefficient the optimum was solved for
    CDi: float              # least induced drag coefficient at that lift
    strip_circulation: np.ndarray  # (strips,) optimal G, m^2/s per m/s of free stream (0 off the free surfaces)
    surface_CL: dict        # each surface's share of CL at the optimum


def minimum_induced_drag(system, CL: float, surfaces: list[str] | None = None,
                         fixed_circulation: np.ndarray | None = None) -> OptimalLoad:
    """The least induced drag at Trefftz lift coefficient CL over every load distribution on the wakes of
    `surfaces` (default: every surface of the lattice; system: a solver.VLMSystem, whose wake it is),
    the other strips carrying fixed_circulation (strips,) (default none): minimise G^T M G subject to
    c . G = L (Munk's problem as a linear system, as Blackwell's and Kroo's optimal-load methods pose
    it). With the others' loads given, it is the best the free surfaces can do beside them: the
    outside check of a design that can shape only those. A closed loop of circulation is free in D
    and in L, so M can be singular on the free strips; the least-norm solution is taken, which leaves
    the minimum unchanged."""
    lat, wake = system.lattice, system.wake
    names = np.asarray(lat.surfaces)[lat.strip_surface]
    free = np.ones(wake.n_strips, bool) if surfaces is None else np.isin(names, surfaces)
    if not free.any():
        raise ValueError(f"no lifting surface among {surfaces} ({', '.join(lat.surfaces)})")
    M, c = drag_matrix(wake), lift_vector(wake)
    G = np.zeros(wake.n_strips)
    if fixed_circulation is not None:
        G[~free] = np.asarray(fixed_circulation, float)[~free]
    S = system.reference.area
    lift = 0.5 * CL * S - c[~free] @ G[~free]
    # stationarity 2 M_ff G_f + 2 M_fo G_o = lambda c_f, and c_f . G_f = lift
    kkt = np.block([[2 * M[np.ix_(free, free)], c[free][:, None]], [c[free][None, :], np.zeros((1, 1))]])
    rhs = np.concatenate([-2 * M[np.ix_(free, ~free)] @ G[~free], [lift]])
    G[free] = np.linalg.lstsq(kkt, rhs, rcond=1e-13)[0][:-1]
    shares = {name: float(2 * c[lat.strip_surface == k] @ G[lat.strip_surface == k] / S)
              for k, name in enumerate(lat.surfaces)}
    return OptimalLoad(CL=CL, CDi=float(2 * G @ M @ G / S), strip_circulation=G, surface_CL=shares)


def strip_circulation(system, gamma: np.ndarray) -> np.ndarray:
    """Each strip's circulation (the sum over its chordwise panels) of a panel circulation gamma."""
    lat = system.lattice
    return np.bincount(lat.strip, gamma, len(lat.strip_rep))


@dataclass(frozen=True)
class TrefftzDistribution:
    """The wake of one solution in the Trefftz plane, per strip (S,): circulation G (m^2/s per m/s of
    free stream); the induced angle alpha_i = (M G)_s / width_s (rad): half the strip-mean normal wash
    through the strip's wake segment far downstream over the free stream, taken from the same
    stream-function form as the drag, i.e. the induced angle at the lifting line (the far wake's wash
    is twice it). Positive against the strip's normal (downwash on a strip numbered left to right), so
    that D = sum_s G_s alpha_i,s width_s = G^T M G exactly, and the least-drag load of a planar wake
    has one alpha_i everywhere (Munk), CL / (pi AR) for the elliptic load."""

    circulation: np.ndarray
    induced_angle: np.ndarray
    width: np.ndarray
    drag: float  # D = G^T M G (rho = 1, V = 1)


def trefftz_distribution(system, gamma: np.ndarray) -> TrefftzDistribution:
    """The Trefftz-plane distribution of a solution's panel circulation gamma (system: VLMSystem)."""
    G = strip_circulation(system, np.real(gamma))
    MG = drag_matrix(system.wake) @ G
    return TrefftzDistribution(G, MG / system.wake.width, system.wake.width, float(G @ MG))
