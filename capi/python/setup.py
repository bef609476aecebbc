# Wheel of the magcal Python package carrying libmagcal.so:
#   MAGCAL_LIB=/path/to/libmagcal.so python3 setup.py bdist_wheel   (or pip wheel --no-build-isolation .)
import ctypes
import os
import shutil

from setuptools import setup
from setuptools.dist import Distribution

here = os.path.dirname(os.path.abspath(__file__))
lib = os.environ.get("MAGCAL_LIB")
if lib:
    # The real file under the soname the ctypes loader looks for.
    shutil.copyfile(os.path.realpath(lib), os.path.join(here, "magcal", "libmagcal.so"))
packaged = os.path.join(here, "magcal", "libmagcal.so")
# The wheel carries the library's version (magcal_version()), so the two cannot drift apart.
if not os.path.exists(packaged):
    raise SystemExit("setup.py: set MAGCAL_LIB to the built libmagcal.so (the wheel carries it)")
_version = ctypes.CDLL(packaged).magcal_version
_version.restype = ctypes.c_char_p


class BinaryDistribution(Distribution):
    """Carries a native library: a platform wheel, not py3-none-any."""

    def has_ext_modules(self):
        return True


setup(
    name="magcal",
    version=_version().decode(),
    description="Dual-axis magnetometer calibration by multi-azimuth ellipse fitting (libmagcal over ctypes, NumPy in and out)",
    license="MIT",
    url="https://github.com/magcal/magcal",
    packages=["magcal"],
    package_data={"magcal": ["libmagcal.so"]},
    install_requires=["numpy"],
    python_requires=">=3.9",
    distclass=BinaryDistribution,
    zip_safe=False,
)
