"""NLWING: nonlinear lifting line on section polars, up to stall and past it."""
from .polars import LinearPolar, SectionPolar, extended_polar
from .solver import LiftingLine, LiftingLineError, LLResult, stall_summary
from .stations import build_stations

__all__ = ["LinearPolar", "SectionPolar", "extended_polar", "LiftingLine", "LiftingLineError", "LLResult",
           "stall_summary", "build_stations"]
