"""ctest's python.pytest: runs the pytest suite of the neumann module with the interpreter CMake
built the module for. Skips (exit 77) when pytest or NumPy is missing, unless NEU_REQUIRE_PYTHON=1
(tools/bootstrap.sh test), where that is a failure."""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
missing = []
for name in ("pytest", "numpy"):
    try:
        __import__(name)
    except ImportError:
        missing.append(name)
if missing:
    print(f"python.pytest: {sys.executable} lacks {', '.join(missing)} (Debian: python3-pytest, python3-numpy)")
    sys.exit(1 if os.environ.get("NEU_REQUIRE_PYTHON") == "1" else 77)

import pytest  # noqa: E402

sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", "-o", "addopts=", here]))
