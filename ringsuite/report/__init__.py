"""Report room: Markdown tables and PNG figures rendered from HDF5 stores alone.

:mod:`~ringsuite.report.writer` holds the renderer registry, the table helpers and
:func:`~ringsuite.report.writer.write_report`; each other module renders one family of
case kinds (``paper`` the paper's tables, ``table5`` its Table 5, ``euler``, ``section``,
``convergence``, ``solid``, ``design_chart``, ``beam_vs_solid``, ``free_shape``,
``in_bore``, ``conformability``) or draws figures (``plot_modes``, ``plot_sweep``, ``plot_time``);
``store_table`` lays out a store of any kind in narrow tables (the fallback renderer's).
Nothing here computes a model: a renderer reads a :class:`~ringsuite.study.store.StudyStore`.
"""

#: Modules imported to register the built-in renderers.
RENDERER_MODULES: tuple[str, ...] = (
    "ringsuite.report.euler",
    "ringsuite.report.paper",
    "ringsuite.report.table5",
    "ringsuite.report.section",
    "ringsuite.report.convergence",
    "ringsuite.report.solid",
    "ringsuite.report.design_chart",
    "ringsuite.report.beam_vs_solid",
    "ringsuite.report.free_shape",
    "ringsuite.report.in_bore",
    "ringsuite.report.conformability",
)
