#!/usr/bin/env bash
# Installs every Debian bookworm package fleetslam needs to build, test and run.
# Idempotent: packages already installed are skipped, and nothing is done when all are present.
# Used by scripts/demo.sh, scripts/test.sh, CI and the Dockerfile's build stage.
#
#   scripts/install-deps.sh            build + test dependencies, and clang-format-14 for scripts/format.sh (default)
#   scripts/install-deps.sh --container  also buildah and debootstrap for scripts/container-test.sh
#   scripts/install-deps.sh --clang      also clang-14 for scripts/check-thread-safety.sh, and libFuzzer and the
#                                        sanitizer runtimes (libclang-rt-14-dev) for scripts/check-fuzz.sh
#   scripts/install-deps.sh --no-browser without chromium and python3-websocket (only the web map's browser
#                                        test needs them; the Dockerfile's build stage runs no tests)
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libceres-dev libsuitesparse-dev libeigen3-dev
  liboctomap-dev libpcl-dev
  libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc
  libyaml-cpp-dev libspdlog-dev libcli11-dev nlohmann-json3-dev libnanoflann-dev prometheus-cpp-dev
  libgeographiclib-dev libpng-dev libsqlite3-dev libssl-dev openssl libcpp-httplib-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev clang-format-14
  python3
  python3-grpcio python3-protobuf python3-numpy python3-matplotlib python3-yaml
)
browser=(chromium python3-websocket)  # the web map's browser test (tests/e2e_web_map_test.py)
for arg in "$@"; do
  case "$arg" in
    --container) packages+=(buildah debootstrap) ;;
    --clang) packages+=(clang-14 libclang-rt-14-dev) ;;
    --no-browser) browser=() ;;
    *) echo "install-deps: unknown option $arg (known: --container, --clang, --no-browser)" >&2; exit 2 ;;
  esac
done
packages+=("${browser[@]}")

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root (or: sudo $0) to install them" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq "${missing[@]}"
echo "install-deps: done"
