"""The 12-DOF biped with flexible ankles and two laser distance sensors, built with MjSpec.

Geometry (default parameters; world frame x forward, y left, z up):

* Pelvis origin at the hip point midway between the hips; hips ``hip_width`` = 0.16 m apart.
  Torso box above it (19 kg, COM 0.10 m above the hip point).
* Each leg: hip yaw (z), hip roll (x), hip pitch (y) meet at the hip point; thigh 0.40 m;
  knee (y); shank 0.40 m; ankle pitch (y) and ankle roll (x) meet 0.095 m above the sole
  (upright hip height 0.895 m, Sec. V-B); a short bracket down to the passive flexible
  pitch hinge (``<side>_ankle_flex``) 0.06 m above the sole, in series with the actuated ankle
  pitch; the foot (0.22 m × 0.12 m, heel 0.09 m behind the hinge) stands on four rubber bushes
  (soft sphere contacts at its corners). Total mass 35 kg; 33.5 kg above a support hinge.
* Lasers: a bracket on the pelvis holds two downward rangefinders ``forward_offset`` = 0.50 m
  ahead of the hips, ``spacing`` L = 0.41 m apart (left y = +L/2, right y = −L/2), at
  ``height`` = 0.69 m above the floor in the nominal posture. In this crouched posture the
  pelvis sits ~6 cm behind the COG, so at touchdown the swing toe (0.13 m ahead of its ankle,
  the ankle 0.25 m ahead of the support ankle) reaches ~0.38 m ahead of the support ankle
  while the hips are only ~0.0–0.07 m ahead of it: with the beams 0.35 m ahead of the hips
  (DESIGN.md's first guess) the walk log showed them meeting the swing foot in 397 periods of
  a robust walk; at 0.45 m still in some periods of a gravity-aware walk (whose COG lags); at
  0.50 m in none (``beam_hit_other`` in the walk log). Laterally the beams (|y| = 0.205 m
  from the pelvis centre, minus ≤ 0.07 m of sway) pass the feet's outer edges (0.14 m) by
  millimetres only, so the forward clearance is what keeps them on the floor. The lever l of
  eq. (3) between the support hinge and the beams stays ≥ ~0.4 m.
* Joint convention: positive pitch rotates +z toward +x (a positive knee angle bends the knee
  the natural way, moving the foot backward); positive roll rotates +y toward +z.

Ankle flexibility (derivation of the default k_θ, c_θ). Standing on one leg, the body above the
support hinge is an inverted pendulum of mass m ≈ 33.5 kg, COG height ℓ ≈ 0.50 m above the
hinge and inertia I ≈ m ℓ² + I_c about the hinge, on a torsion spring k_θ: I θ̈ + c_θ θ̇ +
(k_θ − m g ℓ) θ = 0 with the motor side held. The paper identifies this, with Δx = ℓ θ, as the
Fig. 4 model 30 ẍ + D_g ẋ + K_g x = 0 (M_g = 30 kg, eq. 5). Matching ω² = K_g/M_g = 40 s⁻²
gives k_θ = 40 I + m g ℓ, and ζ = D_g/(2√(K_g M_g)) = 0.079 gives c_θ = 2 ζ ω I = (D_g/M_g) I.
With I ≈ 9.3 kg m²: k_θ ≈ 370 + 164 ≈ 534 N m/rad, c_θ ≈ 9.3 N m s/rad. The robust closed loop
is softer than a held motor side (the COG law's 2500/100 gains and the bushes are in series),
so this first guess rang at 5.4 rad/s (K_g ≈ 870 N/m). Tuning on the Fig. 3 identification of
the simulated robot (``flexbiped identify``) gave the defaults k_θ = 650 N m/rad,
c_θ = 10.3 N m s/rad: K_g = 1191 N/m, D_g = 29.6 N s/m (eq. 5: 1200, 30).
"""

from __future__ import annotations

import mujoco
import numpy as np

from flexbiped.model.imu import add_foot_gyros, add_imu
from flexbiped.model.inertia import box_inertia, rod_inertia
from flexbiped.model.names import FLOOR, LASER_SITES, LEG_JOINTS, NOMINAL_KEY, PELVIS, SIDES
from flexbiped.model.terrain import add_terrain
from flexbiped.params import LaserParams, RobotParams
from flexbiped.params.terrain import TerrainSpec

