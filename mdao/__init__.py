"""mdao: multi-fidelity aircraft aerodynamics and flight dynamics on OpenMDAO.

`mdao.config` reads and validates aircraft YAML; `mdao.dsm` is the design structure matrix that wires
the disciplines of `components` into an OpenMDAO group per configuration; `mdao.cli` is the command;
`mdao.build_group(config, fidelity=...)` gives that group to another framework (see mdao.plugin).
"""
__version__ = "0.1.0"


def build_group(config, fidelity=None):
    """The OpenMDAO group of an aircraft (see mdao.plugin.build_group)."""
    from .plugin import build_group as _build

    return _build(config, fidelity)
