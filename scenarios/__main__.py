"""``python -m scenarios``: see :mod:`scenarios.cli` (exit codes there)."""

import signal
import sys


def _early(signum, frame):  # until the CLI's own handlers are in place
    raise KeyboardInterrupt(signum)


signal.signal(signal.SIGTERM, _early)
try:
    from scenarios.cli import main

    code = main()
except KeyboardInterrupt as exc:  # before the CLI's own handlers are in place
    signum = exc.args[0] if exc.args and isinstance(exc.args[0], int) else signal.SIGINT
    print(f"interrupted ({signal.Signals(signum).name})", file=sys.stderr)
    code = 128 + signum
sys.exit(code)
