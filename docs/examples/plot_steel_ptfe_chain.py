r"""
The 1:1 steel:PTFE chain and its sensor forces
==============================================

The paper's dimer: 38 beads alternating steel and PTFE (bead 1 steel), diameter
4.76 mm, Hertzian contacts, gravity, a steel wall below bead 38, struck by a steel bead at
1.37 m/s. :func:`lwa.chain.simulate` integrates the chain in SI units (kg, m, s, N) with
a fourth-order symplectic scheme; :func:`lwa.measure.sensors.summarize` measures the pulse
as the paper does (time-of-flight speed between the sensor beads, peak force and FWHM of
the sensor force :math:`F_m = (F_j + F_{j+1})/2`). See :doc:`/chain` for the conventions.
"""

import matplotlib.pyplot as plt

from lwa.chain import Striker, hertz_chain, simulate
from lwa.measure.sensors import summarize
from lwa.plots.chain import plot_forces

chain = hertz_chain("steel:ptfe", cell="1:1", beads=38, striker="steel")
run = simulate(chain, Striker(1.37), progress=False)  # m/s; dt and duration automatic
s = summarize(run, sensors=[13, 24])

print(f"speed {s.speed_m_per_s:.1f} m/s (paper's numerics: 168.1 m/s)")
print("FWHM (beads) at beads 13, 24:", [round(float(f), 2) for f in s.fwhm_beads])
print("peak force (N) at beads 13, 24:", [round(float(f), 2) for f in s.peak_force_N])
print(f"relative energy drift {run.energy_drift:.1e}")

# %%
# The dynamic sensor force of four beads and the wall, offset vertically (time in us):
fig, ax = plt.subplots(figsize=(7, 4.5))
plot_forces(run, beads=[5, 13, 24, 33], ax=ax)
fig.tight_layout()
