"""Save and load simulation results as ``.npz`` with JSON metadata.

The archive holds the arrays ``t`` (s), ``u`` (m), ``v`` (m/s, if recorded),
``energy`` (J), ``contact_forces`` (N, column c = contact below particle c,
last column = wall), ``sensor_forces`` (N, dynamic F_m of beads 1..n) and
``static_forces`` (N), plus ``metadata``: a JSON string with every run
parameter in SI units, the chain description and the package version.

Examples
--------
>>> import tempfile, os
>>> from lwa.chain import hertz_chain, simulate
>>> from lwa.chain.io import save_result, load_result
>>> r = simulate(hertz_chain("steel", beads=5), 1.0)
>>> path = os.path.join(tempfile.mkdtemp(), "run.npz")
>>> save_result(r, path)
>>> load_result(path).chain.n_beads
5
"""

from __future__ import annotations

import json

import numpy as np

__all__ = ["save_result", "load_result", "load_metadata"]


def save_result(result, path) -> None:
    """Write ``result`` (a SimulationResult) to ``path`` (.npz, compressed)."""
    arrays = {
        "t": result.t,
        "u": result.u,
        "energy": result.energy,
        "contact_forces": result.contact_forces,
        "sensor_forces": result.sensor_forces(),
        "static_forces": result.static.forces,
        "static_displacements": result.static.displacements,
        "static_overlaps": result.static.overlaps,
    }
    if result.v is not None:
        arrays["v"] = result.v
    meta = json.dumps(result.metadata, default=float)
    np.savez_compressed(path, metadata=np.array(meta), **arrays)


def load_metadata(path) -> dict:
    """The JSON metadata of a saved run."""
    with np.load(path, allow_pickle=False) as z:
        return json.loads(str(z["metadata"]))


def load_result(path):
    """Rebuild a :class:`lwa.chain.SimulationResult` from a saved ``.npz``."""
    from .lattice import Chain
    from .simulate import SimulationResult
    from .statics import StaticState

    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(str(z["metadata"]))
        st = StaticState(z["static_displacements"], z["static_overlaps"], z["static_forces"])
        return SimulationResult(
            chain=Chain.from_dict(meta["chain"]),
            t=z["t"],
            u=z["u"],
            v=z["v"] if "v" in z.files else None,
            energy=z["energy"],
            energy_drift=meta["energy_drift"],
            energy_scale=meta["energy_scale_J"],
            dt=meta["dt_s"],
            n_steps=meta["n_steps"],
            method=meta["method"],
            velocity=meta["velocity_m_per_s"],
            kick=meta["kick"],
            static=st,
            stopped_early=meta["stopped_early"],
            wall_time=meta["wall_time_s"],
            parameters=meta["parameters"],
        )
