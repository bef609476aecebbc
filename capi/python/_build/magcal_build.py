"""PEP 517 build backend of magcal-roll: runs CMake on the magcal sources,
puts the built libmagcal.so inside the `magcal` package and writes the wheel
(tagged py3-none-<platform>: the package loads the library with ctypes, so any
CPython 3 runs it, but only on the platform it was built for) and the sdist.
Standard library only, so `pip install ./capi/python` works offline with
pip's build isolation on (build-system.requires is empty).

Where the C++ sources are: `native/` beside pyproject.toml in an sdist (it
carries the root CMakeLists.txt, core/ and capi/), else the repository two
levels up (capi/python -> the root). Environment:
  MAGCAL_LIB         an already built libmagcal.so to package instead of
                     building one (the ctest run uses the one it built)
  MAGCAL_SOURCE_DIR  the magcal source tree to build (overrides the search)
  MAGCAL_BUILD_DIR   CMake's build directory (default build/native here,
                     kept, so a second install only relinks)
  MAGCAL_CMAKE       the cmake program (default cmake); MAGCAL_BUILD_JOBS
                     parallel jobs (default 2)
Metadata is read from pyproject.toml's [project] table (tomllib: building
needs Python 3.11; the package itself runs on 3.9 and later).
"""
import base64
import ctypes
import hashlib
import io
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import time
import tomllib
import zipfile

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PACKAGE = "magcal"
# The C++ tree an sdist carries (paths from the repository root): enough for
# the root CMakeLists.txt to build the libraries with tests, CLI, examples
# and evaluation off (it skips absent subdirectories).
NATIVE = ["CMakeLists.txt", "LICENSE", "core", "capi/CMakeLists.txt", "capi/cmake", "capi/include", "capi/src",
          "capi/magcal.map"]


class BuildError(Exception):
    pass


def _project():
    with open(os.path.join(HERE, "pyproject.toml"), "rb") as f:
        return tomllib.load(f)["project"]


def _normal(name):
    return re.sub(r"[-_.]+", "_", name).lower()


def _source_dir():
    env = os.environ.get("MAGCAL_SOURCE_DIR")
    candidates = [env] if env else [os.path.join(HERE, "native"), os.path.normpath(os.path.join(HERE, "..", ".."))]
    for d in candidates:
        if os.path.isfile(os.path.join(d, "CMakeLists.txt")) and os.path.isfile(os.path.join(d, "capi", "include", "magcal.h")):
            return d
    raise BuildError("magcal_build: no magcal source tree (CMakeLists.txt and capi/include/magcal.h) at "
                     + " or ".join(candidates) + "; build from the repository (pip install ./capi/python), "
                     "from an sdist, or set MAGCAL_SOURCE_DIR or MAGCAL_LIB")


def _header_version(src):
    """MAGCAL_VERSION_MAJOR/MINOR/PATCH of magcal.h (CMake checks they equal project())."""
    with open(os.path.join(src, "capi", "include", "magcal.h"), encoding="utf-8") as f:
        text = f.read()
    parts = [re.search(rf"#define MAGCAL_VERSION_{k} (\d+)", text) for k in ("MAJOR", "MINOR", "PATCH")]
    if not all(parts):
        raise BuildError("magcal_build: capi/include/magcal.h has no MAGCAL_VERSION_MAJOR/MINOR/PATCH")
    return ".".join(p.group(1) for p in parts)


def _run(cmd, log):
    print("magcal_build: " + " ".join(cmd), file=sys.stderr, flush=True)
    r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        raise BuildError(f"magcal_build: {' '.join(cmd)} failed with status {r.returncode}")


def _build_library():
    """The path of a libmagcal.so to package: $MAGCAL_LIB, else CMake's."""
    lib = os.environ.get("MAGCAL_LIB")
    if lib:
        if not os.path.isfile(lib):
            raise BuildError(f"magcal_build: MAGCAL_LIB={lib}: no such file")
        return os.path.realpath(lib)
    src = _source_dir()
    build = os.environ.get("MAGCAL_BUILD_DIR") or os.path.join(HERE, "build", "native")
    cmake = os.environ.get("MAGCAL_CMAKE", "cmake")
    if shutil.which(cmake) is None:
        raise BuildError(f"magcal_build: '{cmake}' not found: building libmagcal needs CMake 3.16+, a C++17 compiler, "
                         "Eigen 3, nlohmann-json and fast_float (Debian: apt-get install cmake g++ libeigen3-dev nlohmann-json3-dev libfast-float-dev)")
    os.makedirs(build, exist_ok=True)
    off = ["-DMAGCAL_BUILD_TESTS=OFF", "-DMAGCAL_BUILD_CLI=OFF", "-DMAGCAL_BUILD_EXAMPLES=OFF", "-DMAGCAL_BUILD_EVAL=OFF"]
    # A unity build (batches of 8 sources): each batch parses Eigen once, a
    # quarter less compiler time for an install; the same code and digits
    # (no fast-math, no FMA contraction: inlining cannot change a result).
    unity = ["-DCMAKE_UNITY_BUILD=ON"]
    # CMake's output goes to stderr: pip shows it with -v and on failure.
    _run([cmake, "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=Release"] + off + unity, sys.stderr)
    _run([cmake, "--build", build, "--target", "magcal_shared", "-j", os.environ.get("MAGCAL_BUILD_JOBS", "2")],
         sys.stderr)
    for root, _, files in os.walk(os.path.join(build, "capi")):
        if "libmagcal.so" in files:
            return os.path.realpath(os.path.join(root, "libmagcal.so"))
    raise BuildError(f"magcal_build: CMake built no libmagcal.so under {build}/capi")


