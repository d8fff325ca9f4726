"""Builds the Python package mawpf: the extension _mawpf through CMake (the
same CMakeLists.txt as the rest; tests and benchmarks off), the pure-Python
part from python/mawpf/. Offline, from the repository root:

    python3 -m venv --system-site-packages .venv
    .venv/bin/pip install --no-build-isolation .

Metadata lives in pyproject.toml; only Debian packages are needed
(scripts/install-deps.sh: cmake, pybind11-dev, python3-dev, python3-numpy).
"""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeExtension(Extension):
    def __init__(self, name: str):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext: Extension) -> None:
        target = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve()
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        configure = ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                     "-DMAWPF_BUILD_TESTS=OFF", "-DMAWPF_BUILD_BENCH=OFF", "-DMAWPF_BUILD_PYTHON=ON",
                     f"-DPython_EXECUTABLE={sys.executable}"]
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 2))
        subprocess.run(["cmake", "--build", str(build), "--target", "_mawpf", "-j", jobs], check=True)
        built = sorted((build / "python" / "mawpf").glob("_mawpf*" + (".pyd" if os.name == "nt" else ".so")))
        if not built:
            raise RuntimeError(f"the extension was not built in {build}/python/mawpf (is pybind11 installed?)")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    ext_modules=[CMakeExtension("mawpf._mawpf")],
    cmdclass={"build_ext": CMakeBuild},
    # Away from CMake's own build/ tree of the repository.
    options={"build": {"build_base": "build/pip"}},
)
