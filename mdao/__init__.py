"""mdao: multi-fidelity aircraft aerodynamics and flight dynamics on OpenMDAO.

`mdao.config` reads and validates aircraft YAML; `mdao.dsm` is the design structure matrix that wires
the disciplines of `components` into an OpenMDAO group per configuration; `mdao.cli` is the command.
"""
__version__ = "0.1.0"
