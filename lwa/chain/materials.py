"""Bead materials and the Hertz contact coefficient of eq. (motion).

All quantities are SI: mass in kg, Young's modulus in Pa, radius in m,
density in kg/m^3; the Poisson ratio is dimensionless.

The built-in table is the paper's Table ``parameters`` (all beads have a
diameter of 4.76 mm):

=========  ========  =========  =====
material   mass      E          nu
=========  ========  =========  =====
steel      0.45 g    193 GPa    0.3
ptfe       0.123 g   1.46 GPa   0.46
rubber     0.08 g    30 MPa     0.49
bronze     0.48 g    76 GPa     0.414
glass      0.137 g   62 GPa     0.2
nylon      0.0612 g  3.55 GPa   0.4
=========  ========  =========  =====

Examples
--------
>>> from lwa.chain.materials import get_material, hertz_coefficient
>>> steel, ptfe = get_material("steel"), get_material("PTFE")
>>> round(hertz_coefficient(steel, ptfe) / 1e9, 4)   # N / m^(3/2)
0.0844
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

__all__ = [
    "PAPER_DIAMETER",
    "Material",
    "MATERIALS",
    "get_material",
    "hertz_coefficient",
    "wall_coefficient",
    "material_names",
]

#: Diameter of every bead in the paper (m).
PAPER_DIAMETER = 4.76e-3


@dataclass(frozen=True)
class Material:
    """A spherical bead material.

    Parameters
    ----------
    name : str
        Label used in plots and metadata (lower case for the built-ins).
    mass : float
        Mass of one bead (kg).
    youngs_modulus : float
        Young's modulus E (Pa).
    poisson_ratio : float
        Poisson ratio nu, in (-1, 0.5].
    radius : float
        Bead radius R (m). Default: the paper's 2.38 mm.

    Examples
    --------
    >>> m = Material("brass", mass=0.4e-3, youngs_modulus=100e9, poisson_ratio=0.33)
    >>> m.diameter
    0.00476
    """

    name: str
    mass: float
    youngs_modulus: float
    poisson_ratio: float
    radius: float = PAPER_DIAMETER / 2

    def __post_init__(self) -> None:
        for field, value in (
            ("mass", self.mass),
            ("youngs_modulus", self.youngs_modulus),
            ("radius", self.radius),
        ):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(
                    f"Material {self.name!r}: {field}={value!r} is not allowed; "
                    "it must be a finite positive number (SI units)"
                )
        if not (-1.0 < self.poisson_ratio <= 0.5):
            raise ValueError(
                f"Material {self.name!r}: poisson_ratio={self.poisson_ratio!r} is not allowed; "
                "it must lie in (-1, 0.5]"
            )

    @classmethod
    def from_density(
        cls,
        name: str,
        density: float,
        youngs_modulus: float,
        poisson_ratio: float,
        radius: float = PAPER_DIAMETER / 2,
    ) -> Material:
        """Build a material from its density (kg/m^3) instead of the bead mass.

        Examples
        --------
        >>> m = Material.from_density("steel-like", 7900.0, 193e9, 0.3)
        >>> round(m.mass * 1e3, 3)   # g
        0.446
        """
        if not (math.isfinite(density) and density > 0):
            raise ValueError(
                f"Material {name!r}: density={density!r} is not allowed; "
                "it must be positive (kg/m^3)"
            )
        mass = density * 4.0 / 3.0 * math.pi * radius**3
        return cls(name, mass, youngs_modulus, poisson_ratio, radius)

    @property
    def diameter(self) -> float:
        """Bead diameter 2R (m)."""
        return 2.0 * self.radius

    @property
    def density(self) -> float:
        """Density implied by mass and radius (kg/m^3)."""
        return self.mass / (4.0 / 3.0 * math.pi * self.radius**3)

    def with_radius(self, radius: float) -> Material:
        """Same material (same density) with another radius (m); the mass scales as R^3."""
        return replace(self, mass=self.density * 4.0 / 3.0 * math.pi * radius**3, radius=radius)


MATERIALS: dict[str, Material] = {
    "steel": Material("steel", 0.45e-3, 193e9, 0.3),
    "ptfe": Material("ptfe", 0.123e-3, 1.46e9, 0.46),
    "rubber": Material("rubber", 0.08e-3, 30e6, 0.49),
    "bronze": Material("bronze", 0.48e-3, 76e9, 0.414),
    "glass": Material("glass", 0.137e-3, 62e9, 0.2),
    "nylon": Material("nylon", 0.0612e-3, 3.55e9, 0.4),
}


def material_names() -> list[str]:
    """Names of the built-in materials (lower case)."""
    return sorted(MATERIALS)


def get_material(material: str | Material, *, parameter: str = "material") -> Material:
    """Return a :class:`Material` from a built-in name (case-insensitive) or a Material.

    Raises
    ------
    ValueError
        If the name is unknown; the message lists the allowed names.

    Examples
    --------
    >>> get_material("Steel").youngs_modulus
    193000000000.0
    """
    if isinstance(material, Material):
        return material
    if isinstance(material, str):
        key = material.strip().lower()
        if key in MATERIALS:
            return MATERIALS[key]
    raise ValueError(
        f"{parameter}={material!r} is not a known material; allowed: "
        f"{', '.join(material_names())} (or a lwa.chain.Material instance)"
    )


def _effective_modulus(a: Material, b: Material) -> float:
    """E_a E_b / [E_b (1 - nu_a^2) + E_a (1 - nu_b^2)] (Pa)."""
    Ea, Eb = a.youngs_modulus, b.youngs_modulus
    return Ea * Eb / (Eb * (1.0 - a.poisson_ratio**2) + Ea * (1.0 - b.poisson_ratio**2))


def hertz_coefficient(a: Material, b: Material) -> float:
    """Hertz coefficient A_{j,j+1} of eq. (motion) for two spheres (N/m^(3/2)).

    ``A = 4 E_a E_b sqrt(R_a R_b / (R_a + R_b)) / (3 [E_b (1-nu_a^2) + E_a (1-nu_b^2)])``,
    so that the contact force is ``F = A delta^(3/2)`` for an overlap ``delta`` (m).

    Examples
    --------
    >>> from lwa.chain.materials import MATERIALS
    >>> round(hertz_coefficient(MATERIALS["steel"], MATERIALS["steel"]) / 1e9, 3)
    4.878
    """
    r_eff = a.radius * b.radius / (a.radius + b.radius)
    return 4.0 / 3.0 * _effective_modulus(a, b) * math.sqrt(r_eff)


def wall_coefficient(bead: Material, wall: Material) -> float:
    """Hertz coefficient between a sphere and a flat wall (N/m^(3/2)).

    The wall is a sphere of infinite radius (paper: "an infinite-radius
    particle"), so the effective radius in eq. (motion) is the bead radius:
    ``A = 4/3 E* sqrt(R_bead)``. Only the wall's E and nu are used.

    Examples
    --------
    >>> from lwa.chain.materials import MATERIALS
    >>> s = MATERIALS["steel"]
    >>> round(wall_coefficient(s, s) / hertz_coefficient(s, s), 6)   # sqrt(2)
    1.414214
    """
    return 4.0 / 3.0 * _effective_modulus(bead, wall) * math.sqrt(bead.radius)
