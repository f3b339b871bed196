# The build step of `pip install .` (pyproject.toml): CMake builds the gripsim_python target for
# the interpreter that runs pip, straight into the wheel's gripsim/ package (its __init__.py and
# _gripsim*.so). The CMake build folder stays in build/pip-<python tag> for the next install;
# GRIPSIM_PIP_BUILD_DIR chooses another, CMAKE_BUILD_PARALLEL_LEVEL the jobs (default 2).
import os
import re
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        package_dir = Path(self.get_ext_fullpath(ext.name)).resolve().parent
        tag = f"cp{sys.version_info.major}{sys.version_info.minor}"
        build_dir = Path(os.environ.get("GRIPSIM_PIP_BUILD_DIR", ROOT / "build" / f"pip-{tag}"))
        configure = ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                     f"-DPython_EXECUTABLE={sys.executable}", f"-DGRIPSIM_PYTHON_DIR={package_dir}",
                     "-DGRIPSIM_BUILD_TESTS=OFF", "-DGRIPSIM_BUILD_BENCH=OFF"]
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "gripsim_python", "-j", jobs], check=True)


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(gripsim VERSION ([0-9.]+)", text).group(1)


setup(version=project_version(), ext_modules=[CMakeExtension("gripsim._gripsim")], cmdclass={"build_ext": CMakeBuild})
