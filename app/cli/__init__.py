"""The ``shapemorph`` command line: ``gui`` (the default), ``batch``, ``contour``, ``figures``.

``main(argv) -> int`` so tests call it directly; one error boundary turns how a command ends into the exit
code and one line on stderr (:mod:`app.cli.boundary`); signals interrupt cooperatively
(:mod:`app.cli.interrupt`). No module of this package imports Qt at module level: the GUI is imported by the
``gui`` command only.

Modules
-------
entry         ``main``: parse, run the subcommand inside the boundary, the signals listened to
errors        exit codes, :class:`UsageError`, ``one_line`` / ``quoted`` for messages
boundary      exceptions to exit codes and their one line
interrupt     SIGINT/SIGTERM/SIGHUP set the flag that ``should_stop`` reads
streams       a closed stderr or stdout
values        argparse types of the option values (bounds of the project file)
options       the option groups (extraction, morph, output, limits)
parser        ``build_parser``: the subcommands
progress      the progress bar
project_args  the project and the limits the ``batch`` options ask for
checks        output checks before any work (not an input, a format that can hold it)
render_one    one project to one output, with its progress and warnings
batch         the ``batch`` command (one project, or several into a folder)
batch_many    several projects on a local process pool
batch_dask    several projects on a Dask cluster
contour       the ``contour`` command
figures       the ``figures`` command
gui           the ``gui`` command
"""

from app.cli.entry import COMMANDS, main
from app.cli.errors import EXIT_CRASH, EXIT_ERROR, EXIT_INTERRUPTED, EXIT_OK, EXIT_USAGE, UsageError, one_line, quoted
from app.cli.parser import build_parser
from app.cli.progress import ProgressBar
from app.samples import SAMPLE_DIR, SAMPLE_KEYFRAMES, sample_keyframe_paths

__all__ = [
    "COMMANDS",
    "EXIT_CRASH",
    "EXIT_ERROR",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "EXIT_USAGE",
    "SAMPLE_DIR",
    "SAMPLE_KEYFRAMES",
    "ProgressBar",
    "UsageError",
    "build_parser",
    "main",
    "one_line",
    "quoted",
    "sample_keyframe_paths",
]
