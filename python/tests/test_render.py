"""Rendering from Python: the furnace's analytic values, parameter changes that move the image the
predicted way, determinism, progress and cancellation, the GIL."""
import math
import threading
import time
import _thread

import numpy as np
import pytest

import neumann
from conftest import furnace_dict

# Fraction of the furnace image the sphere covers: radius 1 at distance 4 subtends a cone of
# half-angle asin(1/4), a disc of radius tan(asin(1/4)) = 1/sqrt(15) on the image plane at
# distance 1, whose square half-side is tan(fov / 2) with fov 40 degrees.
SPHERE_FRACTION = (math.pi / 15) / (2 * math.tan(math.radians(20))) ** 2


def mean_and_tolerance(img):
    """The image mean and 4 standard errors of it (pixels taken as independent samples)."""
    v = img.mean(axis=2).ravel().astype(np.float64)
    se = v.std(ddof=1) / math.sqrt(v.size)
    return v.mean(), max(4 * se, 1e-5)


def test_furnace_is_uniform_radiance(furnace):
    # Albedo 1 in an environment of radiance 1: every pixel's expectation is 1, sphere or not.
    r = furnace.render()
    img = r.image
    assert img.shape == (64, 64, 3) and img.dtype == np.float32
    mean, tol = mean_and_tolerance(img)
    assert abs(mean - 1.0) < tol, (mean, tol)
    assert r.spp == 16 and not r.cancelled


def test_environment_radiance_scales_the_image():
    s = neumann.from_dict(furnace_dict(radiance=2.5))
    mean, tol = mean_and_tolerance(s.render().image)
    assert abs(mean - 2.5) < 2.5 * tol, (mean, tol)


def test_albedo_change_gives_the_predicted_mean(furnace):
    # A convex diffuse sphere of albedo a seen in radiance 1 reflects exactly a (one bounce, then
    # the environment): the image mean is 1 - f (1 - a), f the sphere's share of the image.
    assert furnace.materials == ["white"]
    furnace.set_albedo("white", 0.5)
    assert furnace.albedo("white") == (0.5, 0.5, 0.5)
    img = furnace.render().image
    mean, tol = mean_and_tolerance(img)
    expected = 1 - SPHERE_FRACTION * 0.5
    assert abs(mean - expected) < tol, (mean, expected, tol)
    # The centre of the disc is the sphere (0.5), the corners the environment (1 exactly).
    centre = img[28:36, 28:36].mean(axis=2)
    assert abs(centre.mean() - 0.5) < 4 * centre.std(ddof=1) / 8 + 1e-4
    assert np.all(img[:4, :4] == 1.0)
    furnace.set_albedo("white", (1.0, 0.25, 0.5))
    img = furnace.render().image
    for c, a in enumerate((1.0, 0.25, 0.5)):
        m, tol = mean_and_tolerance(img[:, :, c:c + 1])
        assert abs(m - (1 - SPHERE_FRACTION * (1 - a))) < tol, (c, m, tol)


def test_max_depth_zero_shows_only_emitters(furnace):
    # Depth 0: the environment seen directly; the sphere is black. Mean 1 - f.
    furnace.max_depth = 0
    img = furnace.render().image
    mean, tol = mean_and_tolerance(img)
    assert abs(mean - (1 - SPHERE_FRACTION)) < tol, (mean, tol)
    assert np.all(img[32, 32] == 0)


def test_resolution_is_height_by_width(furnace):
    furnace.resolution = (48, 20)
    assert furnace.camera["resolution"] == (48, 20)
    img = furnace.render(spp=1).image
    assert img.shape == (20, 48, 3)
    # The sphere is in the middle of the wide image: the middle column is darker than the border
    # columns after lowering the albedo; a transposed view would not show it there.
    furnace.set_albedo("white", 0.0)
    img = furnace.render(spp=4).image
    assert img[10, 24].max() < 0.01 and np.all(img[:, 0] == 1.0)


