import ringsuite as rs

ring = rs.Ring.from_section(rs.load_section("paper_table3"), "44.5mm", "11.8mm", radius_is="outer")
modes = rs.beam_modes(ring, "clamped-free", cutoff_hz=2000)  # every mode below 2 kHz
sweep = rs.sweep(modes)                  # the paper's eq. 5 sweep, RKN12, wavelet + H1
print(sweep.table())                     # response frequencies, tagged mode / end_of_sweep
