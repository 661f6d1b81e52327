"""The ``golf-env`` command.

    golf-env simulate [--club NAME_OR_YAML] [--motion NAME_OR_CSV] [--out DIR] [--dt S]
    golf-env frequency [--club NAME_OR_YAML] [--clamp-in 5] [--tip-mass-g 205]
    golf-env clubs
    golf-env profiles [--club NAME_OR_YAML]
    golf-env mocap SWING.c3d --grip-markers A,B,C --head-markers D,E,F [--calibration TRIAL.c3d | --marker-set M.yaml
                  | --address spec] --out DIR
    golf-env mocap SWING.c3d --list
    golf-env validate [--clubs driver-S,driver-X] [--motions default,iron-byron] [--inertia first-order] [--elements 16] --out DIR
    golf-env robot-test [--clubs A,B] [--profiles P,Q] [--motions CSV_OR_DIR ...] [--repeats 10] --out DIR
    golf-env robot-test --recorded MOCAP_DIR_OR_C3D ... [--grip-markers ... --head-markers ...] --out DIR
    golf-env robot-test --policy MODEL.zip --env golf_env/RobotSwing-v4 [--clubs ...] --out DIR
    golf-env view RESULT_DIR [--html swing.html] [--video swing.mp4] [--serve] [--exaggerate 5]
    golf-env plot RESULT_DIR [--out DIR] [--formats png,svg]

One error path (DESIGN section 7): every failure prints one line ``golf-env: error: FILE: field 'F':
what was expected`` on stderr and exits with status 2, with no traceback unless ``--debug``. Output
folders are checked before any work, written to a temporary sibling and moved into place only when
complete; an existing result is replaced only with ``--overwrite``.

One module per command in ``commands/`` (its arguments and its run); ``common`` holds what they
share.
"""

from __future__ import annotations

import argparse
import os
import sys

from golf_env.cli.common import Parser, error_message, exit_on_signal
from golf_env.cli.commands import COMMANDS


def build_parser() -> argparse.ArgumentParser:
    """The ``golf-env`` parser: ``--debug`` and one subcommand per module of ``commands``."""
    p = Parser(prog="golf-env", description="Flexible golf-club simulator. Every failure prints one line "
                                            "'golf-env: error: ...' and exits with status 2.")
    p.add_argument("--debug", action="store_true", help="show the traceback of a failure")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for command in COMMANDS:
        command.add_parser(sub)
    return p


def main(argv=None) -> int:
    """Run a command; every failure becomes one line on stderr and exit status 2 (see the module docstring)."""
    import signal

    if argv is None:  # the command itself (not a caller's main([...])): its signals end it cleanly
        for sig in (signal.SIGTERM, signal.SIGHUP):
            try:
                signal.signal(sig, exit_on_signal)
            except ValueError:  # not the main thread: keep the defaults
                pass
    argv = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in argv
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except BrokenPipeError:  # the reader of stdout went away (golf-env clubs | head): not a failure of ours
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("golf-env: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - the one error path
        if debug:
            raise
        print(f"golf-env: error: {error_message(exc)}", file=sys.stderr)
        return 2
