"""Signs ±1 that are a fixed function of a key: the same bits in every process and on every
machine.

SHA-256 in counter mode (``key#0``, ``key#1``, ...), its bits read most significant
first, 1 -> +1 and 0 -> −1. Two users: the reproducibility test hook's sign per perturbed
value (:mod:`ringsuite.reproducibility.perturb`) and the reference weights every mode's
sign is fixed against (:mod:`ringsuite.modal.signs`), so that no solver path, BLAS or
machine decides a sign.
"""

from __future__ import annotations

import hashlib

# numpy is imported in the function, not here: `ringsuite.cli.main` must import without
# numpy, and materials imports the hook, which imports this module.


def fixed_signs(key: str, n: int):
    """n signs ±1, a fixed function of ``key`` (SHA-256 in counter mode): the same bits in
    every process and on every machine (the hook's signs and the modes' reference
    weights, :mod:`ringsuite.modal.signs`)."""
    import numpy as np

    out = bytearray()
    block = 0
    while len(out) * 8 < n:
        out += hashlib.sha256(f"{key}#{block}".encode()).digest()
        block += 1
    bits = np.unpackbits(np.frombuffer(bytes(out), dtype=np.uint8))[:n]
    return np.where(bits == 1, 1.0, -1.0)
