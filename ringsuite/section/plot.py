"""Plot a section: outline, mesh, centroid, shear centre, principal axes."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ringsuite.display import to_display
from ringsuite.section.shape import Section


def plot_section(section: Section, props, out: str | Path, mesh_size: float | None = None) -> Path:
    """Write a PNG of ``section`` with its mesh and property markers (mm axes).

    Parameters
    ----------
    section : Section
    props : SectionProperties
        Results to mark (centroid, shear centre, principal axes).
    out : path
        Output image file.
    mesh_size : float, optional
        Element size of the drawn mesh [m]; default about 1/12 of 2A/P.
    """
    out = Path(out)
    section_figure(section, props, mesh_size).savefig(out, dpi=150)
    return out


def section_figure(section: Section, props, mesh_size: float | None = None):
    """The figure :func:`plot_section` writes (a matplotlib Figure, no pyplot state):
    outline and mesh in mm, centroid, shear centre, principal axes, J and A in mm⁴, mm²."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ringsuite.section.mesh import graded_mesh, thickness_scale

    t = thickness_scale(section)
    pts, tris = graded_mesh(section, mesh_size or t / 6.0)
    mm = 1e3
    fig = Figure(figsize=(8, 4.5), layout="tight")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.triplot(pts[:, 0] * mm, pts[:, 1] * mm, tris, lw=0.3, color="0.6")
    for loop in section.loops:
        closed = np.vstack([loop, loop[:1]]) * mm
        ax.plot(closed[:, 0], closed[:, 1], "k-", lw=1.2)
    yc, zc = props.centroid
    ys, zs = props.shear_centre
    ax.plot(yc * mm, zc * mm, "o", color="tab:blue", label="centroid")
    ax.plot(ys * mm, zs * mm, "x", color="tab:red", ms=9, mew=2, label="shear centre")
    span = float(np.ptp(section.outer, axis=0).max()) * 0.35 * mm
    for ang, style, lab in ((props.principal_angle, "-", "axis 1 (I11)"),
                            (props.principal_angle + math.pi / 2, "--", "axis 2 (I22)")):
        dy, dz = math.cos(ang) * span, math.sin(ang) * span
        ax.plot([yc * mm - dy, yc * mm + dy], [zc * mm - dz, zc * mm + dz], style,
                color="tab:green", lw=1, label=lab)
    ax.set_aspect("equal")
    ax.set_xlabel("y, radial [mm]")
    ax.set_ylabel("z, axial [mm]")
    J, J_unit = to_display(props.J, "m^4")
    A, A_unit = to_display(props.area, "m^2")
    ax.set_title(f"{section.name or 'section'}: J = {J:.5g} {J_unit}, A = {A:.5g} {A_unit}")
    ax.legend(loc="best", fontsize=8)
    return fig
