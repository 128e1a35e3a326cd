"""Disciplines: plain-numpy kernels, each wrapped by OpenMDAO components with units and partials."""
