"""ament_python package lipm_stabilizer; its metadata and data files are in setup.cfg.

Also builds ``lipm_stabilizer._native``, the compiled kernels of ``cpp/`` (whole-body IK and
inverse dynamics), against the C++ Pinocchio, eigenpy and Boost.Python of the installation
the ``pinocchio`` Python module comes from: the pip wheels (``pin``, with ``cmeel-eigen`` for
the Eigen headers) or ROS 2's ``ros-jazzy-pinocchio`` (with the system's Eigen).
"""

import importlib.util
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup


def _pinocchio_prefix() -> Path:
    """Install prefix of the pinocchio Python module (<prefix>/lib/pythonX.Y/site-packages)."""
    spec = importlib.util.find_spec("pinocchio")
    if spec is None or spec.origin is None:
        sys.exit("lipm_stabilizer needs Pinocchio with its C++ headers (pip: pin; ROS: "
                 "ros-jazzy-pinocchio); the pinocchio Python module was not found")
    prefix = Path(spec.origin).resolve().parents[4]
    if not (prefix / "include" / "pinocchio").is_dir():
        sys.exit(f"no Pinocchio C++ headers under {prefix / 'include'}")
    return prefix


def _eigen_include(prefix: Path) -> str:
    for candidate in (prefix / "include" / "eigen3", Path("/usr/include/eigen3")):
        if (candidate / "Eigen" / "Core").is_file():
            return str(candidate)
    sys.exit(f"no Eigen headers in {prefix / 'include' / 'eigen3'} or /usr/include/eigen3 "
             "(pip: cmeel-eigen; Debian/Ubuntu: libeigen3-dev)")


def _native_extension() -> Extension:
    import numpy

    prefix = _pinocchio_prefix()
    version = f"{sys.version_info.major}{sys.version_info.minor}"
    return Extension(
        "lipm_stabilizer._native",
        sources=[f"cpp/{name}.cpp" for name in ("module", "whole_body_ik", "feed_forward")],
        include_dirs=[sysconfig.get_paths()["include"], numpy.get_include()],
        library_dirs=[str(prefix / "lib")],
        runtime_library_dirs=[str(prefix / "lib")],
        libraries=["pinocchio_default", "eigenpy", f"boost_python{version}"],
        define_macros=[
            ("PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", None),  # as Pinocchio was built
            ("BOOST_MPL_LIMIT_LIST_SIZE", "30"),
            ("BOOST_MPL_LIMIT_VECTOR_SIZE", "30"),
            ("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None),
            ("BOOST_FUSION_INVOKE_MAX_ARITY", "12"),
        ],
        # -isystem: the warnings of Pinocchio's, Boost's and Eigen's own headers are not ours
        extra_compile_args=["-std=c++17", "-O2", "-isystem", str(prefix / "include"),
                            "-isystem", _eigen_include(prefix)],
        depends=["cpp/kernels.hpp"],
        language="c++",
    )


setup(ext_modules=[_native_extension()])
