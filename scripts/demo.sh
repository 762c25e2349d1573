#!/usr/bin/env bash
# The main job on the default spec (the paper's robot): see README.md.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target obsctl obsctl_firmware >/dev/null
exec build/obsctl demo specs/flexible_joint.toml --audit specs/paper_gains.json --elf build/firmware/obsctl_fw.elf \
  -o out/demo "$@"
