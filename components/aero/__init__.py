"""The aerodynamic-model interface every model implements (VLM, lifting line; later the drag build-up
and the aero deck), and the total-drag stage of the OpenMDAO model."""
from .interface import COEFFICIENTS, AeroModel, AeroModelError, Condition, side_force_CS, total_drag

__all__ = ["COEFFICIENTS", "AeroModel", "AeroModelError", "Condition", "side_force_CS", "total_drag"]
