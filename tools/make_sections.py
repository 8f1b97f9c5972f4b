"""Write the shipped section library.

    python tools/make_sections.py

Writes every file into ``sections/``, the one copy of the shipped
sections (``library_section(name)`` loads them from there). Coordinates are
in mm in the ring frame: y radial outward (0 at the inner face, the running
face at y ≈ a), z axial (0 at the lower flank). DXF is written as plain R12
text (LINE and ARC entities, ``$INSUNITS`` = 4, mm); SVG as one ``<path>``
with the page's y axis pointing down, so the file stores (y, −z).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent / "sections"

A_RAD = 3.244  # paper's equivalent rectangle, radial width [mm]
H_AX = 1.067  # axial height [mm]


def write_json(name: str, outer, description: str, holes=()) -> None:
    data = {
        "name": name,
        "description": description,
        "units": "mm",
        "outer": [[round(y, 9), round(z, 9)] for y, z in outer],
        "holes": [[[round(y, 9), round(z, 9)] for y, z in h] for h in holes],
    }
    (HERE / f"{name}.json").write_text(json.dumps(data, indent=1) + "\n")


def write_csv(name: str, outer, description: str) -> None:
    lines = [f"# {description}", "# units: mm", "y,z"]
    lines += [f"{y:.9g},{z:.9g}" for y, z in outer]
    (HERE / f"{name}.csv").write_text("\n".join(lines) + "\n")


def _dxf_pairs(code_values) -> str:
    return "".join(f"{code}\n{value}\n" for code, value in code_values)


def write_dxf(name: str, entities) -> None:
    """``entities``: ("LINE", (y0, z0), (y1, z1)) or ("ARC", (yc, zc), r, a0_deg, a1_deg)."""
    out = _dxf_pairs([(0, "SECTION"), (2, "HEADER"), (9, "$INSUNITS"), (70, 4),
                      (0, "ENDSEC"), (0, "SECTION"), (2, "ENTITIES")])
    for ent in entities:
        if ent[0] == "LINE":
            (y0, z0), (y1, z1) = ent[1], ent[2]
            out += _dxf_pairs([(0, "LINE"), (8, "0"), (10, f"{y0:.12g}"), (20, f"{z0:.12g}"),
                               (30, 0.0), (11, f"{y1:.12g}"), (21, f"{z1:.12g}"), (31, 0.0)])
        else:
            (yc, zc), r, a0, a1 = ent[1], ent[2], ent[3], ent[4]
            out += _dxf_pairs([(0, "ARC"), (8, "0"), (10, f"{yc:.12g}"), (20, f"{zc:.12g}"),
                               (30, 0.0), (40, f"{r:.12g}"), (50, f"{a0:.12g}"),
                               (51, f"{a1:.12g}")])
    out += _dxf_pairs([(0, "ENDSEC"), (0, "EOF")])
    (HERE / f"{name}.dxf").write_text(out)


def write_svg(name: str, outer) -> None:
    pts = " ".join(f"{'M' if i == 0 else 'L'} {y:.9g} {-z:.9g}" for i, (y, z) in enumerate(outer))
    ys = [p[0] for p in outer]
    zs = [-p[1] for p in outer]
    width, height = max(ys) - min(ys) + 0.2, max(zs) - min(zs) + 0.2
    vb = f"{min(ys) - 0.1:.4g} {min(zs) - 0.1:.4g} {width:.4g} {height:.4g}"
    svg = (  # width/height in mm over the viewBox: one user unit is 1 mm (the units declared)
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.4g}mm" height="{height:.4g}mm" '
        f'viewBox="{vb}">\n'
        f'  <!-- {name}: ring section in mm, (y, -z) on the page -->\n'
        f'  <path d="{pts} Z" fill="none" stroke="black" stroke-width="0.01"/>\n'
        "</svg>\n"
    )
    (HERE / f"{name}.svg").write_text(svg)


def barrel_arc(y_face: float, z0: float, z1: float, bulge: float):
    """Circle (centre, radius, start, end angle deg) of a barrel running face."""
    half = 0.5 * (z1 - z0)
    radius = (half * half + bulge * bulge) / (2 * bulge)
    centre = (y_face + bulge - radius, 0.5 * (z0 + z1))
    theta = math.degrees(math.asin(half / radius))
    return centre, radius, -theta, theta


def barrel_points(y_face: float, z0: float, z1: float, bulge: float, n: int = 24):
    (yc, zc), r, a0, a1 = barrel_arc(y_face, z0, z1, bulge)
    out = []
    for k in range(n + 1):
        t = math.radians(a0 + (a1 - a0) * k / n)
        out.append((yc + r * math.cos(t), zc + r * math.sin(t)))
    return out


def paper_table3_outline(a: float, h: float, c: float, bulge: float):
    """Rectangle a × h, 45° chamfers of leg c at both inner corners, barrel face."""
    face = barrel_points(a, 0.0, h, bulge, n=32)
    return [(c, 0.0), *face, (c, h), (0.0, h - c), (0.0, c)]


# fitted with tools/fit_paper_table3.py (see the JSON description)
TABLE3_FIT = {"a": 3.2518, "h": 1.0717, "c": 0.05, "bulge": 0.005}


def main() -> None:
    a, h = A_RAD, H_AX
    write_json("paper_rectangle", [(0, 0), (a, 0), (a, h), (0, h)],
               "The paper's equivalent rectangle: 3.244 mm radial x 1.067 mm axial (the "
               "rectangular-ring family of ISO 6622-1 cast iron / ISO 6622-2 steel, type R "
               "straight faced; dimensions are the paper's, not the standard's tables).")

    taper = 0.05  # radial recess of the upper edge of the running face [mm] (~2.7 deg)
    write_json("taper_face", [(0, 0), (a, 0), (a - taper, h), (0, h)],
               "Taper-face compression ring: running face tapered 0.05 mm over the height "
               "(about 2.7 degrees), contact at the lower edge (the taper-faced rectangular "
               "ring, type M of ISO 6622-1 / ISO 6622-2; taper chosen, not the standard's "
               "value).")

    bevel_r, bevel_z = 0.6, 0.35
    bevel = [(0, 0), (a, 0), (a, h), (bevel_r, h), (0, h - bevel_z)]
    write_csv("internal_bevel", bevel,
              "Internal bevel (positive twist): inner upper corner chamfered "
              "0.6 mm radial x 0.35 mm axial (an inside-bevel twist feature of the "
              "rectangular rings of ISO 6622-1; sizes chosen)")

    step_r, step_z = 0.7, 0.4
    write_json("internal_step",
               [(0, 0), (a, 0), (a, h), (step_r, h), (step_r, h - step_z), (0, h - step_z)],
               "Internal step (positive twist): rectangular step 0.7 mm radial x 0.4 mm axial "
               "cut from the inner upper corner; one re-entrant 270 degree corner (an inside-step "
               "twist feature of the rectangular rings of ISO 6622-1; sizes chosen).")

    # Keystone rings (ISO 6624-1 cast iron / ISO 6624-3 steel: 6 deg and 15 deg keystone
    # rings): a wedge that is TALLEST at the running face (the outer diameter) and narrows
    # toward the inner face, both flanks inclined by half the included angle.
    h_face = 1.5  # axial height at the running face [mm]
    drop = a * math.tan(math.radians(3.0))  # each flank over the radial width, 6 deg incl.
    zb, zt = 0.0, h_face
    bulge = 0.02
    (yc, zc), r, a0, a1 = barrel_arc(a, zb, zt, bulge)
    write_dxf("keystone", [
        ("LINE", (0.0, drop), (a, zb)),
        ("ARC", (yc, zc), r, a0, a1),
        ("LINE", (a, zt), (0.0, h_face - drop)),
        ("LINE", (0.0, h_face - drop), (0.0, drop)),
    ])
    write_json("keystone_points",
               [(0.0, drop), *barrel_points(a, zb, zt, bulge, n=48), (0.0, h_face - drop)],
               "Keystone ring, 6 deg included angle, barrel running face (the 6 deg keystone "
               "family of ISO 6624-1 cast iron / ISO 6624-3 steel keystone rings; ring "
               "vocabulary ISO 6621-1): 1.5 mm axial at the running face, both flanks "
               "inclined 3 deg so the section narrows to 1.16 mm at the inner face, "
               "3.244 mm radial, barrel 0.02 mm. Proportions chosen for the paper's ring "
               "width, not taken from the standard's dimension tables (not checked). The "
               "polygon counterpart of keystone.dxf.")

    drop15 = a * math.tan(math.radians(7.5))
    write_json("keystone_15",
               [(0.0, drop15), (a, 0.0), (a, h_face), (0.0, h_face - drop15)],
               "Double keystone ring, 15 deg included angle, straight running face (the "
               "15 deg keystone family of ISO 6624-1 cast iron / ISO 6624-3 steel keystone "
               "rings): 1.5 mm axial at the running face, both flanks inclined 7.5 deg so "
               "the section narrows to 0.65 mm at the inner face, 3.244 mm radial. "
               "Proportions chosen, not taken from the standard's dimension tables (not "
               "checked).")

    # Half keystone (ISO 6624-2 cast iron / ISO 6624-4 steel, 7 deg): only the upper
    # flank is tapered; the lower flank is flat.
    drop7 = a * math.tan(math.radians(7.0))
    write_json("half_keystone",
               [(0.0, 0.0), (a, 0.0), (a, h_face), (0.0, h_face - drop7)],
               "Half keystone ring, 7 deg, straight running face (the half keystone family "
               "of ISO 6624-2 cast iron / ISO 6624-4 steel rings): lower flank flat, upper "
               "flank inclined 7 deg, 1.5 mm axial at the running face narrowing to 1.10 mm "
               "at the inner face, 3.244 mm radial; asymmetric, so the installed ring "
               "twists. Proportions chosen, not taken from the standard's dimension tables "
               "(not checked).")

    # Napier hook: groove with an undercut at the lower outer corner, taper face above
    napier = [(0.0, 0.0), (2.55, 0.0), (2.55, 0.3), (2.40, 0.45), (a, 0.45),
              (a - 0.03, h), (0.0, h)]
    write_svg("napier", napier)
    write_json("napier_points", napier,
               "Napier hook ring: groove 0.69 mm radial x 0.45 mm axial at the lower outer "
               "corner with a 0.15 mm undercut (hook), slight taper above (the Napier "
               "scraper ring, type N/NM of ISO 6623 scraper rings; sizes chosen, not the "
               "standard's tables); the polygon counterpart of napier.svg.")

    # L-shaped headland ring: a radial body along the upper flank and a leg at the running
    # face reaching down to the lower flank (the re-entrant corner faces inward-down)
    body_h, leg_w, total_h = 1.0, 0.5, 1.8
    write_json("l_headland",
               [(0.0, total_h - body_h), (a - leg_w, total_h - body_h), (a - leg_w, 0.0),
                (a, 0.0), (a, total_h), (0.0, total_h)],
               "L-shaped headland (Dykes-type) top ring, the L-section compression-ring "
               "type of manufacturers' ring-type overviews (a head-land ring of small two-stroke "
               "engines; no ISO 6622/6623/6624 family): a 3.244 mm radial x 1.0 mm "
               "axial body along the upper flank and a 0.5 mm radial leg at the running "
               "face reaching down to the lower flank, 1.8 mm overall height, sharp corners "
               "(one 270 degree re-entrant corner). Proportions chosen for the paper's ring "
               "width, not from a standard; principal axes about 8 degrees from (y, z).")

    fit = TABLE3_FIT
    write_json("paper_table3",
               paper_table3_outline(fit["a"], fit["h"], fit["c"], fit["bulge"]),
               "Plausible compression-ring section fitted to the paper's Table 3 "
               "(A 3.461e-6 m2, Jyy 3.356e-13 m4, Jzz 3.097e-12 m4, Jp 1.051e-12 m4): "
               f"rectangle {fit['a']} mm radial x {fit['h']} mm axial, 45 deg chamfers "
               f"{fit['c']} mm at both inner corners, barrel running face bulging "
               f"{fit['bulge']} mm (edge breaks and barrel fixed, a and h fitted by "
               "minimising the largest residual, tools/fit_paper_table3.py). Residuals: "
               "A +0.72 %, Iyy -0.75 %, Izz -0.75 %, J +0.74 %. No rectangle-like section "
               "can do much better: Table 3 has Iyy*Izz/A^4 = 1.043/144, every rectangle "
               "1/144, and chamfers or barrels lower it.")


if __name__ == "__main__":
    main()
