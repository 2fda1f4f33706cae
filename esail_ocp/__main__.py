"""``python -m esail_ocp``: the same command as ``esail-ocp``."""

from esail_ocp.cli import main

raise SystemExit(main())
