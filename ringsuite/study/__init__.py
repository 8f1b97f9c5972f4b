"""Study room: declarative study files run into one HDF5 store each.

* :mod:`~ringsuite.study.file` -- read and validate a study file (TOML);
* :mod:`~ringsuite.study.grid` -- parameter grids: ranges, lists, bundles, units, case ids;
* :mod:`~ringsuite.study.registry` -- case kinds and their parameter schemas;
* :mod:`ringsuite.study.kinds` -- the built-in case kinds, one module each;
* :mod:`~ringsuite.study.case_result` -- what a case returns (scalars, arrays, tables, units);
* :mod:`~ringsuite.study.runner` -- run a study: reuse, parallel execution, progress;
* :mod:`~ringsuite.study.executors` -- the process pool or a dask cluster for the runner;
* :mod:`~ringsuite.study.lock` -- one run per output folder;
* :mod:`~ringsuite.study.schema` and :mod:`~ringsuite.study.store` -- the HDF5 layout, its
  validator, atomic writes and the reader;
* :mod:`~ringsuite.study.code_version` -- content hashes of the code a case depends on;
* :mod:`~ringsuite.study.progress` -- the progress bar.

Format and how to add a case kind: ``docs/studies.md``.
"""
