#!/usr/bin/env bash
# Builds lipm_stabilizer's compiled kernels against each given major version of pip's Pinocchio
# (pin) and runs the kernel tests against that build:
#
#   scripts/check_pinocchio.sh [3] [4]      (default: both)
#
#   3: pin 3.8.0, the major version ROS 2 Jazzy's ros-jazzy-pinocchio ships, with the cmeel
#      packages of its release (constraints-pin3.txt over constraints.txt);
#   4: the project's own pin (constraints.txt).
#
# For each version, in build/pinocchio-check/pin<N>/ (outside the source tree; `make clean`
# removes it): a venv with that Pinocchio, ament_cmake from the ROS 2 wheels and what the tests
# import (kept while its constraints do not change); a fresh CMake build and install of
# src/lipm_stabilizer with its own CMakeLists.txt, Pinocchio found through the venv's cmeel prefix
# as `make setup` finds it; then the tests that run the kernels (tests/stabilizer's core and
# fault tests), with the Python modules from src/ and _native from that install
# (LIPM_INSTALL_BASE, see tests/conftest.py). Prints one PASS/FAIL line per version and exits
# non-zero if any failed. Logs: build/pinocchio-check/pin<N>/*.log.
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WORK="$REPO/build/pinocchio-check"
KERNEL_TESTS=(tests/stabilizer/test_stabilizer_core.py tests/stabilizer/test_stabilizer_faults.py
              tests/stabilizer/test_whole_body_kernel.py)
# What the check's venv holds, at the versions of its constraints.
PACKAGES=(pin cmeel-eigen cmeel-urdfdom-headers example-robot-data numpy scipy pyyaml pytest
          hypothesis ros-jazzy-ament-cmake ros-jazzy-ament-cmake-python ros-jazzy-ament-package
          ros-jazzy-ament-cmake-include-directories catkin-pkg setuptools)

say() { printf '[check_pinocchio] %s\n' "$*"; }

base_python() {
  if [ -x "$REPO/.venv/bin/python" ]; then
    "$REPO/.venv/bin/python" -c 'import sys; print(sys._base_executable)'
  else
    command -v python3.12 || { say "no python3.12 (run make setup first)" >&2; return 1; }
  fi
}

# constraints.txt with the lines of $1 (if given) in place of its own for the same packages.
merged_constraints() {
  "$PY" - "$REPO/constraints.txt" "${1:-}" <<'EOF'
import re, sys
def name(line):
    return re.sub(r"[-_.]+", "-", re.split(r"[=<>!~ ;\[]", line, maxsplit=1)[0]).lower()
def pins(path):
    lines = open(path).read().splitlines() if path else []
    return [l.strip() for l in lines if l.strip() and not l.lstrip().startswith("#")]
override = pins(sys.argv[2])
names = {name(l) for l in override}
print("\n".join([l for l in pins(sys.argv[1]) if name(l) not in names] + override))
EOF
}

