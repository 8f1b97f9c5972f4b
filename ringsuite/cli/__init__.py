"""CLI room: the ``ringsuite`` command, a thin shell over the library.

:mod:`~ringsuite.cli.main` builds the parser from one module per sub-command (each with
``add_parser(subparsers)``); :mod:`~ringsuite.cli.options` holds the options several
commands share (each defined in the module of its idea, re-exported there). A new
command is a new module here plus its name in :data:`ringsuite.cli.main.COMMAND_MODULES`.
"""
