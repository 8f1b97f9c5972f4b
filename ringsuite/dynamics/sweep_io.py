"""HDF5 storage of a :class:`~ringsuite.dynamics.base_excitation.SweepResult`.

Layout (SI units; attributes ``units`` on each dataset)::

    /t                                   sample times (s)
    /excitation/<direction>              clamp displacement z_d (m)
    /outputs/<name>/displacement         absolute (m)
    /outputs/<name>/velocity             absolute (m/s)
    /outputs/<name>/displacement_relative
    /outputs/<name>/velocity_relative
    /modal/frequencies_hz, /modal/substeps
    attrs: nfev, nfev_model, nsteps, wall_time_s, eigen_time_s, cutoff_hz, n_modes_kept,
           n_dof, truncation_window_s, truncation_error (JSON), excitations (repr, JSON),
           inputs (JSON, whatever the caller passes)

The records can be re-analysed with ``ringsuite analyse FILE --time t
--response axial=outputs/axial/displacement_relative ...``.
"""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np

from ringsuite.dynamics.base_excitation import SweepResult, TruncationInfo
from ringsuite.errors import RingsuiteError

_QUANTITIES = {"displacement": "m", "velocity": "m/s", "displacement_relative": "m",
               "velocity_relative": "m/s"}


def save_sweep(result: SweepResult, path, inputs: dict | None = None) -> Path:
    """Write ``result`` (and JSON-serialisable ``inputs``) to an HDF5 file; return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with h5py.File(path, "w") as f:
        f["t"] = result.t
        f["t"].attrs["units"] = "s"
        for d, z in result.excitation.items():
            f[f"excitation/{d}"] = z
            f[f"excitation/{d}"].attrs["units"] = "m"
        for q, unit in _QUANTITIES.items():
            for name, x in getattr(result, q).items():
                f[f"outputs/{name}/{q}"] = x
                f[f"outputs/{name}/{q}"].attrs["units"] = unit
        f["modal/frequencies_hz"] = result.modal_frequencies_hz
        f["modal/substeps"] = result.substeps
        tr = result.truncation
        attrs = {"nfev": result.nfev, "nfev_model": result.nfev_model, "nsteps": result.nsteps,
                 "wall_time_s": result.wall_time_s, "eigen_time_s": result.eigen_time_s,
                 "cutoff_hz": tr.cutoff_hz, "n_modes_kept": tr.n_modes_kept, "n_dof": tr.n_dof,
                 "truncation_window_s": -1.0 if tr.window_s is None else tr.window_s,
                 "truncation_error": json.dumps(tr.relative_error),
                 "excitations": json.dumps({k: repr(v) for k, v in result.excitations.items()}),
                 "inputs": json.dumps(inputs or {})}
        for k, v in attrs.items():
            f.attrs[k] = v
    return path


def load_sweep(path) -> tuple[SweepResult, dict]:
    """Read a file written by :func:`save_sweep`; return (result, inputs).

    The excitation objects are not restored (``excitations`` holds their repr strings).
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(2, "file not found", str(path))
    with h5py.File(path, "r") as f:
        if "t" not in f or "outputs" not in f:
            raise RingsuiteError(f"{path} is not a ringsuite sweep file")
        data = {q: {name: f[f"outputs/{name}/{q}"][...] for name in f["outputs"]}
                for q in _QUANTITIES}
        a = dict(f.attrs)
        win = float(a["truncation_window_s"])
        tr = TruncationInfo(float(a["cutoff_hz"]), int(a["n_modes_kept"]), int(a["n_dof"]),
                            None if win < 0 else win, json.loads(a["truncation_error"]))
        res = SweepResult(
            t=f["t"][...],
            displacement=data["displacement"], velocity=data["velocity"],
            displacement_relative=data["displacement_relative"],
            velocity_relative=data["velocity_relative"],
            excitation={d: f[f"excitation/{d}"][...] for d in f["excitation"]},
            excitations=json.loads(a["excitations"]),
            modal_frequencies_hz=f["modal/frequencies_hz"][...],
            substeps=np.asarray(f["modal/substeps"][...]),
            nfev=int(a["nfev"]), nfev_model=int(a["nfev_model"]), nsteps=int(a["nsteps"]),
            wall_time_s=float(a["wall_time_s"]), eigen_time_s=float(a["eigen_time_s"]),
            truncation=tr)
        return res, json.loads(a["inputs"])
