"""The reproducibility test hook: every floating input scaled by (1 + ε·s).

A machine with other CPU features (vector widths, fused multiply-add, another BLAS) gives
the same computation last-bit different numbers. The tracked report must not notice, so
the tests stand a relative perturbation of every floating input in for "another machine"
(docs/reproducibility.md): with the environment variable ``RINGSUITE_PERTURB`` set to ε
(e.g. ``1e-12``) every input the paper studies read — the study cases' floating
parameters (radii, gaps, clamp parameters, measured peaks, bounds; at the study runner),
the section drawings' coordinates (:class:`ringsuite.section.Section`) and the material
constants (:func:`ringsuite.materials.material_from`) — is multiplied by (1 + ε·s) with a
fixed pseudo-random sign s = ±1 per value (:func:`ringsuite.reproducibility.signs.fixed_signs`
of the value's key: the same in every process and on every machine). Unset or ``0``:
nothing changes.

It is a test hook, not an option: no command line flag sets it.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any

from ringsuite.errors import RingsuiteError
from ringsuite.reproducibility.signs import fixed_signs

# numpy is imported where a value is perturbed, not here: `ringsuite.cli.main` must
# import without numpy (it sets the BLAS thread count first; tests/study/kinds/
# test_convergence.py checks it), and materials imports this module.

__all__ = ["ENV", "amplitude", "perturb_array", "perturb_params", "perturb_value"]

#: The environment variable holding ε.
ENV = "RINGSUITE_PERTURB"


def amplitude() -> float:
    """ε from ``RINGSUITE_PERTURB`` (0 when unset or empty).

    Raises
    ------
    RingsuiteError
        If the variable is not a finite number in [0, 1e-3].
    """
    text = os.environ.get(ENV, "").strip()
    if not text:
        return 0.0
    try:
        eps = float(text)
    except ValueError:
        raise RingsuiteError(f"{ENV}={text!r} is not a number") from None
    if not (math.isfinite(eps) and 0.0 <= eps <= 1e-3):
        raise RingsuiteError(f"{ENV}={text!r} must lie in [0, 1e-3]")
    return eps


def perturb_array(values: Any, key: str) -> Any:
    """``values`` (any shape, float) times (1 + ε·s), s a fixed sign per element of ``key``;
    the input itself when ε = 0."""
    eps = amplitude()
    if eps == 0.0:
        return values
    import numpy as np

    a = np.asarray(values, dtype=float)
    return a * (1.0 + eps * fixed_signs(key, a.size).reshape(a.shape))


def perturb_value(x: float, key: str) -> float:
    """One float times (1 + ε·s) (the input itself when ε = 0)."""
    return x if amplitude() == 0.0 else float(perturb_array([x], key)[0])


def perturb_params(params: Mapping[str, Any], key: str = "") -> dict:
    """A case's parameters with every float (also inside lists and tables) perturbed;
    integers, booleans and strings as they are."""
    if amplitude() == 0.0:
        return dict(params)
    import numpy as np

    def walk(v: Any, k: str) -> Any:
        if isinstance(v, bool) or isinstance(v, (int, str)) or v is None:
            return v
        if isinstance(v, float):
            return perturb_value(v, k)
        if isinstance(v, np.ndarray) and v.dtype.kind == "f":
            return perturb_array(v, k)
        if isinstance(v, Mapping):
            return {name: walk(item, f"{k}.{name}") for name, item in v.items()}
        if isinstance(v, (list, tuple)):
            return type(v)(walk(item, f"{k}[{i}]") for i, item in enumerate(v))
        return v

    return {name: walk(v, f"{key}:{name}") for name, v in params.items()}
