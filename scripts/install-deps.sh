#!/usr/bin/env bash
# Installs the Debian 12 packages obsctl needs, when missing. Each package and why:
set -euo pipefail

packages=(
  build-essential      # host C/C++ compiler and make
  cmake                # build system for the host tool and the tests
  pkg-config           # finds GiNaC, GMP, nettle and simavr
  libeigen3-dev        # linear algebra on the host
  libsdp-dev           # CSDP, the SDP solver behind the LMIs (docs/solver.md)
  libblas-dev          # BLAS/LAPACK used by CSDP
  liblapack-dev
  libopenblas0-serial  # OpenBLAS, linked by the solver: CSDP's Schur complement factorisation,
                       # most of a large D-scaled design's time, is ten times faster than with
                       # the reference BLAS (docs/benchmarks.md); serial: one thread per child
  libginac-dev         # symbolic derivatives of the plant's f and g
  libgmp-dev           # exact rational arithmetic for certificates
  libtomlplusplus-dev  # the spec format (TOML)
  nlohmann-json3-dev   # gains.json
  libcli11-dev         # command-line parsing
  nettle-dev           # SHA-256 of specs for the generated header
  libgtest-dev         # unit tests
  libbenchmark-dev     # bench/
  gcc-avr              # firmware compiler (ATmega328P)
  binutils-avr
  avr-libc
  avrdude              # flashing a real board (make -f Makefile.avr flash)
  arduino-core-avr     # the Duemilanove's bootloader (ATmegaBOOT) that obsctl board runs
  simavr               # runs the real firmware in tests
  libsimavr-dev
  libelf-dev           # simavr harness reads ELF files
  gnuplot-nox          # plots
  slurm-wlm            # CTest campaign_slurm: a one-node Slurm cluster runs a campaign as an array job
  munge                # Slurm's authentication daemon, which that test starts too
  parallel             # CTest campaign_parallel: GNU parallel splits a campaign, the docs' line
  clang-14             # the sanitizer build (scripts/test.sh, build-asan/): libFuzzer needs clang
  libclang-rt-14-dev   # clang's ASan, UBSan and libFuzzer (-fsanitize=fuzzer) runtimes; only
                       # recommended by clang-14, so not installed with it here. libFuzzer's
                       # runtime is this package's; Debian's libfuzzer-14-dev (a libFuzzer.a
                       # to link by hand) is not needed
  llvm-14              # llvm-symbolizer-14, only recommended by clang-14: without it a sanitizer
                       # report names no function and no line, only addresses
  libcpp-httplib-dev   # the live scope's HTTP server (obsctl log --scope, docs/scope.md)
  libjs-chart.js       # the scope's charts: Chart.js, served and inlined from /usr/share/javascript
  chromium             # CTest scope_browser: the scope's page in a real headless browser
  python3              # that test's driver (DevTools protocol over a pipe, PNG check)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "obsctl needs these Debian packages: ${missing[*]}" >&2
  echo "run as root:  apt-get update && apt-get install -y ${missing[*]}" >&2
  exit 1
fi
echo "installing: ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
