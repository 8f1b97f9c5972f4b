"""A section drawing to the ring's natural frequencies: properties, beam modes, figures.

    python examples/section_to_frequencies.py [--out FOLDER]
"""

import argparse

import ringsuite as rs
from ringsuite.report.plot_modes import plot_mode_shapes
from ringsuite.section.plot import plot_section

p = argparse.ArgumentParser(description=__doc__)
p.add_argument("--out", default=".", help="folder for the figures")
args = p.parse_args()

# a drawing in mm (CSV of y radial, z axial); a shipped one here, your own file works alike
drawing = "sections/internal_bevel.csv"
section = rs.load_section(drawing if __import__("os").path.exists(drawing) else "internal_bevel",
                          units="mm")
props = rs.section_properties(section)
print(props.summary())

# the ring: outer (running-face) radius 44.5 mm, free gap 12 mm, the paper's steel
ring = rs.Ring.from_section(section, "44.5mm", "12mm", radius_is="outer", material="paper_steel")
for bc in ("free-free", "clamped-free"):
    modes = rs.beam_modes(ring, bc)               # 8 elastic modes, curved beam
    print(modes.summary())
    plot_mode_shapes(modes, f"{args.out}/bevel-{bc}-modes.png", ring.radius, ring.gap)
plot_section(section, props, f"{args.out}/bevel-section.png")