_Y = [0.0, 1.0, 0.0]
_X = [1.0, 0.0, 0.0]
_Z = [0.0, 0.0, 1.0]
#: contype/conaffinity: bushes (1) and robot bodies (2) both touch the floor, never each other.
_BUSH, _BODY, _FLOOR_AFF = 1, 2, 3
#: Half size of the floor plane in x and y [m]: 200 steps of at most 0.5 m (GaitParams) plus
#: the beams' 0.5 m lead stay on it.
FLOOR_HALF_SIZE = 105.0
_RANGES = {
    "hip_yaw": (-0.6, 0.6), "hip_roll": (-0.6, 0.6), "hip_pitch": (-2.0, 0.9),
    "knee": (0.0, 2.6), "ankle_pitch": (-1.3, 1.0), "ankle_roll": (-0.6, 0.6),
}
_AXES = {
    "hip_yaw": _Z, "hip_roll": _X, "hip_pitch": _Y, "knee": _Y, "ankle_pitch": _Y,
    "ankle_roll": _X,
}


def bush_offsets(r: RobotParams) -> np.ndarray:
    """(4, 3) centres of a foot's four sphere bushes in its sole frame [m] (x forward from the
    hinge axis, z up from the sole plane): heel-right, heel-left, toe-right, toe-left, each
    ``bush_radius + 2 mm`` inside the sole's outline. A sphere meets the floor directly below
    its centre, so these are the foot's contact points (``analysis.support_polygon``)."""
    inset = r.bush_radius + 0.002
    return np.array([[bx, by, r.bush_radius]
                     for bx in (-r.heel_length + inset, r.foot_length - r.heel_length - inset)
                     for by in (-r.foot_width / 2 + inset, r.foot_width / 2 - inset)])


def _link(parent, name, pos, mass, inertia, ipos=(0.0, 0.0, 0.0)):
    b = parent.add_body(name=name, pos=list(pos))
    b.explicitinertial = True
    b.mass = mass
    b.ipos = list(ipos)
    b.inertia = list(inertia)
    return b


def _body_geom(body, **kw):
    g = body.add_geom(**kw)
    g.contype, g.conaffinity = _BODY, 0
    g.group = 1
    return g


