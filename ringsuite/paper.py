"""The source paper's published numbers, in one place (SI units, Hz).

"Coupled elastodynamics of piston compression ring subject to sweep excitation",
Tables 1, 3, 4 and 5. Reports compare against these; nothing is fitted to them
except where a study says so (``studies/identify.toml`` fits Table 1 only).
"""

from __future__ import annotations

#: Table 1: free-free FEA (NASTRAN) frequencies, equivalent rectangle and actual ring.
TABLE1_RECTANGLE_HZ: tuple[float, ...] = (88.9, 182.6, 242.5)
TABLE1_ACTUAL_HZ: tuple[float, ...] = (86.9, 193.0, 239.1)

#: Table 3: ring data.
TABLE3 = {"E": 180e9, "G": 69.8e9, "rho": 7850.0, "nu": 0.3, "R": 44.5e-3,
          "area": 3.461e-6, "Iyy": 3.356e-13, "Izz": 3.097e-12, "J": 1.051e-12,
          "elements": 15}

#: The paper's equivalent rectangle: radial width x axial height [m].
RECTANGLE_WIDTH, RECTANGLE_HEIGHT = 3.244e-3, 1.067e-3

#: Table 4: the paper's Euler ring model and its FEA (actual section), free-free.
TABLE4_EULER_HZ: tuple[float, ...] = (77.2, 212.8)
TABLE4_FEA_HZ: tuple[float, ...] = (86.9, 193.0)

#: Table 5: clamped-free response frequencies, experiment and the paper's prediction,
#: with the direction the paper reports for each (axial = out-of-plane).
TABLE5_EXPERIMENT_HZ: tuple[float, ...] = (27.3, 42.3, 76.0, 94.8)
TABLE5_PREDICTION_HZ: tuple[float, ...] = (24.5, 42.1, 76.2, 96.4)
TABLE5_DIRECTIONS: tuple[str, ...] = ("axial", "axial", "radial", "radial")
