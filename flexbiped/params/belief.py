"""The controller's belief about the plant: the two-mass COG model of Fig. 4 / eq. (5).

The simulated robot (``params.robot``, the MJCF) is the world; this is what the controller
*believes* about it — numbers a user measures on a real robot (``flexbiped identify`` writes
them as ``belief.toml``) or, by default, the paper's eq. (5). No controller number is read from
the simulated robot's spring or damper; mismatch studies perturb the world, never the belief.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import Field

from flexbiped.errors import ConfigError
from flexbiped.params.base import NonNegative, Positive, StrictModel, read_toml

#: ``source`` of the default belief.
PAPER_SOURCE = "paper eq. (5)"


class BeliefParams(StrictModel):
    """Sagittal two-mass spring model of the COG (Fig. 4), as identified in eq. (5).

    Attributes:
        mass: M_g [kg], the mass the identification assumes (eq. 5).
        damping: D_g [N s/m] (eq. 5).
        stiffness: K_g [N/m] (eq. 5); it already contains the gravity softening of the body
            standing on the spring.
        z_g: COG height above the floor in the walking posture [m] (Sec. II, eq. 4, LIPM).
        pendulum_length: ℓ, COG height above the flexible ankle axis [m]; the lever of
            eq. (4) and the pendulum length of the gravity-aware design.
        gravity: g [m/s²].
        foot_rocking: ρ, the support foot's pitch on its rubber bushes per unit hinge
            deflection [-]: both turn under the same ankle torque, so the lasers and the IMU
            see (1 + ρ) Δθ (``control.estimation.fusion``). Design data of the bushes
            (ρ = k_θ / k_bush): 0.048 measured once on the design robot in the Fig. 3
            experiment (slope of the sole pitch against the hinge angle after the release).
        foot_load_pitch: the support foot's static pitch on its bushes per newton of normal
            load [rad/N]: the hinge sits behind the centre of the bushes (the foot centre
            is 20 mm ahead), so the load tips the foot heel-down. Design data: −0.54 mrad
            under the full weight (343 N) measured on the design robot in the single stance.
        source: where these numbers come from (``"paper eq. (5)"``, or what ``identify``
            measured, with its options); travels into every result.
    """

    mass: Positive = 30.0
    damping: NonNegative = 30.0
    stiffness: Positive = 1200.0
    z_g: Positive = 0.56
    pendulum_length: Positive = 0.50
    gravity: Positive = Field(default=9.81)
    foot_rocking: float = Field(default=0.048, ge=0.0, le=1.0)
    foot_load_pitch: float = Field(default=-1.57e-6, ge=-1e-3, le=1e-3)
    source: str = PAPER_SOURCE

    @property
    def k_theta(self) -> float:
        """Ankle-hinge stiffness k_θ [N m/rad] implied by K_g, as a point-mass pendulum.

        M_g on a massless rod of length ℓ over a torsion spring k_θ: a small tilt θ moves the
        COG by Δx = ℓ θ; the spring resists with k_θ θ, gravity helps with M_g g ℓ θ, so the
        horizontal stiffness at the COG is K_g = (k_θ − M_g g ℓ) / ℓ², i.e.

            k_θ = K_g ℓ² + M_g g ℓ      (eq. 5 values: 1200·0.25 + 30·9.81·0.5 = 447 N m/rad)

        The real body also has rotational inertia and its mass is not all at ℓ, so this is a
        belief, not the hinge (DESIGN.md: the first guess with z_g overestimated by ~7 %).
        """
        return self.stiffness * self.pendulum_length ** 2 + self.mass * self.gravity * \
            self.pendulum_length

    @property
    def c_theta(self) -> float:
        """Ankle-hinge damping c_θ [N m s/rad] implied by D_g: c_θ = D_g ℓ² (same pendulum)."""
        return self.damping * self.pendulum_length ** 2


def load_belief(path: str | Path) -> BeliefParams:
    """Read a belief from TOML: a ``[belief]`` table (as ``identify --out`` writes it).

    Raises:
        ConfigError: missing file, malformed TOML, no ``[belief]`` table, or a bad value
            (one line naming it).
    """
    from pydantic import ValidationError

    p = Path(path)
    data = read_toml(p, "belief")
    table = data.get("belief")
    if not isinstance(table, dict):
        raise ConfigError(f"belief file {str(p)!r} has no [belief] table")
    table.setdefault("source", f"file {p.name}")
    try:
        return BeliefParams.model_validate(table)
    except ValidationError as err:
        e = err.errors()[0]
        loc = ".".join(str(x) for x in e["loc"])
        if e["type"] == "extra_forbidden":
            raise ConfigError(f"unknown key 'belief.{loc}' in {str(p)!r}") from None
        raise ConfigError(f"bad belief 'belief.{loc}' = {e.get('input')!r}: {e['msg']}"
                          ) from None


def belief_to_toml(belief: BeliefParams, comment: str = "") -> str:
    """The belief as a ``[belief]`` TOML table that :func:`load_belief` reads back.

    ``comment``: lines written first as ``#`` comments (e.g. how it was measured)."""
    lines = [f"# {c}" for c in comment.splitlines()] if comment else []
    lines.append("[belief]")
    for k, v in belief.model_dump().items():
        if isinstance(v, str):
            v = '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        else:
            v = repr(float(v))
        lines.append(f"{k} = {v}")
    return "\n".join(lines) + "\n"
