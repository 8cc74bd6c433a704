"""`python -m renderer.course COMMAND ...`: the course commands without the main CLI."""
from .cli import main

raise SystemExit(main())
