# Source this file (bash) to use the workspace: `source scripts/env.sh`.
# It activates .venv, puts the ROS 2 Jazzy of the set-up on the paths (system or wheels),
# adds pip's cmeel prefix (Pinocchio's CMake configs) to CMAKE_PREFIX_PATH,
# sources install/setup.bash and puts every node executable (install/<pkg>/lib/<pkg>/) on PATH,
# so `walk_generator` runs by name as `ros2 run lipm_walk_gen walk_generator` would.
# With --no-install it stops before install/ (used by setup.sh before the first build).

_lipm_repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
_lipm_nounset=$([[ $- == *u* ]] && echo 1 || true)
set +u
if [ -f /opt/ros/jazzy/setup.bash ]; then
  source /opt/ros/jazzy/setup.bash
fi
if [ ! -x "$_lipm_repo/.venv/bin/python" ]; then
  echo "scripts/env.sh: no .venv yet: run 'make setup' (or scripts/setup.sh) first" >&2
else
  source "$_lipm_repo/.venv/bin/activate"
  if [ ! -f /opt/ros/jazzy/setup.bash ]; then
    # The ROS wheels install an ament prefix at the venv's root (share/, lib/).
    export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
    export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
  fi
  # pip's Pinocchio (pin) and its C++ dependencies live in the cmeel prefix of the venv's site
  # directories: put its CMake configs on CMAKE_PREFIX_PATH for lipm_stabilizer's kernels, but
  # only when Python imports that Pinocchio (not a system ROS's, earlier on PYTHONPATH): the
  # kernels must be built against the pinocchio module they are given models by.
  if _lipm_cmeel=$(python -m cmeel cmake 2>/dev/null) && [ -n "$_lipm_cmeel" ] \
     && python -c 'import importlib.util as u, sys; s = u.find_spec("pinocchio")
sys.exit(not (s and s.origin and s.origin.startswith(sys.argv[1])))' "$_lipm_cmeel" 2>/dev/null; then
    case ":${CMAKE_PREFIX_PATH:-}:" in
      *":$_lipm_cmeel:"*) ;;
      *) export CMAKE_PREFIX_PATH="$_lipm_cmeel${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}" ;;
    esac
  fi
  if [ "${1:-}" != "--no-install" ] && [ -f "$_lipm_repo/install/setup.bash" ]; then
    source "$_lipm_repo/install/setup.bash"
    for _lipm_bin in "$_lipm_repo"/install/*/lib/lipm_*; do
      [ -d "$_lipm_bin" ] && case ":$PATH:" in *":$_lipm_bin:"*) ;; *) PATH="$_lipm_bin:$PATH" ;; esac
    done
    export PATH
  fi
fi
[ -n "$_lipm_nounset" ] && set -u
unset _lipm_repo _lipm_nounset _lipm_bin _lipm_cmeel
