"""Discrete granular chain: materials, lattices, statics, integrators, measurements."""
