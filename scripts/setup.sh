#!/usr/bin/env bash
# Installs every Debian package the project needs (build, tests, fuzzers, report, viewer).
# Idempotent: packages already present are left alone. Needs root (or sudo).
# The list is complete for a minimal Debian bookworm (debootstrap --variant=minbase):
# scripts/fresh_machine_check.sh proves it by running the README's two commands in one.
# libopengl-dev: GLVND's libOpenGL.so, which CMake's FindOpenGL needs for OpenGL::OpenGL.
# file: CPack's DEB generator runs it on every installed file to find the binaries whose
# libraries dpkg-shlibdeps turns into Depends (the forager-sim and forager-bupimo packages).
# slurm-wlm, munge: ctest's slurm_test runs examples/slurm_batch.sbatch on a private single-node
# Slurm (slurmctld, slurmd, sbatch, squeue; munged and mungekey for its authentication), with
# its own config, key, folders and ports; it touches nothing in /etc. Where systemd runs, the
# install also starts the system's munged (munge makes /etc/munge/munge.key), which the test
# leaves alone; slurmd and slurmctld start only once an /etc/slurm/slurm.conf exists.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git ca-certificates file
  libmujoco-dev libqhull-dev
  libegl-dev libgl-dev libopengl-dev libgl1-mesa-dri libegl1 libegl-mesa0 libglfw3-dev
  libopencv-dev libapriltag-dev libeigen3-dev
  libgtest-dev libgmock-dev libcli11-dev nlohmann-json3-dev
  gnuplot-nox xvfb xdotool xauth python3
  gcc-avr avr-libc
  clang libclang-rt-14-dev
  slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
