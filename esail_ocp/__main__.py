"""``python -m esail_ocp``: the same command as ``esail-ocp``."""

from .cli import main

raise SystemExit(main())
