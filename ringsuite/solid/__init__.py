"""Solid room: the 3D solid finite-element reference ("FEA substitute").

* :mod:`~ringsuite.solid.elements` -- quadratic wedge18 / hex27 shape functions and
  quadrature;
* :mod:`~ringsuite.solid.section_mesh` -- the section's cells: checks, structured and
  triangulated meshes, graded and thickness-sized meshes of the presets;
* :mod:`~ringsuite.solid.mesh` -- the presets (:class:`~ringsuite.solid.mesh.MeshSpec`) and
  the section mesh swept around the ring axis (:class:`~ringsuite.solid.mesh.SolidMesh`);
* :mod:`~ringsuite.solid.refine` -- modes with an error estimate, refined to ``--tol``:
  :mod:`~ringsuite.solid.estimates` (the estimates from solved rungs, by rung and by
  direction) and :mod:`~ringsuite.solid.ladder` (the preset ladder and the directions
  ladder that climb);
* :mod:`~ringsuite.solid.calculix` -- the same ring as a CalculiX deck, and its runner;
* :mod:`~ringsuite.solid.nastran` -- the same ring as a NASTRAN SOL 103 deck;
* :mod:`~ringsuite.solid.model` -- vectorised assembly of K and M (isotropic elasticity);
* :mod:`~ringsuite.solid.modes` -- free-free and clamped-free modes, reduced to the beam's
  centroid-line DOFs;
* :mod:`~ringsuite.solid.statics` -- linear statics of the free solid, K u = f with the six
  rigid motions held by mass orthogonality (inertia relief), the eigensolver's
  factorisation;
* :mod:`~ringsuite.solid.loads` -- consistent nodal loads: a fibre eigenstrain, a line
  load on the running face (and tip forces);
* :mod:`~ringsuite.solid.prestress` -- the initial-stress stiffness K_σ of a pre-stressed
  solid (the installed ring's bending prestress on its twist);
* :mod:`~ringsuite.solid.convergence` -- arc and section refinement, Richardson reference;
* :mod:`~ringsuite.solid.export` -- VTU (mode shapes) and STL (surface) files.

Measured accuracy and cost: ``docs/solid_fea.md``.
"""

from ringsuite._exports import lazy_exports

#: Public names, re-exported flat (``from ringsuite.solid import ...``), loaded on first use.
EXPORTS = {
    "SolidExtras": "modes",
    "solid_modes": "modes",
    "MeshSpec": "mesh",
    "SolidMesh": "mesh",
    "sweep_mesh": "mesh",
    "build_mesh": "mesh",
    "assemble": "model",
    "converged_modes": "refine",
    "write_ccx_deck": "calculix",
    "run_ccx": "calculix",
    "write_nastran_deck": "nastran",
    "write_vtu": "export",
    "write_stl": "export",
    "convergence_study": "convergence",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, EXPORTS)
