"""Shared fixtures: the repository's scenes and a small furnace."""
import pathlib

import pytest

import neumann

ROOT = pathlib.Path(__file__).resolve().parents[2]
FURNACE = ROOT / "scenes" / "furnace.json"


def furnace_dict(albedo=1.0, radiance=1.0, resolution=(64, 64), spp=16):
    """scenes/furnace.json as a dict (the file has comments, which Python's json refuses)."""
    return {
        "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 40, "resolution": list(resolution)},
        "integrator": {"type": "path", "max_depth": 64},
        "sampler": {"type": "sobol", "spp": spp},
        "film": {"tonemap": "none", "exposure": -0.1},
        "materials": {"white": {"type": "diffuse", "albedo": albedo}},
        "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "white"}],
        "lights": [{"type": "environment", "radiance": radiance}],
    }


@pytest.fixture
def furnace():
    """scenes/furnace.json at 64x64, 16 spp."""
    s = neumann.load(str(FURNACE))
    s.resolution = (64, 64)
    s.spp = 16
    return s
