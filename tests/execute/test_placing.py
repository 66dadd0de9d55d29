"""Grasp and place geometry (pure numpy, no simulator)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ipack.execute.items import MAX_GRASP_WIDTH
from ipack.execute.placing import (
    MIN_GRASP_Z,
    adjusted_grasp,
    grasp_point,
    grasp_problem,
    hand_over_target,
    inside_container,
    turned_hand,
    turned_quarter,
    wrap,
    yaw_error_deg,
)
from ipack.perception.geometry import Measured
from ipack.perception.grasp import Grasp


def _meas(l: float, w: float, yaw: float = 0.0, centre: tuple[float, float] = (0.0, 0.0)) -> Measured:
    return Measured(dims=(l, w, 0.03), centre=centre, yaw=yaw, points=500)


def test_wrap_into_half_open_interval():
    assert wrap(3 * math.pi / 2, 2 * math.pi) == pytest.approx(-math.pi / 2)
    assert wrap(math.pi, 2 * math.pi) == pytest.approx(-math.pi)
    assert wrap(0.1, math.pi) == pytest.approx(0.1)


def test_grasp_problems_name_the_reason():
    g = Grasp(position=(0, 0, 0.02), yaw=0.0, width=MAX_GRASP_WIDTH + 0.005)
    assert "too wide for the gripper (80 mm)" == grasp_problem(g, 500)
    assert "too small" in (grasp_problem(Grasp((0, 0, 0.02), 0.0, 0.005), 500) or "")
    assert "too small" in (grasp_problem(Grasp((0, 0, 0.02), 0.0, 0.05), 29) or "")
    assert grasp_problem(Grasp((0, 0, 0.02), 0.0, 0.05), 30) is None


def test_round_footprints_are_closed_along_x():
    g = Grasp(position=(0.4, 0.1, 0.02), yaw=1.0, width=0.06)
    round_ = adjusted_grasp(g, _meas(0.066, 0.064))
    assert round_.yaw == 0.0 and round_.width == 0.064 and round_.position == g.position
    assert adjusted_grasp(g, _meas(0.10, 0.05)) is g


def test_grasp_point_never_scrapes_the_table():
    assert grasp_point(Grasp((0.4, 0.1, 0.002), 0.0, 0.05))[2] == MIN_GRASP_Z
    np.testing.assert_allclose(grasp_point(Grasp((0.4, 0.1, 0.03), 0.0, 0.05)), [0.4, 0.1, 0.03])


def test_hand_puts_the_item_centre_over_the_target_with_its_long_side_as_planned():
    # the item lies at 30 degrees with its centre at (0.5, 0); the hand grasped it 2 cm along
    # its long side from the centre, closing across it
    yaw_item = math.radians(30)
    offset = 0.02 * np.array([math.cos(yaw_item), math.sin(yaw_item)])
    g = Grasp(position=(0.5 + offset[0], offset[1], 0.02), yaw=yaw_item + math.pi / 2, width=0.05)
    meas = _meas(0.1, 0.05, yaw_item, (0.5, 0.0))
    target = np.array([0.3, 0.4])
    for orientation, planned in ((0, 0.0), (1, math.pi / 2)):
        xy, yaw, local = hand_over_target(target, g, g.yaw, meas, orientation)
        np.testing.assert_allclose(local, [0.02, 0.0], atol=1e-12)  # along the long side
        np.testing.assert_allclose(xy, target + 0.02 * np.array([math.cos(planned), math.sin(planned)]))
        assert wrap(yaw - (planned + math.pi / 2), 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
        xy2, yaw2, local2 = turned_hand(target, yaw, local, orientation)
        np.testing.assert_allclose(local2, -local)
        np.testing.assert_allclose(xy2, 2 * target - xy)  # the other side of the centre
        assert abs(wrap(yaw2 - yaw, 2 * math.pi)) == pytest.approx(math.pi)


def test_inside_container_tolerances():
    dims = (0.3, 0.2, 0.1)
    assert inside_container(np.array([0.15, 0.1, 0.02]), dims, 0.04)
    assert inside_container(np.array([-0.009, 0.1, 0.02]), dims, 0.04)
    assert not inside_container(np.array([-0.011, 0.1, 0.02]), dims, 0.04)
    assert not inside_container(np.array([0.15, 0.1, 0.131]), dims, 0.04)  # above the rim
    assert not inside_container(np.array([0.15, 0.1, -0.02]), dims, 0.04)  # under the floor


def test_yaw_errors_and_quarter_turns_are_modulo_180_degrees():
    assert yaw_error_deg(math.pi, 0) == pytest.approx(0.0, abs=1e-9)
    assert yaw_error_deg(math.radians(95), 1) == pytest.approx(5.0)
    assert yaw_error_deg(math.radians(-85), 1) == pytest.approx(5.0)
    assert turned_quarter(math.radians(60)) and not turned_quarter(math.radians(170))
