"""A can standing on a tin seen only as a band around the can's base rests on it; an item
whose feet a lower item in front hides does not. A small piece of another colour beside a
large segment is no fragment of it."""

from __future__ import annotations

import numpy as np

from ipack.perception.geometry import _band_support
from ipack.perception.segment import Cues, merge


def _can(rng: np.random.Generator, x0: float = 0.0, base: float = 0.06) -> np.ndarray:
    """Points on the front half of an upright can (r 3 cm) from ``base`` up to 0.15 m."""
    a = rng.uniform(-np.pi / 2, np.pi / 2, 1500)
    z = rng.uniform(base, 0.15, 1500)
    return np.c_[x0 + 0.03 * np.cos(a), 0.03 * np.sin(a), z]


def test_a_can_rests_on_a_tin_seen_as_a_band_around_its_base():
    rng = np.random.default_rng(0)
    can = _can(rng)
    a, r = rng.uniform(-0.7, 0.7, 600), rng.uniform(0.032, 0.045, 600)  # 80 degrees of the ring
    tin = np.c_[r * np.cos(a), r * np.sin(a), np.full(600, 0.05)]
    assert _band_support(can, tin, 0.05)


def test_a_lower_box_in_front_of_an_item_whose_feet_it_hides_is_no_support():
    rng = np.random.default_rng(1)
    can = _can(rng, base=0.07)  # seen from 7 cm up: the box in front hides its feet
    x, y = rng.uniform(0.05, 0.13, 800), rng.uniform(-0.05, 0.05, 800)  # its top, 2 cm away
    box = np.c_[x, y, np.full(800, 0.05)]
    assert not _band_support(can, box, 0.05)
    standing = _can(rng, base=0.0)  # an item on the table beside a tin
    a, r = rng.uniform(-0.7, 0.7, 600), rng.uniform(0.032, 0.045, 600)
    assert not _band_support(standing, np.c_[r * np.cos(a), r * np.sin(a), np.full(600, 0.05)], 0.05)


def _two_segments(small_lab: tuple[float, float, float]) -> np.ndarray:
    H, W = 80, 80
    lab = np.ones((H, W), int)
    lab[30:42, 30:42] = 2  # 144 px: under 8 % of the 6256 px around it
    colour = np.zeros((H, W, 3))
    colour[...] = (45.0, 60.0, 45.0)  # red
    colour[lab == 2] = small_lab
    zeros = np.zeros((H, W))
    c = Cues(
        jump=np.zeros((H, W), bool),
        measured=np.ones((H, W), bool),
        conv_h=zeros,
        conv_v=zeros,
        colour=zeros,
        lab=colour,
    )
    return merge(lab, c, min_pixels=150)


def test_a_small_piece_of_another_colour_is_no_fragment_of_its_large_neighbour():
    assert len(np.unique(_two_segments((75.0, 0.0, -5.0)))) == 2  # grey beside red: two items
    assert len(np.unique(_two_segments((40.0, 55.0, 42.0)))) == 1  # a shaded strip of it: one
