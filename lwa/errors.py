"""Exceptions shared by the symbolic and the numeric layers (no SymPy imported here)."""

__all__ = ["NoSolitaryWave"]


class NoSolitaryWave(ValueError):
    """The reduced ODE has no single-arch solution for the given parameters."""
