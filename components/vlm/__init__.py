"""Vortex-lattice method: horseshoe vortices, Prandtl-Glauert-Goethert / Karman-Tsien compressibility,
one factorisation for all right-hand sides, Kutta-Joukowski loads and Trefftz-plane induced drag."""
from .lattice import Lattice, LatticeError, build_lattice
from .solver import Condition, Reference, VLMError, VLMResult, VLMSystem

__all__ = ["Condition", "Lattice", "LatticeError", "Reference", "VLMError", "VLMResult", "VLMSystem", "build_lattice"]
