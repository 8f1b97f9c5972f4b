"""``python -m ringsuite`` is the same as the ``ringsuite`` console script."""

from ringsuite.cli.main import main

raise SystemExit(main())