def _library_version(lib):
    f = ctypes.CDLL(lib).magcal_version
    f.restype = ctypes.c_char_p
    return f().decode()


def _platform_tag():
    return re.sub(r"[-.]", "_", sysconfig.get_platform())


def _metadata(version):
    p = _project()
    lines = ["Metadata-Version: 2.1", f"Name: {p['name']}", f"Version: {version}", f"Summary: {p['description']}",
             f"License: {p['license']['text']}", f"Requires-Python: {p['requires-python']}"]
    for k, v in p.get("urls", {}).items():
        lines.append(f"Project-URL: {k}, {v}")
    lines += [f"Requires-Dist: {d}" for d in p.get("dependencies", [])]
    for extra, deps in p.get("optional-dependencies", {}).items():
        lines.append(f"Provides-Extra: {extra}")
        lines += [f'Requires-Dist: {d}; extra == "{extra}"' for d in deps]
    lines.append("Description-Content-Type: text/markdown")
    with open(os.path.join(HERE, p["readme"]), encoding="utf-8") as f:
        return "\n".join(lines) + "\n\n" + f.read()


def _package_files():
    """(archive name, path) of the package's Python files and py.typed."""
    out = []
    pkg = os.path.join(HERE, PACKAGE)
    for name in sorted(os.listdir(pkg)):
        if name.endswith((".py", ".pyi")) or name == "py.typed":
            out.append((f"{PACKAGE}/{name}", os.path.join(pkg, name)))
    return out


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def _zip_write(z, name, data, mode=0o644):
    info = zipfile.ZipInfo(name, date_time=time.gmtime(int(os.environ.get("SOURCE_DATE_EPOCH", "315532800")))[:6])
    info.external_attr = (0o100000 | mode) << 16
    info.compress_type = zipfile.ZIP_DEFLATED
    z.writestr(info, data)


# ---- PEP 517 hooks ---------------------------------------------------------

def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    lib = _build_library()
    version = _library_version(lib)
    if not os.environ.get("MAGCAL_LIB"):
        src_version = _header_version(_source_dir())
        if src_version != version:
            raise BuildError(f"magcal_build: the built library says {version}, magcal.h says {src_version}")
    dist = _normal(_project()["name"])
    tag = f"py3-none-{_platform_tag()}"
    info = f"{dist}-{version}.dist-info"
    files = [(n, open(p, "rb").read(), 0o644) for n, p in _package_files()]
    with open(lib, "rb") as f:
        # Under the plain name: the package loads magcal/libmagcal.so* (_abi.py).
        files.append((f"{PACKAGE}/libmagcal.so", f.read(), 0o755))
    files.append((f"{info}/METADATA", _metadata(version).encode(), 0o644))
    files.append((f"{info}/WHEEL", (f"Wheel-Version: 1.0\nGenerator: magcal_build\nRoot-Is-Purelib: false\nTag: {tag}\n").encode(), 0o644))
    files.append((f"{info}/top_level.txt", f"{PACKAGE}\n".encode(), 0o644))
    for cand in (os.path.join(HERE, "native", "LICENSE"), os.path.join(HERE, "..", "..", "LICENSE")):
        if os.path.isfile(cand):
            files.append((f"{info}/LICENSE", open(cand, "rb").read(), 0o644))
            break
    record = [_record_line(n, d) for n, d, _ in files] + [f"{info}/RECORD,,"]
    name = f"{dist}-{version}-{tag}.whl"
    os.makedirs(wheel_directory, exist_ok=True)
    with zipfile.ZipFile(os.path.join(wheel_directory, name), "w") as z:
        for n, d, mode in files:
            _zip_write(z, n, d, mode)
        _zip_write(z, f"{info}/RECORD", ("\n".join(record) + "\n").encode())
    return name


def build_sdist(sdist_directory, config_settings=None):
    """The Python package plus native/: the C++ sources the wheel is built from."""
    src = _source_dir()
    version = _header_version(src)
    dist = _normal(_project()["name"])
    base = f"{dist}-{version}"
    name = f"{base}.tar.gz"
    os.makedirs(sdist_directory, exist_ok=True)

    def skip(info):
        parts = info.name.split("/")
        if any(p in ("__pycache__", "build", "dist") or p.endswith(".egg-info") for p in parts[1:]):
            return None
        info.uid = info.gid = 0
        info.uname = info.gname = ""
        return info

    with tarfile.open(os.path.join(sdist_directory, name), "w:gz", format=tarfile.PAX_FORMAT) as t:
        for item in ("pyproject.toml", "README.md", "_build", PACKAGE, "tests", "build_and_test.sh"):
            path = os.path.join(HERE, item)
            if os.path.exists(path):
                t.add(path, f"{base}/{item}", filter=skip)
        if os.path.abspath(src) != os.path.abspath(os.path.join(HERE, "native")):
            for item in NATIVE:
                t.add(os.path.join(src, item), f"{base}/native/{item}", filter=skip)
        else:
            t.add(src, f"{base}/native", filter=skip)
        pkg_info = _metadata(version).encode()
        ti = tarfile.TarInfo(f"{base}/PKG-INFO")
        ti.size, ti.mode, ti.mtime = len(pkg_info), 0o644, int(os.environ.get("SOURCE_DATE_EPOCH", "315532800"))
        t.addfile(ti, io.BytesIO(pkg_info))
    return name
