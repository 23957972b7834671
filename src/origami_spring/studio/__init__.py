"""The studio: an interactive design page served on 127.0.0.1 (``origami-spring studio``).

``params`` validates a design query (the library's checks plus the studio's size limits),
``geometry`` packs meshes into compact binary, ``readouts`` computes the numbers and curves,
``downloads`` writes files with the CLI's writers, ``runs`` is the only module that calls the
solver (bounded worker processes), ``server`` is the FastAPI application. FastAPI and uvicorn
are imported only here, never by the rest of the package.
"""

from __future__ import annotations

__all__: list[str] = []
