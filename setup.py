"""`pip install .`: builds the neumann Python module with CMake (python/, docs/python.md) for the
interpreter that runs pip, and installs it. Offline, with Debian's setuptools:
    python3 -m pip install --no-build-isolation .
(in a venv, or with --break-system-packages for Debian's own python3)."""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve()
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        jobs = os.environ.get("NEU_JOBS", "2")
        subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                               "-DNEU_BUILD_TESTS=OFF", "-DNEU_BUILD_BENCH=OFF", f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "neumann_python", "-j", jobs])
        built = sorted((build / "python").glob("neumann*.so"))
        if not built:
            sys.exit("the neumann module was not built: see CMake's 'neumann Python module' message above")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built[0], target)


setup(
    name="neumann",
    version="0.1.0",
    description="Python bindings of the neumann physically based renderer",
    ext_modules=[CMakeExtension("neumann")],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
