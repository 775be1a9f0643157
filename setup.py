"""The build of the extension `dunes._dunes` for pip (pyproject.toml): CMake configures the
project with the running interpreter and builds only the module's target; setuptools installs
it beside the pure-Python package python/dunes/."""

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(dunes VERSION ([0-9.]+)", text).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = Path(self.build_temp).resolve() / "cmake"
        configure = [
            "cmake",
            "-S",
            str(ROOT),
            "-B",
            str(build),
            "-DCMAKE_BUILD_TYPE=Release",
            "-DDUNES_BUILD_TESTS=OFF",
            "-DDUNES_BUILD_BENCH=OFF",
            "-DDUNES_MPI=OFF",
            f"-DPython_EXECUTABLE={sys.executable}",
            *shlex.split(os.environ.get("CMAKE_ARGS", "")),
        ]
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(build), "--target", "_dunes", "-j", jobs], check=True)
        built = list((build / "python" / "dunes").glob("_dunes*.so"))
        if len(built) != 1:
            sys.exit(f"dunes: the CMake build made no single _dunes module in {build}/python/dunes")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    version=version(),
    ext_modules=[Extension("dunes._dunes", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
)