def test_camera_change_moves_the_view(furnace):
    furnace.set_albedo("white", 0.0)
    furnace.set_camera(look_at=[0, 3, 0])  # looking well above the sphere: all environment
    assert furnace.camera["look_at"] == (0.0, 3.0, 0.0)
    assert np.all(furnace.render(spp=1).image == 1.0)
    furnace.set_camera(look_at=[0, 0, 0], fov=10)  # a narrow view filled by the sphere
    assert furnace.render(spp=1).image.max() < 0.01
    with pytest.raises(neumann.ParamError, match="fov"):
        furnace.set_camera(fov=180)
    with pytest.raises(neumann.ParamError, match="16384"):
        furnace.resolution = (0, 10)


def test_spp_and_seed_and_determinism(furnace):
    a = furnace.render(seed=7).image.copy()
    b = furnace.render(seed=7).image
    assert np.array_equal(a, b)
    furnace.set_albedo("white", 0.5)  # some noise, so that another seed gives other bits
    c = furnace.render(seed=7).image.copy()
    assert not np.array_equal(c, furnace.render(seed=8).image)
    furnace.spp = 4
    assert furnace.render().spp == 4
    assert furnace.render(spp=2).spp == 2


def test_thread_count_does_not_change_the_bits(furnace):
    furnace.set_albedo("white", 0.5)
    before = neumann.threads()
    try:
        neumann.set_threads(1)
        one = furnace.render().image.copy()
        neumann.set_threads(2)
        two = furnace.render().image
    finally:
        neumann.set_threads(0)
    assert np.array_equal(one, two)
    assert before >= 1


def test_integrator_and_its_parameters(furnace):
    assert furnace.integrator == "path"
    assert furnace.params == {"russian_roulette": True, "rr_depth": 3}
    furnace.set_param("rr_depth", 5)
    furnace.set_params(russian_roulette=False)
    assert furnace.params == {"russian_roulette": False, "rr_depth": 5}
    mean, tol = mean_and_tolerance(furnace.render().image)
    assert abs(mean - 1.0) < tol
    furnace.integrator = "ao"
    assert furnace.params == {"ao_distance": 0.0}  # the path parameters belong to path
    r = furnace.render(spp=2)
    assert r.stats["integrator"] == "ao"
    assert "ao" in neumann.integrators() and "bdpt" in neumann.integrators()
    with pytest.raises(neumann.ParamError, match="unknown integrator 'paht'"):
        furnace.integrator = "paht"


def test_progress_callback_is_called(furnace):
    furnace.spp = 64
    seen = []
    r = furnace.render(progress=seen.append)
    assert seen, "the callback was never called"
    assert all(set(p) >= {"fraction", "elapsed_s", "eta_s", "spp_done", "samples_per_second", "status"} for p in seen)
    assert seen[-1]["spp_done"] == 64 and seen[-1]["fraction"] == pytest.approx(1.0)
    assert [p["spp_done"] for p in seen] == sorted(p["spp_done"] for p in seen)
    assert r.spp == 64


# The renders below would take minutes; they must stop at once. Each also has a budget of
# BUDGET seconds, so that a broken cancellation shows as a render that ran out of time (not
# cancelled, slower than QUICK) instead of a hung test.
BUDGET, QUICK = 10, 5


def slow_scene():
    s = neumann.from_dict(furnace_dict(albedo=0.9, resolution=(256, 256)))
    s.spp = 1 << 16
    return s


def test_returning_false_cancels():
    s = slow_scene()
    calls = []

    def decline(p):
        calls.append(p)
        time.sleep(0.2)  # more progress comes meanwhile; a callback that declined never sees it
        return False

    t0 = time.monotonic()
    r = s.render(progress=decline, time=BUDGET)
    assert time.monotonic() - t0 < QUICK
    assert r.cancelled and r.spp < 1 << 16 and len(calls) == 1
    assert r.stats["cancelled"] is True
    assert r.image.shape == (256, 256, 3)


def test_exception_in_the_callback_cancels_and_propagates():
    s = slow_scene()

    def boom(p):
        raise ZeroDivisionError("from the callback")

    t0 = time.monotonic()
    with pytest.raises(ZeroDivisionError, match="from the callback"):
        s.render(progress=boom, time=BUDGET)
    assert time.monotonic() - t0 < QUICK
    # The scene is usable afterwards.
    assert s.render(spp=1).spp == 1


