"""The report's sensing section (issue 14, beyond the paper): the fused estimator, the
sensing-to-actuation delay study and the fault ladder, one table row per walk
(``report.sensing_runs``)."""

from __future__ import annotations

from typing import Any

from flexbiped.report.document import Bullets, Paragraph, Section, Table
from flexbiped.report.format import DASH, finite, mm, seconds


def _travel(r: dict[str, Any]) -> str:
    planned = r.get("planned_distance")
    done = r.get("travelled_distance")
    if not (finite(planned) and finite(done)) or planned <= 0:
        return DASH
    return f"{done:.3f} m ({100.0 * done / planned:.0f} %)"


def _fell(r: dict[str, Any]) -> str:
    return f"FELL at {r['fall_time']:.2f} s" if r["fell"] else "no"


def _mode(r: dict[str, Any]) -> str:
    mode = r.get("final_mode") or DASH
    stop = r.get("safe_stop_time")
    return f"{mode}; safe stop at {seconds(stop)}" if finite(stop) else mode


def sensing(s: dict[str, Any]) -> Section:
    """The sensing table: each delay and fault against fell / steps / travel / band RMS /
    final mode / estimate error."""
    rows_in = s["sensing"]
    sec = Section("sensing", "Beyond the paper: real sensing — delay, IMU fusion, sensor faults")
    sec.blocks.append(Paragraph(
        "The paper's figures above use the paper's sensing: the two lasers alone (eqs. 1–4) "
        "and no sensing-to-actuation delay (`sim.sensor_delay` = 0; flexbiped's default is "
        "one control period, 1 ms). A real loop is late and its sensors fail. These "
        "walks (the gravity-aware gains, the same gait and belief as above) run the fused "
        "estimator — encoders, a pelvis IMU (BMI088-class gyro and accelerometer) and the "
        "lasers (`controller.estimator = \"fusion\"`) — with the controller designed for the "
        "delay in force (`control.delay_design`) and the degradation ladder two-lasers → "
        "laser-imu → imu → encoders, which ends, when no estimate can be trusted, in a safe "
        "stop (finish the step, stand in double support). Faults act from the time after "
        "`@` [s] to the end; the fault rows run at the default delay, one control period."))
    header = ["condition", "fell", "steps", "travel (of plan)", "Δx_g band RMS",
              "final mode", "estimate error RMS"]
    rows = []
    errors = []
    for key, r in rows_in.items():
        if r.get("error"):
            errors.append(f"{key}: {r['error']}")
            continue
        rows.append([r["label"], _fell(r), f"{r['steps_completed']} / {r['steps']}",
                     _travel(r), mm(r.get("band_rms_m"), 2), _mode(r),
                     mm(r.get("estimate_error_rms_m"), 2)])
    sec.blocks.append(Table(header, rows, (
        "Band RMS: the true Δx_g in the 0.6–1.6 Hz band while walking; estimate error: RMS "
        "of the controller's Δx_g minus the simulator's truth while walking (the truth is "
        "read for this metric only). Mode: the ladder's rung at the end of the run.")))
    if errors:
        sec.blocks.append(Paragraph("Rows that failed to run: " + "; ".join(errors) + ".",
                                    note=True))
    if s.get("quick"):
        sec.blocks.append(Paragraph(
            "--quick: the 2-step gait ends before t = 5 s, so only the delay rows 0 and 2 ms "
            "are run; the full run adds 1 and 4 ms and the six fault rows.", note=True))
    timeline = [f"{r['label']}: " + " → ".join(f"{m} ({t:.2f} s)" for t, m in
                                               r.get("mode_timeline") or [])
                for r in rows_in.values() if not r.get("error")]
    if timeline:
        sec.blocks.append(Bullets(["Mode timelines — " + timeline[0], *timeline[1:]]))
    return sec
