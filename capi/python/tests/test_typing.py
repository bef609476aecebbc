"""mypy --strict on a small consumer of the installed package (py.typed)."""
import os
import subprocess
import sys

import pytest


def test_mypy_strict_accepts_a_consumer():
    pytest.importorskip("mypy", reason="mypy is absent (apt-get install python3-mypy)")
    here = os.path.dirname(os.path.abspath(__file__))
    r = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-incremental", "--cache-dir", os.devnull,
                        os.path.join(here, "typed_consumer.py")], capture_output=True, text=True, cwd=here)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Success: no issues found in 1 source file" in r.stdout
