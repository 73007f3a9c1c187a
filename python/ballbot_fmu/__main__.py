"""`python -m ballbot_fmu ARGS` (and the `ballbot` script the wheel installs): the `ballbot`
command line, on the package's FMUs unless --fmu-dir or $FMU_DIR names others."""

import os
import sys


def main(argv=None) -> int:
    # The package sets its FMU directory on import; numpy is not loaded (no thread started).
    from . import _native

    argv = sys.argv[1:] if argv is None else list(argv)
    program = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "ballbot"
    if program in ("__main__.py", "-m", "-c", ""):
        program = "python -m ballbot_fmu"
    # A process that is only the command line: interrupts end it as they end `ballbot`.
    _native.install_interrupt_cleanup()
    return _native.cli([program, *map(str, argv)])


if __name__ == "__main__":
    sys.exit(main())
