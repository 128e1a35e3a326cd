"""Stability derivatives from the VLM's unit solutions, Mach and u by differencing, neutral point."""
from .derivatives import COEFFICIENTS, StabilityResult, stability_derivatives

__all__ = ["COEFFICIENTS", "StabilityResult", "stability_derivatives"]
