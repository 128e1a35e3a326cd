"""Airfoil discipline: panel method, integral boundary layer, viscous/inviscid coupling, polars."""
