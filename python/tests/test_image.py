"""The image as NumPy without a copy, the display transform, and writing files."""
import gc

import numpy as np
import pytest

import neumann


def test_image_is_a_view_of_the_render(furnace):
    r = furnace.render(spp=1)
    a = r.image
    b = r.image
    assert a.dtype == np.float32 and a.flags["C_CONTIGUOUS"] and not a.flags["OWNDATA"]
    assert a.base is r  # the Render object keeps the pixels alive
    assert np.shares_memory(a, b)
    a[0, 0] = (7.0, 8.0, 9.0)
    assert tuple(b[0, 0]) == (7.0, 8.0, 9.0)
    del r, b
    gc.collect()
    assert tuple(a[0, 0]) == (7.0, 8.0, 9.0) and a.shape == (64, 64, 3)


def test_tonemapped_applies_the_exposure(furnace):
    # furnace.json: tonemap none, exposure -0.1 stops.
    r = furnace.render(spp=4)
    shown = r.tonemapped()
    assert not np.shares_memory(shown, r.image)
    np.testing.assert_allclose(shown, np.minimum(r.image * 2.0 ** -0.1, 1.0), rtol=1e-6)
    furnace.exposure = 1.0
    shown = furnace.render(spp=4).tonemapped()
    assert np.all(shown[:4, :4] == 1.0)  # 2 x 1 clamps to 1 on the display


def test_write_exr_is_lossless(furnace, tmp_path):
    furnace.set_albedo("white", 0.5)
    r = furnace.render(spp=4)
    path = tmp_path / "f.exr"
    r.write(str(path))
    assert np.array_equal(neumann.read_image(str(path)), r.image)
    r.write(str(tmp_path / "f.pfm"))
    assert np.array_equal(neumann.read_image(str(tmp_path / "f.pfm")), r.image)


def test_write_png_is_the_tonemapped_image(furnace, tmp_path):
    furnace.set_albedo("white", 0.25)
    r = furnace.render(spp=4)
    path = tmp_path / "f.png"
    r.write(str(path))
    back = neumann.read_image(str(path))  # decoded from sRGB to linear
    assert back.shape == (64, 64, 3)

    def srgb(x):
        x = np.clip(x, 0, 1)
        return np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)

    assert np.max(np.abs(srgb(back) - srgb(r.tonemapped()))) <= 0.5 / 255 + 1e-6
    # The environment's corner: radiance 1 shown at exposure -0.1 stops.
    assert back[0, 0, 0] == pytest.approx(2.0 ** -0.1, abs=0.01)


def test_write_refuses_unknown_formats_and_bad_paths(furnace, tmp_path):
    r = furnace.render(spp=1)
    with pytest.raises(neumann.ParamError, match="unsupported output format '.tiff'"):
        r.write(str(tmp_path / "x.tiff"))
    with pytest.raises(RuntimeError, match="nofolder"):
        r.write(str(tmp_path / "nofolder" / "x.exr"))


def test_read_image_of_a_missing_file(tmp_path):
    with pytest.raises(RuntimeError, match="missing.exr"):
        neumann.read_image(str(tmp_path / "missing.exr"))
