"""Principal inertias of simple solids [kg m²], for the links' explicit inertial properties."""


def box_inertia(mass: float, hx: float, hy: float, hz: float) -> list[float]:
    """Diagonal inertia of a solid box with half extents hx, hy, hz [m]."""
    return [
        mass * (hy**2 + hz**2) / 3.0,
        mass * (hx**2 + hz**2) / 3.0,
        mass * (hx**2 + hy**2) / 3.0,
    ]


def rod_inertia(mass: float, radius: float, length: float) -> list[float]:
    """Diagonal inertia of a solid cylinder along z [m]."""
    side = mass * (3 * radius**2 + length**2) / 12.0
    return [side, side, mass * radius**2 / 2.0]
