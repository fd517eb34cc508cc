"""``python -m beztraj.cli``."""

from beztraj.cli import main

raise SystemExit(main())
