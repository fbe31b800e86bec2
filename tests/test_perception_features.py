"""Tests of the multi-scale patch features: geometry, padding, layout and settings."""
import cv2
import numpy as np
import pytest

from perception import PatchFeatures


def _random_image(seed=0, shape=(120, 160, 3)):
    return np.random.default_rng(seed).integers(0, 256, shape, dtype=np.uint8)


def test_default_dimension_is_the_papers():
    """Four sizes of 31×31×3 give 11,532 values per candidate, as float32."""
    pf = PatchFeatures()
    X = pf.compute(_random_image(shape=(480, 640, 3)), np.array([[320, 240], [0, 0]]))
    assert pf.dim == 11532 and X.shape == (2, 11532) and X.dtype == np.float32
    assert 0.0 <= X.min() and X.max() <= 1.0


def test_unscaled_patch_is_the_exact_crop():
    """With size == out the patch is exactly the image window centred on the pixel."""
    rgb = _random_image()
    pf = PatchFeatures(sizes=(31,))
    px = np.array([[40, 30], [100, 70], [15, 15]])
    P = pf.patches(pf.compute(rgb, px))
    for i, (u, v) in enumerate(px):
        assert np.array_equal(np.rint(P[i, 0] * 255), rgb[v - 15:v + 16, u - 15:u + 16])


def test_scaled_patch_matches_resizing_the_patch():
    """A large-size window equals the source patch resized to 31×31 (up to rounding)."""
    yy, xx = np.mgrid[0:240, 0:320]
    smooth = np.stack([128 + 100 * np.sin(xx / 17.0), 128 + 100 * np.cos(yy / 13.0),
                       (xx + yy) % 256 * 0 + 90], axis=2).astype(np.uint8)
    pf = PatchFeatures(sizes=(93,))
    u, v = 160, 120
    got = pf.patches(pf.compute(smooth, np.array([[u, v]])))[0, 0]
    crop = smooth[v - 46:v + 47, u - 46:u + 47]
    want = cv2.resize(crop, (31, 31), interpolation=cv2.INTER_AREA) / 255.0
    assert np.abs(got - want).mean() < 0.02


def test_known_pattern_lands_where_it_should():
    """A bright dot 20 px right of and 10 px above the candidate appears scaled by 31/81."""
    rgb = np.zeros((200, 200, 3), np.uint8)
    rgb[88:93, 118:123] = 255                            # dot centred at (u=120, v=90)
    pf = PatchFeatures(sizes=(81,))
    patch = pf.patches(pf.compute(rgb, np.array([[100, 100]])))[0, 0].sum(axis=2)
    r, c = np.unravel_index(np.argmax(patch), patch.shape)
    assert abs(c - (15 + 20 * 31 / 81)) <= 1 and abs(r - (15 - 10 * 31 / 81)) <= 1


def test_replicate_padding_repeats_the_border():
    """Replicate padding: a window at the corner repeats the edge pixels; far out, the corner."""
    rgb = _random_image(1)
    pf = PatchFeatures(sizes=(31,), padding="replicate")
    P = pf.patches(pf.compute(rgb, np.array([[0, 0], [-500, -500]])))
    corner = rgb[0, 0] / np.float32(255)
    assert np.allclose(P[0, 0, :16, :16], corner)              # above-left of the image
    assert np.allclose(P[0, 0, 0, 15:], rgb[0, :16] / 255.0)   # above: the first row repeated
    assert np.allclose(P[1, 0], corner)


def test_constant_padding_is_mid_grey():
    """Constant padding fills everything outside the image with the grey pad value."""
    rgb = _random_image(2)
    pf = PatchFeatures(sizes=(31,), padding="constant", pad_value=0.5)
    P = pf.patches(pf.compute(rgb, np.array([[0, 0], [10_000, 50]])))
    grey = 128 / 255.0
    assert np.allclose(P[0, 0, :15, :], grey) and np.allclose(P[0, 0, :, :15], grey)
    assert np.allclose(P[0, 0, 15:, 15:], rgb[:16, :16] / 255.0)
    assert np.allclose(P[1], grey)


def test_settings_round_trip_and_validation():
    """to_dict/from_dict rebuilds an equal extractor; bad settings raise ValueError."""
    pf = PatchFeatures(sizes=(61, 121, 241, 481), padding="constant")
    assert PatchFeatures.from_dict(pf.to_dict()) == pf and pf.dim == 11532
    with pytest.raises(ValueError, match="'out' parameter"):
        PatchFeatures(out=30)
    with pytest.raises(ValueError, match="'padding' parameter"):
        PatchFeatures(padding="mirror")


def test_output_buffer_is_filled_in_place():
    """compute(out=...) writes the same values into the given buffer and returns it."""
    rgb = _random_image(3)
    pf = PatchFeatures(sizes=(31, 61))
    px = np.array([[5, 5], [80, 60], [159, 119]])
    out = np.full((3, pf.dim), -1.0, np.float32)
    assert pf.compute(rgb, px, out=out) is out
    assert np.array_equal(out, pf.compute(rgb, px))
    with pytest.raises(ValueError, match="out must be"):
        pf.compute(rgb, px, out=np.empty((2, pf.dim), np.float32))
