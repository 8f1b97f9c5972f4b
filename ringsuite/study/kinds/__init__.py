"""The one list of built-in case kinds: modules that register a kind (and its renderer).

To plug a new model into studies, write a module that calls
:func:`ringsuite.study.registry.register_case_kind` (and usually
:func:`ringsuite.report.writer.register_renderer`) at import time, and add its name
here. :func:`ringsuite.study.registry.load_builtin_kinds` imports them all.
"""

#: Modules imported to register the built-in case kinds, in order.
KIND_MODULES: tuple[str, ...] = (
    "ringsuite.study.kinds.euler",
    "ringsuite.study.kinds.beam",
    "ringsuite.study.kinds.sweep",
    "ringsuite.report.paper",
    "ringsuite.study.kinds.section",
    "ringsuite.report.section",
    "ringsuite.study.kinds.section_convergence",
    "ringsuite.study.kinds.solid_convergence",
    "ringsuite.report.convergence",
    "ringsuite.study.kinds.solid",
)
