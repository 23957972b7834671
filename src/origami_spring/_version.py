"""The package version, in one place (read by ``pyproject.toml`` and ``origami_spring.__version__``)."""

__version__ = "0.1.0"
