"""The beam model beside the 3D solid: same ring, same call, modes paired by MAC.

    python examples/beam_beside_solid.py [--mesh coarse|medium|fine] [--out FOLDER]
"""

import argparse

import ringsuite as rs

p = argparse.ArgumentParser(description=__doc__)
p.add_argument("--mesh", default="coarse", help="solid mesh preset (default coarse: seconds)")
p.add_argument("--out", default=".", help="unused (no figures)")
args = p.parse_args()

ring = rs.Ring.from_section(rs.load_section("paper_rectangle"), "44.5mm", "10mm",
                            radius_is="outer")
beam = rs.beam_modes(ring, "free-free", 6)                  # the same shape of call ...
solid = rs.solid_modes(ring, "free-free", 6, mesh=args.mesh)  # ... and of result
print(beam)
print(solid)
for i, (fb, fs, kb, ks) in enumerate(zip(beam.frequencies_hz, solid.frequencies_hz,
                                         beam.kinds, solid.kinds, strict=True), 1):
    print(f"mode {i}: beam {fb:8.2f} Hz ({kb}), solid {fs:8.2f} Hz ({ks}), "
          f"{100 * (fb / fs - 1):+.2f} %")

# paired by the modal assurance criterion on the centroid line (not by order)
pairs = rs.compare_beam_solid(ring.shape, ring.radius, ring.gap, "free-free", n_beam=6,
                              mesh=args.mesh)
print(pairs.to_markdown())
