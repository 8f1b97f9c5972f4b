"""The installed ring's modes: the liner's radial stiffness over the contact arcs.

Linearised about an installed state, the ring vibrates on the liner where it touches: a
Winkler foundation k [N/m²] on the contact line's radial motion u_c over the arcs where
q > 0, K_f = k ∫_contact N_cᵀ N_c dℓ (the mortar quadrature; dℓ the bore's length). The
rotation about the bore axis, the axial translation and the two tilts (each with the
translation that keeps the contact line still) stay rigid: four rigid-body modes.

Not yet here: the hoop force's geometric stiffness (the installed ring is pre-stressed),
an axial support in the groove, a rigid liner (a constraint, not a foundation).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sp

from ringsuite.beam.modes import solve_modes
from ringsuite.bore.mortar import contact_operator
from ringsuite.errors import RingsuiteError
from ringsuite.modal.result import ModalResult

#: Rigid-body modes of a ring on a radial foundation (rotation, axial, two tilts).
IN_BORE_RIGID_MODES = 4


def contact_foundation(inst, installed, stiffness: float) -> sp.csr_matrix:
    """K_f over the reference beam's DOFs [N/m per DOF] (``installed``: an InstalledRing of
    ``inst``; the contact arcs are where its line load is positive)."""
    m = inst.mult
    s = m.quad_s
    q = np.interp(inst.ref.angle(s), installed.angle, installed.line_load)
    touching = (q > 0.0).astype(float)
    N = contact_operator(inst.ref, s)
    Kf = N.T @ sp.diags(stiffness * m.quad_w * touching) @ N
    return ((Kf + Kf.T) * 0.5).tocsr()


def in_bore_modes(inst, installed, n_modes: int = 10,
                  stiffness: float | None = None) -> ModalResult:
    """The lowest ``n_modes`` elastic modes of the ring installed as ``installed``, on the
    liner's radial stiffness (``stiffness`` [N/m²], default the bore's contact stiffness).

    Raises
    ------
    RingsuiteError
        Without a finite liner stiffness (a rigid liner is a constraint, not done yet).
    """
    k = stiffness if stiffness is not None else installed.bore.contact_stiffness
    if k is None or not (np.isfinite(k) and k > 0.0):
        raise RingsuiteError("in-bore modes need the liner's contact stiffness (N/m^2, > 0)")
    model = inst.ref.model
    Kf = contact_foundation(inst, installed, float(k))
    on_liner = dataclasses.replace(model, K=(model.K + Kf).tocsr(), K_foundation=Kf)
    return solve_modes(on_liner, n_modes, rigid_modes=IN_BORE_RIGID_MODES)
