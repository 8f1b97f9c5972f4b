"""Figures of an installed ring: polar plots of the line load (N/mm) and of the light gap
(µm, the unit a light gap is measured in). They return matplotlib Figures; the CLI saves
them (``cli/plots.py``)."""

from __future__ import annotations

import math

import numpy as np

from ringsuite.display import display_unit

#: Twists below this [arcmin] are drawn as none (the section not turned, the twist axis
#: at least ± it): a mirror-symmetric section's twist is round-off (9.6e-10 arcmin for
#: paper_table3 in its bore), and turning it by 10° (× 6e11) drew noise as a tilt. The
#: asymmetric sections' twists are tens of arcmin (docs/bore.md).
TWIST_FLOOR_ARCMIN = 1e-3


def _polar(theta: np.ndarray, values: np.ndarray, label: str, title: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="polar")
    ax.plot(theta, values, lw=1.5)
    ax.fill_between(theta, 0.0, values, alpha=0.2)
    ax.set_theta_zero_location("E")
    ax.set_title(f"{title}\n{label} (angle from the gap's centre)", fontsize=10)
    return fig


def line_load_figure(result, title: str = ""):
    """q(θ) around the ring (N/mm), the tip forces in the title."""
    f = result.tip_forces
    unit, factor = display_unit("N/m")
    return _polar(result.angle, factor * np.asarray(result.line_load), f"line load q [{unit}]",
                  f"{title} tip forces {f[0]:.3g}, {f[1]:.3g} N".strip())


def gap_figure(result, title: str = ""):
    """The light gap [µm] (clearance where positive) around the ring."""
    g = np.maximum(result.gap, 0.0) * 1e6
    lit = ", ".join(f"{math.degrees(a):.1f}..{math.degrees(b):.1f}°"
                    for a, b, _ in result.light_gaps) or "none"
    return _polar(result.angle, g, "light gap [µm]",
                  f"{title} light: {lit}, largest {result.largest_gap * 1e6:.3g} µm".strip())


def twist_figure(result, outline=None, title: str = ""):
    """The static twist φ(θ) [arcmin] around the ring (to second order, with the linear one
    dashed beside it; docs/bore.md, "The second-order twist") and, with ``outline`` (the section's
    polygon [m], radial y outward and axial z, any origin), the section where |φ| is
    largest, drawn free (grey) and turned by φ times a stated factor (blue). A twist below
    :data:`TWIST_FLOOR_ARCMIN` everywhere is said to be none and drawn so.

    φ is right-handed about the tangent e_θ: (e_r, e_θ, e_z) is right-handed, so a
    positive φ turns e_z toward e_r — the section's axial top moves outward.
    """
    from matplotlib.figure import Figure

    from ringsuite.display import legend_if_several

    deg = np.degrees(result.angle)
    arcmin = np.degrees(np.asarray(result.twist)) * 60.0
    fig = Figure(figsize=(9.5, 4.2) if outline is not None else (6.5, 4.2))
    ax = fig.add_subplot(1, 2 if outline is not None else 1, 1)
    ax.plot(deg, arcmin, lw=1.5, label=f"twist φ ({result.twist_order})")
    if result.twist_order != "linear":
        ax.plot(deg, np.degrees(np.asarray(result.linear_twist)) * 60.0, lw=1.0, ls="--",
                color="0.4", label="linear (without the pre-stress)")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("angle from the gap's centre θ [deg]")
    ax.set_ylabel("twist φ [arcmin] (right-handed about the tangent)")
    top = max((float(np.abs(ln.get_ydata()).max(initial=0.0)) for ln in ax.lines[:2]),
              default=0.0)
    if top < TWIST_FLOOR_ARCMIN:
        ax.set_ylim(-2 * TWIST_FLOOR_ARCMIN, 2 * TWIST_FLOOR_ARCMIN)
        what = (f"no static twist: |φ| ≤ {top:.2g} arcmin, below {TWIST_FLOOR_ARCMIN:g} "
                "arcmin")
    else:
        what = f"static twist {arcmin.min():.3g} … {arcmin.max():.3g} arcmin"
    ax.set_title(f"{title} {what}".strip(), fontsize=10)
    legend_if_several(ax)
    if outline is not None:
        _twisted_section(fig.add_subplot(1, 2, 2), np.asarray(outline, dtype=float),
                         deg, np.asarray(result.twist),
                         np.asarray(getattr(result, "contact_line_m", ()), dtype=float))
    fig.tight_layout()
    return fig


def _twisted_section(ax, outline: np.ndarray, deg: np.ndarray, twist: np.ndarray,
                     line: np.ndarray) -> None:
    """The outline (mm, about its area centroid) free and turned by φ × k at the largest
    |φ|, k chosen so the drawn turn is 10° (stated in the title; not turned below
    :data:`TWIST_FLOOR_ARCMIN`), and on it the statics' contact line there (``line``: its
    offset [m] from the running face's middle per angle, ``InstalledRing.contact_line_m``;
    the middle when empty)."""
    from ringsuite.section.geometry import polygon_moments

    i = int(np.argmax(np.abs(twist)))
    phi = float(twist[i])
    below = abs(math.degrees(phi) * 60.0) < TWIST_FLOOR_ARCMIN
    k = 0.0 if below else math.radians(10.0) / abs(phi)
    area, sy, sz = polygon_moments((outline,))[:3]
    p = (outline - [sy / area, sz / area]) * 1e3
    a = phi * k
    y = p[:, 0] * math.cos(a) + p[:, 1] * math.sin(a)     # e_z turns toward e_r for a > 0
    z = -p[:, 0] * math.sin(a) + p[:, 1] * math.cos(a)
    closed = np.vstack([p, p[:1]])
    ax.plot(closed[:, 0], closed[:, 1], color="0.6", lw=1.0, label="free section")
    ax.plot(np.append(y, y[0]), np.append(z, z[0]), color="C0", lw=1.5,
            label="not turned (no twist)" if below else f"turned by φ × {k:.3g}")
    top = p[p[:, 0] >= p[:, 0].max() - 1e-6 * np.ptp(p[:, 0])]
    cy = float(top[:, 0].max())
    cz = 0.5 * (top[:, 1].min() + top[:, 1].max()) + (1e3 * line[i] if line.size else 0.0)
    where = ("middle" if not line.size or line[i] == 0.0
             else "upper edge" if line[i] > 0.0 else "lower edge")
    ax.plot([cy * math.cos(a) + cz * math.sin(a)], [-cy * math.sin(a) + cz * math.cos(a)],
            "o", color="C3", ms=5, label=f"contact line (face's {where})")
    ax.set_aspect("equal")
    ax.set_xlabel("radial y [mm] (outward)")
    ax.set_ylabel("axial z [mm]")
    ax.set_title("the section, not turned (no twist)" if below else
                 f"θ = {deg[i]:.1f}°: φ = {math.degrees(phi) * 60:.3g} arcmin (drawn × {k:.3g})",
                 fontsize=10)
    ax.legend(fontsize=8)
