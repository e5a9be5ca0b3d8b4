"""``python -m lwa.cli``: the ``lwa`` command."""

from .main import main

raise SystemExit(main())
