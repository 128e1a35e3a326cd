"""Aircraft and study configuration: typed schema, safe YAML loading, physical checks, SI conversion."""
from .loader import (
    ConfigError, LoadedAircraft, LoadedSimulation, LoadedStudy, Problem, load_aircraft, load_simulation, load_study,
    resolve_config_path,
)
from .schema import Aircraft, Study

__all__ = [
    "Aircraft", "Study", "ConfigError", "Problem", "LoadedAircraft", "LoadedStudy",
    "load_aircraft", "load_study", "resolve_config_path", "LoadedSimulation", "load_simulation",
]
