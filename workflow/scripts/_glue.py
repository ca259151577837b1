"""What every rule script shares: the repository's cloudsig on the import path, its log file
and one-line error messages.

A :class:`cloudsig.errors.CloudsigError` (bad input, bad config) is printed as one line to the
job's log and to the terminal, and the job exits with status 1; Snakemake then removes the
job's outputs, so no partial file is left. Any other exception keeps its traceback in the log.
A :class:`cloudsig.caveats.CloudsigWarning` (a run that completes but probably not as meant) is
printed as one line to both as well; other warnings go to the log only. The ``cloudsig``
loggers (the progress of a long job, :mod:`cloudsig.progress`) write to the log at INFO, a
flushed line each, so the log of a running job shows how far it is.
"""

import sys
import traceback
import warnings
from pathlib import Path

#: The repository's package: jobs import cloudsig from here, so that a job in Snakemake's conda
#: environment (which carries the dependencies only) runs the code the workflow was planned with.
REPOSITORY_SRC = Path(__file__).resolve().parents[2] / "src"
if REPOSITORY_SRC.is_dir() and str(REPOSITORY_SRC) not in sys.path:
    sys.path.insert(0, str(REPOSITORY_SRC))


def echo_cloudsig_warnings(rule, log, terminal):
    """Show each CloudsigWarning once per job, as one line on ``log`` and ``terminal``; other
    warnings as before."""
    from cloudsig.caveats import CloudsigWarning

    default = warnings.showwarning
    shown = set()

    def show(message, category, filename, lineno, file=None, line=None):
        if not issubclass(category, CloudsigWarning):
            return default(message, category, filename, lineno, file, line)
        if str(message) not in shown:
            shown.add(str(message))
            for stream in (log, terminal):
                print(f"cloudsig warning in rule {rule}: {message}", file=stream)
        return None

    warnings.showwarning = show


def route_cloudsig_logging(log):
    """Send the ``cloudsig`` loggers' INFO lines to ``log`` with their time, one flushed line
    each (a StreamHandler flushes per record), and not on to the root logger: Snakemake's own
    handlers in the job process stay as they were."""
    import logging

    handler = logging.StreamHandler(log)
    handler.setFormatter(logging.Formatter("%(asctime)s %(message)s"))
    logger = logging.getLogger("cloudsig")
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    logger.propagate = False


def run(snakemake, main):
    """Redirect stderr to the rule's log, call ``main(snakemake)``, report errors in one line."""
    terminal = sys.__stderr__
    log = open(snakemake.log[0], "w", encoding="utf-8")
    sys.stderr = log
    route_cloudsig_logging(log)
    echo_cloudsig_warnings(snakemake.rule, log, terminal)
    try:
        main(snakemake)
    except Exception as error:  # noqa: BLE001 - re-reported below, never swallowed
        from cloudsig.errors import CloudsigError

        if isinstance(error, CloudsigError):
            message = f"cloudsig error in rule {snakemake.rule}: {error}"
        else:
            traceback.print_exc(file=log)
            message = f"cloudsig: rule {snakemake.rule} failed: {type(error).__name__}: {error} (see {snakemake.log[0]})"
        print(message, file=log)
        print(message, file=terminal)
        log.close()
        sys.exit(1)
    log.close()
