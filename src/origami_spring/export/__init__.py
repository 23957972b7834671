"""Exporters: meshes (this module's ``mesh``) and fabrication files."""

from .mesh import MESH_FORMATS, write_mesh

__all__ = ["MESH_FORMATS", "write_mesh"]
