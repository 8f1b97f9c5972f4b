"""Reproducibility room: the same numbers on every machine, and the hook that tests it.

* :mod:`~ringsuite.reproducibility.signs` -- :func:`fixed_signs`, signs ±1 that are a
  fixed function of a key (SHA-256): the modes' reference weights
  (:mod:`ringsuite.modal.signs`) and the hook's signs;
* :mod:`~ringsuite.reproducibility.perturb` -- the test hook ``RINGSUITE_PERTURB=ε``:
  every case float, section coordinate and material constant times 1 + ε·s, standing in
  for another machine's last bits (no option sets it).

Rank below every other room but ``errors``: the section, the materials, the modes and
the study runner call it. Why and what it showed: docs/reproducibility.md.
"""

from ringsuite._exports import lazy_exports

#: Public names, re-exported flat (``from ringsuite.reproducibility import ...``), loaded on
#: first use.
EXPORTS = {
    "fixed_signs": "signs",
    "ENV": "perturb",
    "amplitude": "perturb",
    "perturb_array": "perturb",
    "perturb_value": "perturb",
    "perturb_params": "perturb",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, EXPORTS)
