"""Standard atmosphere discipline (ISA 1976) and flight-condition helpers."""
from .isa import AtmosphereError, FlightState, flight_state, isa

__all__ = ["AtmosphereError", "FlightState", "flight_state", "isa"]