# check <major> <constraints override or ""> : 0 when the build and the tests pass.
check() {
  local major=$1 override=$2 dir="$WORK/pin$major"
  local venv="$dir/venv" stamp="$dir/venv/.check-stamp" want t0 t1 t2 cmeel version native
  mkdir -p "$dir"
  merged_constraints "$override" > "$dir/constraints.txt" \
    || { RESULT="FAIL (reading the constraints)"; return 1; }
  want=$( (cat "$dir/constraints.txt"; echo "${PACKAGES[*]}") | sha256sum | cut -c1-16)
  t0=$SECONDS
  if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    say "pin $major: creating $venv"
    rm -rf "$venv"
    "$PY" -m venv "$venv" || { RESULT="FAIL (python -m venv)"; return 1; }
    if ! "$venv/bin/pip" install --disable-pip-version-check -q -c "$dir/constraints.txt" \
        "${PACKAGES[@]}" >"$dir/pip.log" 2>&1; then
      tail -n 20 "$dir/pip.log" >&2; RESULT="FAIL (pip install: $dir/pip.log)"; return 1
    fi
    echo "$want" > "$stamp"
  fi
  version=$("$venv/bin/python" -c 'import pinocchio; print(pinocchio.__version__)' \
            2>"$dir/import.log") \
    || { cat "$dir/import.log" >&2; RESULT="FAIL (import pinocchio)"; return 1; }
  if [ "${version%%.*}" != "$major" ]; then
    RESULT="FAIL (the venv has Pinocchio $version)"; return 1
  fi
  t1=$SECONDS
  say "pin $major: Pinocchio $version; building the kernels (log: $dir/build.log)"
  cmeel=$("$venv/bin/python" -m cmeel cmake 2>/dev/null)
  rm -rf "$dir/build" "$dir/install"
  if ! CMAKE_PREFIX_PATH="$cmeel:$venv" cmake -S "$REPO/src/lipm_stabilizer" -B "$dir/build" \
        -DPython3_EXECUTABLE="$venv/bin/python" -DBUILD_TESTING=OFF \
        -DCMAKE_INSTALL_PREFIX="$dir/install/lipm_stabilizer" >"$dir/build.log" 2>&1 \
     || ! cmake --build "$dir/build" -j 2 >>"$dir/build.log" 2>&1 \
     || ! cmake --install "$dir/build" >>"$dir/build.log" 2>&1; then
    tail -n 30 "$dir/build.log" >&2; RESULT="FAIL (build: $dir/build.log)"; return 1
  fi
  if grep -q 'warning:' "$dir/build.log"; then
    grep 'warning:' "$dir/build.log" >&2
    RESULT="FAIL (compiler warnings: $dir/build.log)"; return 1
  fi
  t2=$SECONDS
  # The kernels that the tests import (tests/conftest.py's way) must be this build's.
  native=$(cd "$REPO" && LIPM_INSTALL_BASE="$dir/install" "$venv/bin/python" -c \
    'import sys; sys.path.insert(0, "tests"); import conftest; from lipm_stabilizer import _native
print(_native.__file__)' 2>"$dir/import.log") || { cat "$dir/import.log" >&2; native=""; }
  case $native in
    "$dir/install/"*) ;;
    *) RESULT="FAIL (the tests would not import this build's _native: '$native')"; return 1 ;;
  esac
  say "pin $major: kernel tests (${KERNEL_TESTS[*]}) on $native"
  if ! (cd "$REPO" && LIPM_INSTALL_BASE="$dir/install" "$venv/bin/python" -m pytest -q \
        -p no:cacheprovider "${KERNEL_TESTS[@]}" 2>&1 | tee "$dir/test.log"); then
    RESULT="FAIL (tests: $dir/test.log)"; return 1
  fi
  RESULT="PASS (Pinocchio $version; venv $((t1 - t0)) s, build $((t2 - t1)) s,"
  RESULT+=" tests $((SECONDS - t2)) s)"
}

versions=("$@")
[ ${#versions[@]} -gt 0 ] || versions=(3 4)
# Only this check's interpreter, CMake prefixes and Python paths: none of the workspace's.
unset PYTHONPATH AMENT_PREFIX_PATH CMAKE_PREFIX_PATH COLCON_PREFIX_PATH VIRTUAL_ENV PYTHONHOME \
  LD_LIBRARY_PATH
PY=$(base_python)
declare -A results
failed=0
for major in "${versions[@]}"; do
  case $major in
    3) override="$REPO/constraints-pin3.txt" ;;
    4) override="" ;;
    *) say "unknown Pinocchio major version '$major' (3 or 4)" >&2; exit 2 ;;
  esac
  RESULT=""
  check "$major" "$override" || failed=1
  results[$major]=$RESULT
done
for major in "${versions[@]}"; do
  say "pin $major: ${results[$major]}"
done
exit $failed
