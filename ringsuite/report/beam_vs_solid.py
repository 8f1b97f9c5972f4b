"""Renderer of the ``beam_vs_solid`` kind: the beam beside the converged solid, per mode."""

from __future__ import annotations

import numpy as np

from ringsuite.report.writer import Rendered, markdown_table, register_renderer


def render_beam_vs_solid(store) -> Rendered:
    """One row per (section, bc, mode): beam and solid Hz, solid error estimate, beam − solid.

    A summary table above gives the worst |beam − solid| and the largest solid error
    estimate of each (section, bc).
    """
    cases = store.cases_of_kind("beam_vs_solid")
    summary, rows, notes = [], [], []
    for c in cases:
        t = c.result.tables["pairs"]
        col = {name: t[name] for name in t.columns}
        d = np.asarray(col["difference"], float)
        # an in-bore case (``in_bore``): one mesh, no solid error estimate
        rel = np.asarray(col.get("solid_relative_error", np.full(d.size, np.nan)), float)
        sec, bc = c.inputs["section"], c.inputs["bc"]
        if c.inputs.get("in_bore") is not None:
            bc = _in_bore_label(c.inputs)
            notes += [f"* {sec}, {bc}: not like for like: {line}"
                      for line in _not_like_for_like(c.result.attrs)]
        ds = np.asarray(col.get("difference_classical", np.full(d.size, np.nan)), float)
        i = int(np.argmax(np.abs(d)))
        j = int(np.nanargmax(np.abs(ds))) if np.isfinite(ds).any() else i
        summary.append([sec, bc, f"{100 * d[i]:+.2f} % ({i + 1}, {col['plane'][i]})",
                        _pct(ds[j], "+.2f", f" ({j + 1}, {col['plane'][j]})"),
                        _pct(np.max(rel), ".3f"), str(c.result.attrs["n_dof"].value),
                        str(c.result.attrs["stop_reason"].value)])
        for k in range(d.size):
            rows.append([sec, bc, str(int(col["mode"][k])), str(col["plane"][k]),
                         f"{col['beam'][k]:.3f}", f"{col['solid'][k]:.3f}",
                         _pct(rel[k], ".3f"), f"{100 * d[k]:+.3f} %",
                         _pct(ds[k], "+.3f"), f"{col['mac'][k]:.4f}"])
    intro = ("Curved beam against the 3D solid refined up the preset ladder "
             "(`ringsuite compare --tol`), first modes paired by MAC; both with "
             "G = E/2(1+ν), not the paper's G. Two beams: the default (shear-deformable, "
             "Timoshenko-type with the section's shear areas; `ringsuite modes`) and the "
             "classical one (`--no-shear`: Euler-Bernoulli bending). Solid ± is the solid's "
             "own error estimate (rung differences / geometric extrapolation, "
             "`ringsuite.solid.refine`)."
             "\n\n")
    md = (intro
          + markdown_table(["Section", "Ends", "worst beam − solid (mode, plane)",
                            "classical (mode, plane)", "largest solid ±", "solid DOF",
                            "solid ladder stop"], summary)
          + "\n\n"
          + markdown_table(["Section", "Ends", "Mode", "Plane", "beam (Hz)", "solid (Hz)",
                            "solid ±", "beam − solid", "classical", "MAC"], rows))
    if notes:
        md += ("\n\nWhere the two in-bore models differ beyond the beam's own error "
               "(`compare --in-bore` prints the same lines):\n\n" + "\n".join(notes))
    return Rendered(md)


def _not_like_for_like(attrs) -> list[str]:
    """The case's stored sentences of what is not like for like (none in a store written
    before the kind stored them: then nothing is claimed either way)."""
    a = attrs.get("not_like_for_like")
    return [line for line in str(a.value).split("\n") if line] if a is not None else []


def _pct(x: float, fmt: str, tail: str = "") -> str:
    """``x`` [1] as a percentage, or – where the case has none (an in-bore case: one
    mesh, no classical beam; '+nan %' before)."""
    return f"{100 * x:{fmt}} %{tail}" if np.isfinite(x) else "–"


def _in_bore_label(inputs) -> str:
    """'in a 89 mm bore' and the bore settings the case gives, so that two in-bore cases
    of one section are told apart (the same label for a cold and a 5 bar case before)."""
    parts = [f"in a {1e3 * float(inputs['in_bore']):.4g} mm bore"]
    if inputs.get("gas_pressure"):
        parts.append(f"gas {float(inputs['gas_pressure']) / 1e5:g} bar")
    if inputs.get("distortion"):
        parts.append(f"distortion {inputs['distortion']}")
    for key, name in (("contact_stiffness", "liner"), ("groove_stiffness", "groove")):
        if inputs.get(key):
            parts.append(f"{name} {float(inputs[key]):.3g} N/m^2")
    contact = inputs.get("solid_contact")
    if contact and contact != "face":
        parts.append("solid on the contact line" if contact == "line"
                     else f"solid contact {contact}")
    if inputs.get("liner_load"):
        parts.append(f"beam's liner load {inputs['liner_load']}")
    if inputs.get("prestress") is False:
        parts.append("no pre-stress")
    return ", ".join(parts)


register_renderer("beam_vs_solid", render_beam_vs_solid)
