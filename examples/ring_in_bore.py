"""A section drawing to the ring in its bore: free shape, installation, light gaps, modes.

The paper's section is given the free shape that presses uniformly on an 89 mm bore
(``rs.design_free_shape``), installed in that bore distorted by its second and fourth
orders (``rs.install``: where it lifts off, Ft, the stress), asked how much of each order it
would follow (``rs.conformability``) and how it vibrates there (``rs.in_bore_modes``,
beside the free ring's modes). The command-line equivalents are ``ringsuite free-shape``,
``ringsuite bore`` and ``ringsuite modes --in-bore`` (docs/bore.md).

    python examples/ring_in_bore.py
"""

import ringsuite as rs

section = rs.load_section("paper_table3")          # a drawing file works the same way
design = rs.design_free_shape(section, bore="89mm", closed_gap="0.3mm", pattern="uniform",
                              free_gap="12mm")
print(design.summary())

ring = rs.Ring.from_section(section, None, None, free_shape=design.free_shape)
round_bore = rs.install(ring, "89mm")
print(f"\nround bore: {round_bore!r}")

bore = rs.Bore("89mm", distortion="2:40:0,4:8:45")  # order:amplitude um:phase deg
installed = rs.install(ring, bore)
print("\nthe bore distorted by 40 um of order 2 and 8 um of order 4:")
print(installed.summary())

print()
print(rs.conformability(ring, "89mm", orders=(2, 3, 4)).summary())

free = rs.beam_modes(ring, "free-free", 6)
in_bore = rs.in_bore_modes(ring, bore, 6)           # the cast-iron liner's stiffness
print()
print(f"{'mode':>4}  {'free [Hz]':>9}  {'kind':<12}  {'in the bore [Hz]':>16}  kind")
for i, (f0, k0, f1, k1) in enumerate(zip(free.frequencies_hz, free.kinds,
                                         in_bore.frequencies_hz, in_bore.kinds, strict=True), 1):
    print(f"{i:>4}  {f0:>9.1f}  {k0:<12}  {f1:>16.1f}  {k1}")