def _add_leg(spec: mujoco.MjSpec, pelvis, side: str, r: RobotParams) -> None:
    sign = -1.0 if side == "right" else 1.0
    y_hip = sign * r.hip_width / 2
    limits = {
        "hip_yaw": r.torque_limit_hip_yaw, "hip_roll": r.torque_limit_hip_roll,
        "hip_pitch": r.torque_limit_hip_pitch, "knee": r.torque_limit_knee,
        "ankle_pitch": r.torque_limit_ankle_pitch, "ankle_roll": r.torque_limit_ankle_roll,
    }

    def joint(body, jname):
        j = body.add_joint(name=f"{side}_{jname}", type=mujoco.mjtJoint.mjJNT_HINGE)
        j.axis = _AXES[jname]
        j.range = list(_RANGES[jname])
        j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        j.armature = r.armature
        j.frictionloss = r.joint_friction
        j.damping = [r.joint_damping, 0.0, 0.0]
        a = spec.add_actuator(name=f"{side}_{jname}", target=f"{side}_{jname}")
        a.trntype = mujoco.mjtTrn.mjTRN_JOINT
        a.gainprm[0] = 1.0
        a.ctrlrange = [-limits[jname], limits[jname]]
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        return j

    small = box_inertia(r.hip_yaw_mass, 0.03, 0.03, 0.03)
    yaw = _link(pelvis, f"{side}_hip_yaw_link", (0, y_hip, 0), r.hip_yaw_mass, small)
    joint(yaw, "hip_yaw")
    roll = _link(yaw, f"{side}_hip_roll_link", (0, 0, 0), r.hip_roll_mass,
                 box_inertia(r.hip_roll_mass, 0.03, 0.03, 0.03))
    joint(roll, "hip_roll")
    thigh = _link(roll, f"{side}_thigh", (0, 0, 0), r.thigh_mass,
                  rod_inertia(r.thigh_mass, 0.05, r.thigh_length), (0, 0, -r.thigh_length / 2))
    joint(thigh, "hip_pitch")
    _body_geom(thigh, type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.04, 0, 0],
               fromto=[0, 0, -0.05, 0, 0, -r.thigh_length + 0.05], rgba=[0.6, 0.6, 0.7, 1])
    shank = _link(thigh, f"{side}_shank", (0, 0, -r.thigh_length), r.shank_mass,
                  rod_inertia(r.shank_mass, 0.04, r.shank_length), (0, 0, -r.shank_length / 2))
    joint(shank, "knee")
    _body_geom(shank, type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.035, 0, 0],
               fromto=[0, 0, -0.04, 0, 0, -r.shank_length + 0.04], rgba=[0.6, 0.6, 0.7, 1])
    ankle = _link(shank, f"{side}_ankle_link", (0, 0, -r.shank_length), r.ankle_mass,
                  box_inertia(r.ankle_mass, 0.03, 0.03, 0.02))
    joint(ankle, "ankle_pitch")
    drop = r.ankle_height - r.hinge_height
    bracket = _link(ankle, f"{side}_ankle_bracket", (0, 0, 0), r.bracket_mass,
                    box_inertia(r.bracket_mass, 0.03, 0.03, drop / 2), (0, 0, -drop / 2))
    joint(bracket, "ankle_roll")
    _body_geom(bracket, type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.025, 0.025, drop / 2],
               pos=[0, 0, -drop / 2], rgba=[0.4, 0.4, 0.4, 1])
    # Foot below the passive hinge; its frame sits on the hinge axis.
    fx = r.foot_length / 2 - r.heel_length  # foot centre ahead of the hinge
    h = r.hinge_height
    plate_bottom = 1.5 * r.bush_radius
    foot = _link(bracket, f"{side}_foot", (0, 0, -drop), r.foot_mass,
                 box_inertia(r.foot_mass, r.foot_length / 2, r.foot_width / 2, 0.01),
                 (fx, 0, -h + plate_bottom + 0.01))
    flex = foot.add_joint(name=f"{side}_ankle_flex", type=mujoco.mjtJoint.mjJNT_HINGE)
    flex.axis = _Y
    flex.stiffness = [r.ankle_stiffness * r.ankle_stiffness_scale, 0.0, 0.0]
    flex.damping = [r.ankle_damping * r.ankle_damping_scale, 0.0, 0.0]
    flex.armature = 1e-3
    flex.range = [-0.35, 0.35]
    flex.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    plate = foot.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX,
                          size=[r.foot_length / 2, r.foot_width / 2, 0.01],
                          pos=[fx, 0, -h + plate_bottom + 0.01], rgba=[0.25, 0.25, 0.3, 1])
    plate.contype, plate.conaffinity, plate.group = 0, 0, 1
    # the bush centres, in the sole frame (the sole site lies h below the hinge axis)
    for (ix, iy), (bx, by, bz) in zip(((0, 0), (0, 1), (1, 0), (1, 1)), bush_offsets(r),
                                      strict=True):
        g = foot.add_geom(name=f"{side}_bush_{ix}{iy}", type=mujoco.mjtGeom.mjGEOM_SPHERE,
                          size=[r.bush_radius, 0, 0], pos=[bx, by, -h + bz],
                          rgba=[0.1, 0.1, 0.1, 1])
        g.contype, g.conaffinity = _BUSH, 0
        g.solref = [r.bush_timeconst, r.bush_dampratio]
        g.friction = [r.friction, 0.005, 0.0001]
        g.condim = 3
    foot.add_site(name=f"{side}_sole", pos=[0, 0, -h], size=[0.01, 0, 0], rgba=[1, 0, 0, 1])


