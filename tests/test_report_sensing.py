"""The reproduce report's sensing section (``report.sections_sensing``) from rows made by
``report.sensing_runs.row`` out of walk summaries with known numbers."""

from __future__ import annotations

from flexbiped.report import sensing_runs
from flexbiped.report.document import Table
from flexbiped.report.sections_sensing import sensing


def _summary(fell=False, stop=None, mode="two-lasers"):
    return {"fell": fell, "fall_time": 8.25 if fell else None, "steps_completed": 8,
            "steps": 8, "travelled_distance": 1.7, "planned_distance": 1.75,
            "final_mode": mode, "mode_timeline": [[0.0, "two-lasers"]],
            "safe_stop_time": stop, "saturated_periods": 0,
            "metrics": {"dx_g_true_band_rms_m": 0.00488, "dx_g_error_rms_m": 0.00044}}


def test_each_row_states_fell_steps_travel_band_mode_and_error():
    rows = {"delay_1": sensing_runs.row(sensing_runs.case("delay_1"), _summary()),
            "lasers_imu": sensing_runs.row(sensing_runs.case("lasers_imu"),
                                           _summary(stop=7.0, mode="encoders")),
            "lasers": sensing_runs.row(sensing_runs.case("lasers"), _summary(fell=True)),
            "dropout": {"error": "RuntimeError: boom"}}
    sec = sensing({"sensing": rows, "quick": False})
    table = next(b for b in sec.blocks if isinstance(b, Table))
    assert table.header == ["condition", "fell", "steps", "travel (of plan)",
                            "Δx_g band RMS", "final mode", "estimate error RMS"]
    assert table.rows[0] == ["delay 1 ms", "no", "8 / 8", "1.700 m (97 %)", "4.88 mm",
                             "two-lasers", "0.44 mm"]
    assert table.rows[1][5] == "encoders; safe stop at 7.00 s"
    assert table.rows[2][1] == "FELL at 8.25 s"
    assert len(table.rows) == 3  # the failed row is named below the table instead
    assert any("dropout: RuntimeError: boom" in getattr(b, "text", "") for b in sec.blocks)
