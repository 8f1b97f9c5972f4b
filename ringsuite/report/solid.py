"""Renderer of the ``solid_modes`` kind: one row per case, frequencies with their plane."""

from __future__ import annotations

from ringsuite.report.store_table import narrow_tables
from ringsuite.report.writer import Rendered, register_renderer


def render_solid(store) -> Rendered:
    """One row per case: section, bc, centroid radius, DOF and the frequencies with kinds
    (split into tables of at most 12 columns when there are many modes)."""
    cases = store.cases_of_kind("solid_modes")
    n_show = max((c.result.arrays["frequencies"].value.size for c in cases), default=0)
    rows = []
    for c in cases:
        f = c.result.arrays["frequencies"].value
        kinds = c.result.attrs["kinds"].value
        sec = c.inputs.get("section") or (f"rect {1e3 * c.inputs['rect_width']:.4g} x "
                                          f"{1e3 * c.inputs['rect_height']:.4g} mm")
        rows.append([c.case_id, sec, c.inputs["bc"],
                     f"{1e3 * c.result.attrs['R_centroid'].value:.4f}",
                     str(c.result.attrs["n_dof"].value)]
                    + [f"{f[i]:.2f} {'IP' if kinds[i] == 'in-plane' else 'OP'}"
                       if i < f.size else "—" for i in range(n_show)])
    head = ["Case", "Section", "Ends", "R centroid (mm)", "DOF"]
    tables = narrow_tables(head + [f"f{i + 1} (Hz)" for i in range(n_show)], rows, keep=3)
    md = ("3D solid ring (quadratic elements, G = E/2(1+ν)); IP in-plane, OP out-of-plane.\n\n"
          + "\n\n".join(tables))
    return Rendered(md)


register_renderer("solid_modes", render_solid)
