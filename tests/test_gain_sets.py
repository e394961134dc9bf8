"""Gain sets of Table I: robust, paper (eq. 29 exactly), gravity-aware (flexbiped)."""

import math

import numpy as np
import pytest

from flexbiped.control.gain_sets import GainSet, gain_set
from flexbiped.errors import ConfigError
from flexbiped.params import Config, with_overrides


def test_robust_is_table_one():
    g = gain_set("robust", Config())
    assert isinstance(g, GainSet) and g.name == "robust"
    np.testing.assert_array_equal(g.K_gp, [2500, 2500, 2500])
    np.testing.assert_array_equal(g.K_gv, [100, 100, 100])
    assert g.K_r == 0.0


def test_paper_is_eq29_exactly():
    g = gain_set("paper", Config())
    wa = math.sqrt(1200 / 30)
    np.testing.assert_allclose(g.K_gp, [wa**2, 2500, 2500], rtol=1e-12)
    np.testing.assert_allclose(g.K_gv, [4 * wa, 100, 100], rtol=1e-12)
    assert g.K_r == pytest.approx(4 / 30, rel=1e-12)


def test_gravity_aware_is_gravity_aware():
    cfg = with_overrides(Config(), {"pendulum_length": 0.4})
    g = gain_set("gravity-aware", cfg)
    wa2, gl = 40.0, 9.81 / 0.4
    KrKg = 4 * wa2**2 / (wa2 + gl)
    np.testing.assert_allclose(g.K_gp, [5 * wa2 - KrKg, 2500, 2500], rtol=1e-12)
    np.testing.assert_allclose(g.K_gv, [4 * math.sqrt(wa2), 100, 100], rtol=1e-12)
    assert g.K_r == pytest.approx(KrKg / 1200, rel=1e-12)
    assert gain_set("gravity-aware", Config()).K_gp[0] == pytest.approx(92.65, abs=0.01)


def test_params_flow_through():
    cfg = with_overrides(Config(), {"K_gp_robust": [900.0, 1600.0, 400.0],
                                    "K_gv_robust": [60.0, 80.0, 40.0],
                                    "mass": 20.0, "stiffness": 2000.0})
    r, p = gain_set("robust", cfg), gain_set("paper", cfg)
    np.testing.assert_array_equal(r.K_gp, [900, 1600, 400])
    np.testing.assert_allclose(p.K_gp, [100.0, 1600, 400])
    np.testing.assert_allclose(p.K_gv, [40.0, 80, 40])
    assert p.K_r == pytest.approx(0.2)


@pytest.mark.parametrize("name", ["robust", "paper", "gravity-aware"])
def test_K_r_override(name):
    cfg = with_overrides(Config(), {"K_r": 0.05})
    assert gain_set(name, cfg).K_r == 0.05


def test_unknown_name():
    with pytest.raises(ConfigError, match="'stiff'.*robust, paper, gravity-aware"):
        gain_set("stiff", Config())


def test_arrays_are_read_only():
    g = gain_set("paper", Config())
    with pytest.raises(ValueError):
        g.K_gp[0] = 1.0
