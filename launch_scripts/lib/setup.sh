# ncs setup: the Debian packages the project needs, installed when missing (sourced by
# launch_scripts/ncs).

# Every Debian package the project needs, to build, run and test.
PACKAGES=(
  build-essential cmake
  ros-base-dev catkin python3-catkin-pkg python3-rostest librostest-dev rosbash
  librosbag-dev python3-rosbag ros-message-generation ros-message-runtime libstd-msgs-dev
  python3-std-msgs python3-roslaunch python3-rosnode python3-rostopic python3-rosparam
  python3-rosmsg rosout
  libeigen3-dev libceres-dev libyaml-cpp-dev libsdp-dev libatlas-base-dev
  cyclonedds-dev cyclonedds-tools iproute2
  libgtest-dev googletest python3-matplotlib python3-yaml python3-rospy
  libbenchmark-dev
  clang libclang-rt-14-dev
  libnodeletlib-dev libdiagnostic-updater-dev libsensor-msgs-dev python3-sensor-msgs
  python3-diagnostic-msgs libnodeletlib-tools python3-nodelet catkin-lint clang-format
  libdiagnostic-aggregator-dev libdiagnostic-aggregator-tools
)

cmd_setup() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || die "missing packages (${missing[*]}) and not root; install them as root"
    sudo=(sudo)
  fi
  log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  "${sudo[@]}" apt-get update -qq || die "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/tmp/ncs_apt_install.log 2>&1 ||
    { tail -20 /tmp/ncs_apt_install.log >&2; die "apt-get install failed (log: /tmp/ncs_apt_install.log)"; }
  log "packages installed"
}
