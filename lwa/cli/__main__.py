"""``python -m lwa.cli``: the ``lwa`` command."""

from .command import main

raise SystemExit(main())