def build_spec(robot: RobotParams, laser: LaserParams, timestep: float = 0.001,
               laser_z: float = 0.03, terrain: TerrainSpec | None = None,
               seed: int = 0) -> mujoco.MjSpec:
    """The robot as an MjSpec (no keyframe); ``laser_z``: beam sources above the hip point [m];
    ``terrain``: the world's ground beyond the level floor (``model.terrain``; ``None`` or
    flat: the floor only — always so for the controller's own model), ``seed`` its heights."""
    r = robot
    spec = mujoco.MjSpec()
    spec.modelname = "flexbiped"
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.compiler.autolimits = True
    spec.compiler.degree = False  # joint ranges are given in radians (MjSpec defaults to degrees)
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 720
    wb = spec.worldbody
    # A rangefinder sees a plane only within its size: the floor reaches FLOOR_HALF_SIZE in
    # every direction, past any walk the gait parameters allow (GaitParams caps the length).
    floor = wb.add_geom(name=FLOOR, type=mujoco.mjtGeom.mjGEOM_PLANE,
                        size=[FLOOR_HALF_SIZE, FLOOR_HALF_SIZE, 0.1],
                        rgba=[0.85, 0.85, 0.8, 1])
    floor.contype, floor.conaffinity = 1, _FLOOR_AFF
    floor.friction = [r.friction, 0.005, 0.0001]
    if terrain is not None:
        add_terrain(spec, floor, terrain, seed, (1, _FLOOR_AFF), [r.friction, 0.005, 0.0001],
                    FLOOR_HALF_SIZE)
    wb.add_light(pos=[0, -1, 3], dir=[0, 0.3, -1])
    tx, ty, tz = r.torso_size
    pelvis = _link(wb, PELVIS, (0, 0, 0.7), r.torso_mass,
                   box_inertia(r.torso_mass, tx, ty, tz), (0, 0, r.torso_com_height))
    pelvis.add_freejoint(name="root")
    _body_geom(pelvis, type=mujoco.mjtGeom.mjGEOM_BOX, size=[tx, ty, tz],
               pos=[0, 0, r.torso_com_height], rgba=[0.3, 0.5, 0.8, 1])
    fo = laser.forward_offset
    _body_geom(pelvis, type=mujoco.mjtGeom.mjGEOM_BOX,
               size=[(fo - tx) / 2 + 0.02, laser.spacing / 2 + 0.02, 0.01],
               pos=[(fo + tx) / 2, 0, laser_z + 0.02], rgba=[0.5, 0.5, 0.5, 1])
    pelvis.add_site(name="pelvis_push", pos=[0, 0, 0], size=[0.01, 0, 0])
    if r.payload_mass > 0:  # world-only mismatch: an unmodelled mass at the torso COM
        _link(pelvis, "payload", (0, 0, r.torso_com_height), r.payload_mass,
              box_inertia(r.payload_mass, 0.05, 0.05, 0.05))
    # Rangefinders measure along the site's +z: turn it to point down (180° about x), then
    # pitch it by the mount error (positive: beams tilted forward, a rotation of −ε about y).
    beam_quat = np.zeros(4)
    e = r.laser_mount_pitch_error
    mujoco.mju_mulQuat(beam_quat, np.array([np.cos(-e / 2), 0.0, np.sin(-e / 2), 0.0]),
                       np.array([0.0, 1.0, 0.0, 0.0]))
    for name, y in zip(LASER_SITES, (laser.spacing / 2, -laser.spacing / 2), strict=True):
        pelvis.add_site(name=name, pos=[fo, y, laser_z], quat=beam_quat.tolist(),
                        size=[0.012, 0, 0], rgba=[1, 0.1, 0.1, 1])
        sensor = spec.add_sensor(name=name, type=mujoco.mjtSensor.mjSENS_RANGEFINDER,
                                 objtype=mujoco.mjtObj.mjOBJ_SITE, objname=name)
        sensor.intprm[0] = 1  # one ray (what the MJCF parser sets by default)
    add_imu(spec, pelvis)  # beyond the paper: gyro + accelerometer (model.imu)
    for side in SIDES:
        _add_leg(spec, pelvis, side, r)
    add_foot_gyros(spec, (spec.body("right_foot"), spec.body("left_foot")),
                   (0.0, 0.0, -r.hinge_height))  # every model carries them (model.imu)
    return spec


def build_model(robot: RobotParams, laser: LaserParams, z_g: float = 0.56,
                timestep: float = 0.001, terrain: TerrainSpec | None = None,
                seed: int = 0) -> tuple[mujoco.MjSpec, mujoco.MjModel]:
    """Compile the robot with the laser height set for the nominal posture and a ``nominal``
    keyframe (both feet on the floor, at rest, COG ``z_g`` high); ``terrain``, ``seed``: see
    :func:`build_spec` (the world's model only).

    Returns:
        (spec, model); ``spec.to_xml()`` is a self-contained MJCF.
    """
    from flexbiped.model.posture import double_stance_qpos

    spec = build_spec(robot, laser, timestep)
    model = spec.compile()
    qpos = double_stance_qpos(model, robot, z_g)
    pelvis_z = float(qpos[2])
    laser_z = laser.height - pelvis_z
    spec = build_spec(robot, laser, timestep, laser_z=laser_z, terrain=terrain, seed=seed)
    key = spec.add_key(name=NOMINAL_KEY)
    key.qpos = qpos.tolist()
    key.qvel = [0.0] * (model.nv)
    key.ctrl = [0.0] * model.nu
    model = spec.compile()
    return spec, model


def joint_qpos_index(model: mujoco.MjModel, name: str) -> int:
    """qpos address of a named hinge joint."""
    return int(model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)])


def leg_joint_names(side: str) -> list[str]:
    """The six actuated joints of one leg in the paper's order."""
    return [f"{side}_{j}" for j in LEG_JOINTS]

