"""Loading from files and dicts, errors with file:line:col, parameter errors worded as `--param`."""
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import neumann
from conftest import FURNACE, ROOT, furnace_dict


def test_import_and_module_surface():
    assert neumann.__version__
    assert issubclass(neumann.SceneError, ValueError) and issubclass(neumann.ParamError, ValueError)
    assert "path" in neumann.describe_integrators()


def test_load_reads_the_file_settings():
    s = neumann.load(str(FURNACE))
    assert s.file.endswith("furnace.json")
    assert s.resolution == (256, 256) and s.spp == 64 and s.max_depth == 64
    assert s.sampler == "sobol" and s.tonemap == "none" and s.exposure == pytest.approx(-0.1)
    assert s.spheres == 1 and s.lights == 1 and s.triangles == 0
    cam = s.camera
    assert cam["position"] == (0.0, 0.0, 4.0) and cam["fov"] == pytest.approx(40)


def test_dict_scene_renders_the_same_bits_as_the_file(furnace):
    d = neumann.from_dict(furnace_dict(resolution=(64, 64), spp=16))
    assert np.array_equal(d.render().image, furnace.render().image)


def test_json_text_scene():
    s = neumann.from_json(json.dumps(furnace_dict(resolution=(8, 8), spp=1)))
    assert s.render().image.shape == (8, 8, 3)


def test_dict_scene_paths_resolve_against_base_dir(tmp_path):
    (tmp_path / "tri.obj").write_text("v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n")
    d = furnace_dict(resolution=(8, 8), spp=1)
    d["shapes"] = [{"type": "mesh", "file": "tri.obj", "material": "white"}]
    assert neumann.from_dict(d, base_dir=str(tmp_path)).triangles == 1
    with pytest.raises(neumann.SceneError, match="tri.obj"):
        neumann.from_dict(d, base_dir=str(ROOT))


def test_bad_scene_file_raises_scene_error_with_file_line_col(tmp_path):
    bad = tmp_path / "bad.json"
    text = json.dumps(furnace_dict(), indent=2).replace('"radius"', '"radious"')
    bad.write_text(text)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if "radious" in l)
    col = text.splitlines()[line - 1].index('"radious"') + 1
    with pytest.raises(neumann.SceneError) as e:
        neumann.load(str(bad))
    msg = str(e.value)
    assert f"bad.json:{line}:{col}: error:" in msg, msg
    assert "radious" in msg and "did you mean 'radius'" in msg
    assert isinstance(e.value, ValueError)


def test_syntax_error_and_missing_file(tmp_path):
    bad = tmp_path / "broken.json"
    bad.write_text('{\n  "camera": {\n    "fov": 40,,\n  }\n}\n')
    with pytest.raises(neumann.SceneError, match=r"broken\.json:3:\d+"):
        neumann.load(str(bad))
    with pytest.raises(neumann.SceneError, match="nowhere.json"):
        neumann.load(str(tmp_path / "nowhere.json"))


def test_bad_dict_scene_names_the_key():
    d = furnace_dict()
    d["materials"]["white"]["albedo"] = -1
    with pytest.raises(neumann.SceneError, match=r"<dict>:\d+:\d+: error: .*materials\.white\.albedo"):
        neumann.from_dict(d)


def test_bad_integrator_block_fails_the_load_at_its_location(tmp_path):
    bad = tmp_path / "block.json"
    d = furnace_dict()
    d["integrator"]["rr_dpeth"] = 2
    bad.write_text(json.dumps(d, indent=2))
    with pytest.raises(neumann.SceneError, match=r"block\.json:\d+:\d+: error: unknown key 'rr_dpeth'.*did you mean 'rr_depth'"):
        neumann.load(str(bad))


def cli():
    exe = os.environ.get("NEU_CLI") or str(ROOT / "build" / "neumann")
    if not pathlib.Path(exe).exists():
        pytest.skip(f"the neumann executable is not at {exe} (set NEU_CLI)")
    return exe


@pytest.mark.parametrize("name,value,text", [
    ("rr_depth", -1, "-1"),
    ("rr_depth", 2.5, "2.5"),
    ("russian_roulette", "maybe", "maybe"),
    ("rr_dept", 3, "3"),
])
def test_bad_parameter_has_the_words_of_the_cli(furnace, tmp_path, name, value, text):
    with pytest.raises(neumann.ParamError) as e:
        furnace.set_param(name, value)
    out = subprocess.run([cli(), "render", str(FURNACE), "-o", str(tmp_path / "x.png"), "--quiet",
                          "--param", f"{name}={text}"], capture_output=True, text=True)
    assert out.returncode == 2
    assert out.stderr.strip() == f"neumann: error: --param {e.value}", (out.stderr, str(e.value))
    assert furnace.params["rr_depth"] == 3  # nothing was changed


def test_other_bad_settings(furnace):
    with pytest.raises(neumann.ParamError, match="unknown material 'whit'; did you mean 'white'"):
        furnace.set_albedo("whit", 0.5)
    with pytest.raises(neumann.ParamError, match=">= 0"):
        furnace.set_albedo("white", -0.5)
    with pytest.raises(neumann.ParamError, match="unknown sampler"):
        furnace.sampler = "halton"
    with pytest.raises(neumann.ParamError, match="unknown tonemap"):
        furnace.tonemap = "hable"
    with pytest.raises(neumann.ParamError, match="unknown accel"):
        neumann.load(str(FURNACE), accel="octree")
    with pytest.raises(neumann.ParamError, match="bool, int, float or str"):
        furnace.set_param("rr_depth", [3])
    with pytest.raises(neumann.ParamError, match="unknown camera key"):
        furnace.set_camera(zoom=2)
