"""The built-in case kinds, one module each: what a study file's ``kind`` names.

To plug a new model into studies, write a module here that calls
:func:`ringsuite.study.registry.register_case_kind` at import time, and add it to
:data:`KIND_MODULES`; its renderer goes to :mod:`ringsuite.report` (listed in
:data:`ringsuite.report.RENDERER_MODULES`). :func:`ringsuite.study.registry.load_builtin_kinds`
imports the kinds.
"""

#: Modules imported to register the built-in case kinds, in order.
KIND_MODULES: tuple[str, ...] = (
    "ringsuite.study.kinds.euler",
    "ringsuite.study.kinds.beam",
    "ringsuite.study.kinds.sweep",
    "ringsuite.study.kinds.section",
    "ringsuite.study.kinds.section_convergence",
    "ringsuite.study.kinds.solid_convergence",
    "ringsuite.study.kinds.solid",
    "ringsuite.study.kinds.clamp_identification",
    "ringsuite.study.kinds.beam_vs_solid",
    "ringsuite.study.kinds.in_bore",
    "ringsuite.study.kinds.conformability",
)
