"""Exporters: meshes (this module's ``mesh``) and fabrication files."""

from origami_spring.export.mesh import MESH_FORMATS, write_mesh

__all__ = ["MESH_FORMATS", "write_mesh"]