def test_cancel_from_another_thread_and_the_gil_is_released():
    s = slow_scene()
    ticks = []

    def other():
        while not ticks or ticks[-1] < 20:
            ticks.append(len(ticks) + 1)
            time.sleep(0.01)
        s.cancel()

    t = threading.Thread(target=other)
    t0 = time.monotonic()
    t.start()
    r = s.render(time=BUDGET)  # no callback: the render must still let the other thread run
    t.join()
    assert r.cancelled and time.monotonic() - t0 < QUICK
    assert len(ticks) >= 20


def test_keyboard_interrupt_cancels():
    s = slow_scene()
    threading.Timer(0.3, _thread.interrupt_main).start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        s.render(time=BUDGET)
    assert time.monotonic() - t0 < QUICK


def test_changes_are_refused_while_rendering():
    s = slow_scene()
    errors = []

    def poke(p):
        for f in (lambda: s.set_albedo("white", 0.1), lambda: setattr(s, "integrator", "ao"), lambda: s.render()):
            try:
                f()
            except RuntimeError as e:
                errors.append(str(e))
        return False

    s.render(progress=poke, time=BUDGET)
    assert len(errors) == 3 and all("render" in e for e in errors)


def test_statistics(furnace):
    r = furnace.render(spp=8)
    st = r.stats
    assert st["integrator"] == "path" and st["spp"] == 8
    assert st["samples"] == 64 * 64 * 8
    assert st["resolution"] == (64, 64)
    assert st["rays"] >= st["samples"]  # at least one camera ray per sample
    assert st["seconds"] > 0 and st["samples_per_second"] > 0 and st["threads"] >= 1
    assert st["invalid_samples"] == 0 and st["cancelled"] is False
    assert st["accel"] == "bvh"


def test_integrators_that_connect_to_the_camera_refuse_an_orthographic_one():
    d = furnace_dict(resolution=(16, 16), spp=1)
    d["camera"].update({"type": "orthographic", "extent": 3})
    d["camera"].pop("fov")
    s = neumann.from_dict(d)
    assert s.render().image.mean() > 0  # path renders it
    s.integrator = "bdpt"
    with pytest.raises(neumann.ParamError, match="orthographic"):
        s.render()


def test_set_material_changes_the_bsdf_type(furnace):
    # A smooth conductor of reflectance r without Fresnel in radiance 1 reflects exactly r on the
    # first bounce, then sees the environment: the sphere's pixels are r, the mean 1 - f (1 - r).
    assert furnace.material_type("white") == "diffuse"
    furnace.set_material("white", {"type": "conductor", "reflectance": [0.4, 0.4, 0.4]})
    assert furnace.material_type("white") == "conductor"
    img = furnace.render().image
    centre = img[28:36, 28:36]
    assert np.allclose(centre, 0.4, atol=1e-5), centre.min()  # a mirror: no noise at all
    mean, tol = mean_and_tolerance(img)
    expected = 1 - SPHERE_FRACTION * 0.6
    assert abs(mean - expected) < tol, (mean, expected, tol)
    # Back to diffuse with another albedo, through the same reader.
    furnace.set_material("white", {"type": "diffuse", "albedo": 0.25})
    assert furnace.albedo("white") == (0.25, 0.25, 0.25)
    mean, tol = mean_and_tolerance(furnace.render().image)
    assert abs(mean - (1 - SPHERE_FRACTION * 0.75)) < tol


def test_set_material_errors_are_the_scene_readers(furnace):
    with pytest.raises(neumann.SceneError, match=r"material white:\d+:\d+: error: unknown material type 'plastik'; did you mean 'plastic'"):
        furnace.set_material("white", {"type": "plastik"})
    with pytest.raises(neumann.SceneError, match=r"roughness"):
        furnace.set_material("white", {"type": "plastic", "roughness": 2})
    with pytest.raises(neumann.SceneError, match=r"unknown key 'albedoo'"):
        furnace.set_material("white", {"type": "diffuse", "albedoo": 0.5})
    with pytest.raises(neumann.SceneError, match=r"a texture cannot be set here"):
        furnace.set_material("white", {"type": "diffuse", "albedo": {"texture": "x.png"}})
    with pytest.raises(ValueError, match=r"unknown material 'whit'; did you mean 'white'"):
        furnace.set_material("whit", {"type": "diffuse"})
    assert furnace.material_type("white") == "diffuse"  # nothing changed by the refusals
