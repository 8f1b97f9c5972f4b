"""Uniform versus graded P2 meshes on the re-entrant ring sections.

    python tools/section_convergence.py

Prints nodes and relative J error (reference: ringsuite at rtol=1e-8, which
converges from above) for uniform and corner-graded meshes.
"""

from ringsuite.section import library_section, section_properties
from ringsuite.section.geometry import geometric_properties
from ringsuite.section.mesh import graded_mesh, quadratic_mesh
from ringsuite.section.warping import solve_warping

for name in ("internal_step", "napier"):
    s = library_section(name)
    g = geometric_properties(s)
    ref = section_properties(s, rtol=1e-8).J
    print(f"{name}: reference J = {ref:.10e} m^4")
    for grade in (False, True):
        for h in (0.1e-3, 0.05e-3, 0.025e-3):
            nodes, elems = quadratic_mesh(*graded_mesh(s, h, grade=grade))
            w = solve_warping(nodes, elems, g.centroid, g.Iyy, g.Izz, g.Iyz)
            kind = "graded " if grade else "uniform"
            print(f"  {kind} h0 = {h * 1e3:.3f} mm  nodes {len(nodes):7d}  "
                  f"rel. error {w.J / ref - 1:.2e}")
