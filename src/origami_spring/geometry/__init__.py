"""Geometry kernel: design -> kinematics -> folded spring and flat pattern (one source of truth)."""
