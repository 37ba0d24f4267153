"""``python -m scenarios``: see :mod:`scenarios.cli` (exit codes there)."""

import sys

try:
    from scenarios.cli import main

    code = main()
except KeyboardInterrupt:  # before the CLI's own handlers are in place
    print("interrupted (SIGINT)", file=sys.stderr)
    code = 130
sys.exit(code)
