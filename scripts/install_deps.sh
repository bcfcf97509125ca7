#!/usr/bin/env bash
# Installs the Debian packages granfem builds against, only those missing.
# Idempotent: when everything is present it prints nothing and returns in well
# under a second (one dpkg-query call). Used by `make run`, `make test`, CI.
set -euo pipefail
pkgs=(
  cmake g++ make pkg-config
  libeigen3-dev            # small dense algebra in the solver
  libomp-dev               # OpenMP (g++ ships libgomp; kept for clang builds)
  nlohmann-json3-dev       # config parsing (pipelines/ only)
  libcli11-dev             # command line
  libgtest-dev             # tests
  libgmsh-dev              # meshing arbitrary grain outlines
  libvtk9-dev              # rendering (render/ only)
  libosmesa6-dev           # headless OpenGL context (default backend)
  libegl-dev libegl-mesa0  # headless OpenGL context (EGL backend)
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev  # MP4 encoding
  fonts-dejavu-core        # the one font every label uses
  slurm-wlm munge          # tests: the nightly through a single-node Slurm cluster (scripts/slurm_local.sh)
  chromium                 # tests: the nightly's report page opened in a headless browser
  clang-14 libclang-rt-14-dev  # make fuzz: clang and its libFuzzer/ASan/UBSan runtimes (libclang_rt.fuzzer)
)
missing=()
status=$(dpkg-query -W -f='${Package} ${db:Status-Abbrev}\n' "${pkgs[@]}" 2>/dev/null || true)
for p in "${pkgs[@]}"; do
  grep -q "^$p ii" <<<"$status" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "granfem: installing missing Debian packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# --no-install-recommends keeps paraview (which would remove libvtk9-dev) out.
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "granfem: packages installed"
