"""Geometry discipline: airfoil shapes, planform properties, design changes, attachments, meshes, stations."""
