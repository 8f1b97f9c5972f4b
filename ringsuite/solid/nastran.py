"""NASTRAN export of the swept ring: a SOL 103 (normal modes) input deck.

:func:`write_nastran_deck` writes the ring of a :class:`~ringsuite.solid.mesh.SolidMesh`
exactly as :func:`ringsuite.solid.calculix.write_ccx_deck` writes it for CalculiX (the
same :func:`~ringsuite.solid.calculix.deck_data`: serendipity elements on the same nodes
and numbers, the same clamped nodes, the same number of modes asked for), in NASTRAN's
bulk data:

* executive and case control: ``SOL 103``, ``CEND``, ``METHOD = 1`` (the EIGRL),
  ``SPC = 1`` when clamped, ``DISPLACEMENT = ALL``;
* ``GRID*`` (large field, 16 characters a number: 12–13 significant digits for the
  coordinates of a ring of radius below 1 m), with ``PS = 456``: a solid's nodes carry
  translations only;
* ``CHEXA`` with 20 nodes (the hex27's corners and mid-edges, as ``C3D20``) or ``CPENTA``
  with 15 (the wedge18's, as ``C3D15``). NASTRAN orders the mid-edge nodes of both as the
  bottom face's edges, then the edges joining the faces, then the top face's edges
  (``CHEXA``: G13–G16 on the edges G1–G5 … G4–G8; ``CPENTA``: G10–G12 on G1–G4 … G3–G6);
  CalculiX puts the top face's edges before the joining ones. :data:`NASTRAN_ORDER` is that
  permutation of the CalculiX order (docs/solid_fea.md, "NASTRAN");
* ``PSOLID`` (integration left to the engine's default), ``MAT1*`` with E [Pa], ν and
  ρ [kg/m³] (G left blank: NASTRAN then takes G = E/2(1+ν), the solid's),
  ``PARAM,COUPMASS,1`` (the consistent mass ringsuite and CalculiX use);
* ``SPC1`` fixing DOFs 123 of the clamped nodes (clamped-free only; nothing free-free);
* ``EIGRL`` asking for the elastic modes plus the six rigid-body modes of a free ring.

SI throughout (m, kg, s, N, Pa), so the frequencies come out in Hz.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ringsuite.materials import Material
from ringsuite.resources.files import written_whole
from ringsuite.solid.calculix import deck_data, deck_mode_count
from ringsuite.solid.mesh import SolidMesh

#: NASTRAN's node order as indices into the CalculiX order of
#: :func:`ringsuite.solid.calculix.ccx_connectivity` (corners, bottom-face edges, top-face
#: edges, joining edges), by CalculiX element type.
NASTRAN_ORDER = {
    "C3D20": ("CHEXA", np.r_[0:12, 16:20, 12:16]),
    "C3D15": ("CPENTA", np.r_[0:9, 12:15, 9:12]),
}

#: Ids of the deck's cards: the PSOLID, the MAT1, the SPC1 set and the EIGRL.
PID, MID, SPC_ID, EIGRL_ID = 1, 1, 1, 1


def real16(value: float) -> str:
    """``value`` in at most 16 characters, the most precise of fixed and exponent notation.

    Fixed notation keeps 13 decimals below 1 (an absolute error below 5e-14); exponent
    notation (10 significant digits) wins for the tiny and the large. Both forms carry a
    decimal point, as a NASTRAN real must.
    """
    v = float(value)
    candidates = [f"{v:.9E}" if abs(v) < 1e100 else f"{v:.8E}"]
    whole = len(f"{abs(v):.0f}")
    decimals = 16 - whole - 1 - (v < 0)
    if decimals >= 1:
        fixed = f"{v:.{decimals}f}"
        if len(fixed) > 16:  # rounded up into one more digit
            fixed = f"{v:.{decimals - 1}f}"
        candidates.append(fixed)
    fits = [c for c in candidates if len(c) <= 16]
    return min(fits, key=lambda c: abs(float(c) - v))


def _card(name: str, fields: list[str], large: bool = False) -> list[str]:
    """One bulk-data card in fixed fields: small (8 characters, 8 fields a line, ``+``
    continuations) or large (16 characters, 4 a line, ``*`` continuations)."""
    width, per = (16, 4) if large else (8, 8)
    lines = []
    for i in range(0, max(len(fields), 1), per):
        lead = (name + ("*" if large else "")) if i == 0 else ("*" if large else "+")
        lines.append((f"{lead:<8}" + "".join(f"{f:>{width}}" for f in fields[i:i + per]))
                     .rstrip())
    return lines


def _grids(number: np.ndarray, xyz: np.ndarray) -> list[str]:
    """``GRID*`` cards: id, coordinates in the basic system, PS = 456."""
    out = []
    for n, (x, y, z) in zip(number, xyz, strict=True):
        out.append(f"GRID*   {n:>16d}{'':16}{real16(x):>16}{real16(y):>16}")
        out.append(f"*       {real16(z):>16}{'':16}{'456':>16}")
    return out


def _elements(name: str, rows: np.ndarray) -> list[str]:
    """Solid element cards (EID, PID, nodes) in small fields."""
    per_line = [6] + [8] * ((rows.shape[1] - 6 + 7) // 8)
    fmt, at = [], 0
    for k, n in enumerate(per_line):
        lead = f"{name:<8}" + f"%8d{PID:>8d}" if k == 0 else "+       "
        fmt.append(lead + "%8d" * min(n, rows.shape[1] - at))
        at += n
    template = "\n".join(fmt)
    eids = np.arange(1, len(rows) + 1)
    return [template % (e, *r) for e, r in zip(eids, rows.tolist(), strict=True)]


def write_nastran_deck(
    path: str | Path,
    mesh: SolidMesh,
    material: Material | None = None,
    bc: str = "free-free",
    n_modes: int = 6,
    clamp_arc: float | None = None,
) -> Path:
    """Write the ring as a NASTRAN SOL 103 input deck (``.bdf``).

    Parameters
    ----------
    path : path
        Output file (``.bdf``, ``.dat`` or ``.nas``).
    mesh : SolidMesh
        Swept mesh with quadratic arc elements and Q2 or P2 section cells
        (:func:`ringsuite.solid.calculix.ccx_mesh` makes one).
    material : Material, optional
        E [Pa], ν, ρ [kg/m³]; default the paper's Table 3.
    bc : {"free-free", "clamped-free", "closed"}
        As :func:`~ringsuite.solid.calculix.write_ccx_deck`.
    n_modes : int
        Elastic modes wanted (six rigid-body modes are added free-free and closed).
    clamp_arc : float, optional
        Clamped arc length from θ = 0 [m].

    Returns
    -------
    Path
    """
    material = material or Material()
    kind, conn, used, number, fixed = deck_data(mesh, bc, clamp_arc)
    name, order = NASTRAN_ORDER[kind]
    out = [f"$ ringsuite: swept ring, {len(conn)} {name}{conn.shape[1]}, {len(used)} GRID",
           "$ units: SI (m, kg, s, N, Pa): E in Pa, RHO in kg/m^3, frequencies in Hz",
           "SOL 103", "CEND",
           # case control lines end at column 72
           f"TITLE = ringsuite R {mesh.radius:.6g} m gap {mesh.gap:.6g} m {bc}",
           "ECHO = NONE", f"METHOD = {EIGRL_ID}"]
    if bc == "clamped-free":
        out.append(f"SPC = {SPC_ID}")
    out += ["DISPLACEMENT = ALL", "BEGIN BULK",
            "$ consistent (coupled) mass, as ringsuite and CalculiX",
            "PARAM   COUPMASS       1"]
    out += _card("EIGRL", [str(EIGRL_ID), "", "", str(deck_mode_count(bc, n_modes))])
    out.append("$ isotropic: G blank, NASTRAN takes G = E/2(1+nu)")
    out += _card("MAT1", [str(MID), real16(material.E), "", real16(material.nu),
                          real16(material.rho)], large=True)
    out += _card("PSOLID", [str(PID), str(MID), "0"])
    out += _grids(number[used], mesh.nodes[used])
    out += _elements(name, number[conn[:, order]])
    if bc == "clamped-free":
        out.append("$ clamped-free: the three displacements of the clamped nodes")
        out += _card("SPC1", [str(SPC_ID), "123", *(str(int(n)) for n in number[fixed])])
    out += ["ENDDATA", ""]
    path = Path(path)
    with written_whole(path) as tmp:
        tmp.write_text("\n".join(out))
    return path
