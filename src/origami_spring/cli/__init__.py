"""Command-line interface: ``origami-spring COMMAND ...``, a thin layer over the library (:mod:`.app`).

Bad input prints one line ``origami-spring: error: ...`` naming the flag and exits with status 2 (never a
traceback); a solver that did not converge exits with :data:`EXIT_NOT_CONVERGED`.
"""

from __future__ import annotations

import sys

import typer

from origami_spring.cli.app import EXIT_BAD_INPUT, EXIT_NOT_CONVERGED, app, cli_message
from origami_spring.errors import ConvergenceError, InvalidParameterError

__all__ = ["EXIT_BAD_INPUT", "EXIT_NOT_CONVERGED", "app", "main"]


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``origami-spring`` console script; returns the exit status."""
    try:
        # Not standalone: Typer's usage errors (unknown option, a value of the wrong type, a missing
        # argument) come here and are printed as one line like every other bad input.
        rv = app(args=argv, prog_name="origami-spring", standalone_mode=False)
    except SystemExit as exc:
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else 1)
    except typer.Abort:
        print("origami-spring: aborted", file=sys.stderr)
        return 1
    except typer.TyperException as exc:
        if type(exc).__name__ == "NoArgsIsHelpError":  # `origami-spring` alone: the help text
            exc.show()  # type: ignore[attr-defined]
            return EXIT_BAD_INPUT
        message = " ".join(str(exc.format_message()).split())
        print(f"origami-spring: error: {message} (see --help)", file=sys.stderr)
        return EXIT_BAD_INPUT
    except InvalidParameterError as exc:
        print(f"origami-spring: error: {cli_message(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ConvergenceError as exc:
        print(f"origami-spring: not converged: {exc}", file=sys.stderr)
        return EXIT_NOT_CONVERGED
    except OSError as exc:
        where = f" ({exc.filename})" if exc.filename else ""
        print(f"origami-spring: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return rv if isinstance(rv, int) and not isinstance(rv, bool) else 0


def _console() -> None:  # pragma: no cover - exercised through the installed script
    sys.exit(main())


if __name__ == "__main__":  # pragma: no cover
    _console()
