"""What the compiled robot is: masses, heights, ankle flexibility and sensor geometry.

Every number is measured on the compiled model (body masses, joint stiffness, site poses
after forward kinematics), not echoed from the parameters, so it checks what MuJoCo will
simulate. ``flexbiped model`` prints it; the report's model stage records it.
"""

from __future__ import annotations

from typing import Any


def model_summary(model: Any) -> dict[str, Any]:
    """Masses, heights, ankle flexibility and sensor geometry of a compiled robot.

    Args:
        model: ``mujoco.MjModel`` from ``build_model`` (with the ``nominal`` keyframe).

    Returns:
        A JSON-ready dict; lengths [m], masses [kg], k_θ [N m/rad], c_θ [N m s/rad].
        ``lever_l`` is eq. (3)'s signed l = x_sensor − x_hinge (right, support foot) in the
        nominal posture; ``cog_above_hinge`` is ℓ of eq. (4).
    """
    import mujoco
    import numpy as np

    from flexbiped.model.names import (
        FLEX_JOINTS,
        FLOOR,
        FOOT_BODIES,
        LASER_SITES,
        NOMINAL_KEY,
        PELVIS,
        SOLE_SITES,
    )
    from flexbiped.sim.sensors import beam_hits

    data = mujoco.MjData(model)
    pelvis = model.body(PELVIS).id
    soles = [model.site(s).id for s in SOLE_SITES]
    lasers = [model.site(s).id for s in LASER_SITES]
    flex = [model.joint(j) for j in FLEX_JOINTS]

    # Upright: every joint at zero, pelvis at the identity orientation.
    data.qpos[:] = 0.0
    data.qpos[3] = 1.0
    mujoco.mj_kinematics(model, data)
    hip_upright = data.xpos[pelvis][2] - data.site_xpos[soles, 2].mean()

    mujoco.mj_resetDataKeyframe(model, data, model.key(NOMINAL_KEY).id)
    mujoco.mj_forward(model, data)
    sole_z = data.site_xpos[soles, 2].mean()
    laser_pos = data.site_xpos[lasers]
    hinge = data.xanchor[[j.id for j in flex]]
    foot = model.body(FOOT_BODIES[0]).id
    plate = [g for g in range(model.ngeom) if model.geom_bodyid[g] == foot
             and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX]
    hits = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) if g >= 0 else None
            for g in beam_hits(model, data)]
    com = data.subtree_com[pelvis]
    total = float(model.body_subtreemass[0])
    return {
        "total_mass": total,
        "mass_above_hinge": total - float(model.body_subtreemass[foot]),
        "hip_height_upright": float(hip_upright),
        "hip_height_nominal": float(data.xpos[pelvis][2] - sole_z),
        "cog_nominal": com.tolist(),
        "cog_height_nominal": float(com[2] - sole_z),
        "hinge_height": float(hinge[:, 2].mean() - sole_z),
        "cog_above_hinge": float(com[2] - hinge[:, 2].mean()),
        "laser_height": float(laser_pos[:, 2].mean() - sole_z),
        "laser_spacing": float(np.linalg.norm(laser_pos[0] - laser_pos[1])),
        "laser_readings_nominal": data.sensordata[model.sensor_adr[
            [model.sensor(s).id for s in LASER_SITES]]].tolist(),
        "laser_beam_hits": hits,
        "laser_beams_see_floor_only": hits == [FLOOR, FLOOR],
        "lever_l": float(laser_pos[:, 0].mean() - hinge[0, 0]),
        "ankle_stiffness": float(model.jnt_stiffness[flex[0].id]),
        "ankle_damping": float(model.dof_damping[flex[0].dofadr[0]]),
        "foot_length": float(2 * model.geom_size[plate[0], 0]) if plate else None,
        "joints": [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
                   for j in model.actuator_trnid[:, 0]],
        "passive_joints": list(FLEX_JOINTS),
        "torque_limits": model.actuator_ctrlrange[:, 1].tolist(),
        "nq": int(model.nq), "nv": int(model.nv), "nu": int(model.nu),
        "timestep": float(model.opt.timestep),
    }
