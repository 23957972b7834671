"""``python -m origami_spring ARGS``: the same as the ``origami-spring`` console script."""

from origami_spring.cli import _console

_console()
