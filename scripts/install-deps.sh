#!/usr/bin/env bash
# Install the Debian 12 packages crossdyn needs, when they are missing.
# Idempotent; runs `apt-get update` first when something must be installed.
#   --paraview  also python3-paraview (pvpython, about 950 MB) and xvfb (an
#               X server for its rendering) for the CTest `paraview`
#               (docs/output.md); the test command (scripts/test.sh) asks
#               for them, the main job does not; the test is skipped
#               without them.
set -euo pipefail
extra=()
for a in "$@"; do
  case "$a" in
    --paraview) extra+=(python3-paraview xvfb) ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "install-deps: unknown option $a (--paraview)" >&2; exit 2 ;;
  esac
done
pkgs=(build-essential cmake pkg-config git
      libsundials-dev libsuitesparse-dev liblapack-dev libhdf5-dev
      libcmocka-dev libinih-dev libudunits2-dev libmd-dev libliquid-dev
      libopenmpi-dev openmpi-bin libcminpack-dev
      python3 python3-h5py python3-numpy python3-matplotlib \
      python3-xarray python3-netcdf4 python3-h5netcdf netcdf-bin python3-pip \
      python3-venv
      help2man doxygen)
pkgs+=("${extra[@]}")
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
