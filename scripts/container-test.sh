#!/usr/bin/env bash
# Builds the fleetslam container image from ./Dockerfile with buildah (no Docker daemon, no registry)
# and checks it: the server starts inside a container from the image, answers the gRPC health check
# as SERVING through the image's own CLI, and its binaries have no missing shared library.
#
# Runs as root on a Debian bookworm machine whose only network is the Debian package archive:
#   1. installs buildah and debootstrap if missing (apt-get);
#   2. makes the base image docker.io/library/debian:bookworm locally with debootstrap (minbase)
#      from this machine's Debian mirror, unless buildah's storage already holds it;
#   3. buildah bud --pull=never -t fleetslam:latest . (FROM debian:bookworm resolves to that local base);
#   4. runs fleetslam-server (--insecure) in a container from the image on a free loopback port (chroot isolation
#      shares the host network), and checks that the grpc.health.v1 check (`fleetslam health`) answers
#      SERVING, that `fleetslam --server 127.0.0.1:PORT status --json` reports "serving": true, that ldd finds every library of both binaries, that no -dev package
#      is installed, that it runs as user fleetslam, and that the server drains and exits 0 on SIGTERM;
#   5. prints the image size and removes its working containers.
# Re-runnable: the base image is made once, old working containers are removed first.
#
#   scripts/container-test.sh               everything above
#   scripts/container-test.sh --base-only   only steps 1-2 (make the base image)
#   scripts/container-test.sh --no-build    skip step 3, test the fleetslam:latest already built
#   scripts/container-test.sh --rebuild-base  remove and re-make the base image first
#
# Environment: FLEETSLAM_IMAGE (default fleetslam:latest), FLEETSLAM_TEST_PORT (default: a free port),
# BUILD_JOBS (passed to the Dockerfile's build stage, default: ninja's own), CONTAINER_TEST_TIMEOUT
# (seconds to wait for SERVING, default 60), CONTAINER_TEST_KEEP_LAYERS=1 (keep every cached
# intermediate image; by default those not used by this build are removed).
set -euo pipefail

STORAGE_DRIVER=vfs
BASE_IMAGE=docker.io/library/debian:bookworm
IMAGE=${FLEETSLAM_IMAGE:-fleetslam:latest}
TIMEOUT=${CONTAINER_TEST_TIMEOUT:-60}
CTR_PREFIX=fleetslam-ctest
RUN_CTR=${CTR_PREFIX}-run
BASE_CTR=${CTR_PREFIX}-base

repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

mode=all
rebuild_base=0
for arg in "$@"; do
  case "$arg" in
    --base-only) mode=base ;;
    --no-build) mode=nobuild ;;
    --rebuild-base) rebuild_base=1 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "container-test: unknown argument: $arg" >&2; exit 2 ;;
  esac
done

log() { echo "container-test: $*"; }
fail() { echo "container-test: FAIL: $*" >&2; exit 1; }
bah() { buildah --storage-driver "$STORAGE_DRIVER" "$@"; }

[[ $(id -u) -eq 0 ]] || fail "run as root (buildah with the vfs driver and debootstrap need it)"

workdir=$(mktemp -d /tmp/fleetslam-ctest.XXXXXX)
server_pid=
base_mnt=

kill_tree() {  # kill a process and all its descendants (by pid, leaves first)
  local pid=$1 child
  for child in $(ps -o pid= --ppid "$pid" 2>/dev/null); do
    kill_tree "$child"
  done
  kill -TERM "$pid" 2>/dev/null || true
}

cleanup() {
  local rc=$?
  set +e
  if [[ -n "$server_pid" ]] && kill -0 "$server_pid" 2>/dev/null; then
    kill_tree "$server_pid"
    for _ in $(seq 1 50); do kill -0 "$server_pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$server_pid" 2>/dev/null && kill -KILL "$server_pid" 2>/dev/null
    wait "$server_pid" 2>/dev/null
  fi
  [[ -n "$base_mnt" ]] && bah umount "$BASE_CTR" >/dev/null 2>&1
  remove_containers
  rm -rf "$workdir"
  if [[ $rc -ne 0 ]]; then
    echo "container-test: FAILED (exit $rc)" >&2
  fi
  exit $rc
}

remove_containers() {  # this script's working containers, from this run or an earlier one, and
  local c              # intermediate ones an interrupted or failed `buildah bud` left (ID-working-container)
  for c in $(bah containers --format '{{.ContainerName}}' 2>/dev/null); do
    if [[ "$c" == "$CTR_PREFIX"* || "$c" =~ ^[0-9a-f]{12}-working-container$ ]]; then
      bah rm "$c" >/dev/null 2>&1 || true
    fi
  done
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---------------------------------------------------------------------------------------------
# 1. tools
# ---------------------------------------------------------------------------------------------
need=()
command -v buildah >/dev/null 2>&1 || need+=(buildah)
command -v debootstrap >/dev/null 2>&1 || need+=(debootstrap)
if [[ ${#need[@]} -gt 0 ]]; then
  log "installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || fail "apt-get update failed"
  apt-get install -y -qq "${need[@]}" >/dev/null || fail "apt-get install ${need[*]} failed"
fi
log "$(buildah --version)"

remove_containers

# ---------------------------------------------------------------------------------------------
# 2. base image docker.io/library/debian:bookworm, made locally
# ---------------------------------------------------------------------------------------------
# Active apt source files of this machine (what apt itself reads: *.list and *.sources).
host_source_files() {
  local f
  if [[ -s /etc/apt/sources.list ]] && grep -Eq '^[[:space:]]*deb[[:space:]]' /etc/apt/sources.list; then
    echo /etc/apt/sources.list
  fi
  for f in /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
    [[ -f "$f" ]] && echo "$f"
  done
  return 0
}

# The Debian mirror for the bookworm suite (not -security, not -updates), from those files.
debian_mirror() {
  local f uri
  for f in $(host_source_files); do
    case "$f" in
      *.sources)
        # deb822 stanzas: print the first URI of a stanza whose Suites has plain "bookworm"
        uri=$(awk '
          /^[[:space:]]*$/ { if (suite && uri) { print uri; exit } ; suite=0; uri=""; next }
          tolower($1) == "uris:"   { uri=$2 }
          tolower($1) == "suites:" { for (i = 2; i <= NF; i++) if ($i == "bookworm") suite=1 }
          END { if (suite && uri) print uri }' "$f" | head -n1) ;;
      *)
        uri=$(awk '$1 == "deb" { i = 2; if ($2 ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
                                 if ($(i+1) == "bookworm") { print $i; exit } }' "$f") ;;
    esac
    if [[ -n "$uri" ]]; then echo "$uri"; return 0; fi
  done
  echo http://deb.debian.org/debian
}

make_base_image() {
  local mirror rootfs f key
  mirror=$(debian_mirror)
  rootfs="$workdir/rootfs"
  log "making base image $BASE_IMAGE: debootstrap --variant=minbase bookworm from $mirror (takes a few minutes)"
  if ! debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$workdir/debootstrap.log" 2>&1; then
    tail -n 30 "$workdir/debootstrap.log" >&2
    fail "debootstrap failed (full log above was $workdir/debootstrap.log)"
  fi

  # apt inside the image must reach the same archive as this machine: use its source files
  # (and any keyring they name that the base lacks) instead of debootstrap's sources.list.
  rm -f "$rootfs/etc/apt/sources.list"
  mkdir -p "$rootfs/etc/apt/sources.list.d"
  for f in $(host_source_files); do
    if [[ "$f" == /etc/apt/sources.list ]]; then
      cp "$f" "$rootfs/etc/apt/sources.list"
    else
      cp "$f" "$rootfs/etc/apt/sources.list.d/"
    fi
    # shellcheck disable=SC2013  # keyring paths have no spaces
    for key in $(grep -hoE '(signed-by=|Signed-By:[[:space:]]*)[^] ]+' "$f" | sed -E 's/^(signed-by=|Signed-By:[[:space:]]*)//'); do
      if [[ -f "$key" && ! -e "$rootfs$key" ]]; then
        mkdir -p "$rootfs$(dirname "$key")"
        cp "$key" "$rootfs$key"
      fi
    done
  done
  # A mirror that serves a dated snapshot needs apt's Valid-Until check off, as it is on this machine.
  if grep -q '^Acquire::Check-Valid-Until "false";' <<<"$(apt-config dump 2>/dev/null)"; then
    echo 'Acquire::Check-Valid-Until "false";' >"$rootfs/etc/apt/apt.conf.d/99snapshot-mirror"
  fi
  # What the official image also does: no package caches, no recommends, keep it small.
  cat >"$rootfs/etc/apt/apt.conf.d/docker-clean" <<'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
EOF
  echo 'APT::Install-Recommends "false";' >"$rootfs/etc/apt/apt.conf.d/docker-no-recommends"
  rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin "$rootfs"/var/cache/apt/archives/*.deb \
         "$rootfs"/var/log/*.log "$rootfs"/var/log/apt/* "$rootfs"/tmp/* "$rootfs"/root/.bash_history
  : >"$rootfs/etc/machine-id" 2>/dev/null || true
  echo "debian-bookworm" >"$rootfs/etc/hostname"

  bah from --name "$BASE_CTR" scratch >/dev/null
  base_mnt=$(bah mount "$BASE_CTR")
  cp -a "$rootfs"/. "$base_mnt"/
  bah umount "$BASE_CTR" >/dev/null
  base_mnt=
  bah config --cmd bash --env PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    --label org.opencontainers.image.description="Debian bookworm minbase (debootstrap, made by scripts/container-test.sh)" \
    "$BASE_CTR"
  bah commit --quiet --rm "$BASE_CTR" "$BASE_IMAGE" >/dev/null
  rm -rf "$rootfs"
  log "base image $BASE_IMAGE committed"
}

if [[ $rebuild_base -eq 1 ]] && bah inspect --type image "$BASE_IMAGE" >/dev/null 2>&1; then
  log "removing base image $BASE_IMAGE (--rebuild-base)"
  bah rmi "$BASE_IMAGE" >/dev/null || fail "cannot remove $BASE_IMAGE (an image built on it still exists? remove it first)"
fi
if bah inspect --type image "$BASE_IMAGE" >/dev/null 2>&1; then
  log "base image $BASE_IMAGE already in buildah's storage"
else
  make_base_image
fi
[[ $mode == base ]] && { log "base image ready"; exit 0; }

# ---------------------------------------------------------------------------------------------
# 3. build the image
# ---------------------------------------------------------------------------------------------
# Intermediate images (--layers cache) that the build just made or reused are kept, so that the next
# run reuses them (the install-deps.sh layer alone saves ~5 minutes); older dangling ones are
# removed, as with the vfs driver every layer is a full copy of the filesystem (~3 GB each).
prune_stale_layers() {  # buildah lists as dangling only unnamed images without children: go leaf by leaf
  local keep=$1 id removed=0 stale
  for _ in $(seq 1 50); do
    stale=()
    for id in $(bah images --all --no-trunc --filter dangling=true --format '{{.ID}}' 2>/dev/null); do
      id=${id#sha256:}
      grep -qx "${id:0:11}" <<<"$keep" || stale+=("$id")
    done
    [[ ${#stale[@]} -eq 0 ]] && break
    bah rmi "${stale[@]}" >/dev/null 2>&1 || break
    removed=$((removed + ${#stale[@]}))
  done
  [[ $removed -eq 0 ]] || log "removed stale intermediate images of earlier builds"
}

if [[ $mode != nobuild ]]; then
  log "building $IMAGE from $repo_root/Dockerfile (buildah output below, also in $workdir/bud.log)"
  build_args=()
  [[ -n "${BUILD_JOBS:-}" ]] && build_args+=(--build-arg "BUILD_JOBS=$BUILD_JOBS")
  start=$(date +%s)
  # --format docker: the OCI image format has no HEALTHCHECK; buildah would drop it.
  if ! (cd "$repo_root" && nice -n 10 buildah --storage-driver "$STORAGE_DRIVER" bud --isolation chroot \
          --pull=never --format docker --layers --force-rm "${build_args[@]}" -t "$IMAGE" . 2>&1 | tee "$workdir/bud.log"); then
    fail "buildah bud failed (see the output above)"
  fi
  log "image $IMAGE built in $(( $(date +%s) - start )) s"
  if [[ "${CONTAINER_TEST_KEEP_LAYERS:-0}" != 1 ]]; then
    prune_stale_layers "$(sed -En 's/^--> (Using cache )?([0-9a-f]{11}).*/\2/p' "$workdir/bud.log")"
  fi
fi
bah inspect --type image "$IMAGE" >/dev/null 2>&1 || fail "image $IMAGE not found in buildah's storage"

# ---------------------------------------------------------------------------------------------
# 4. run it and check it
# ---------------------------------------------------------------------------------------------
free_port() {
  local p
  if [[ -n "${FLEETSLAM_TEST_PORT:-}" ]]; then echo "$FLEETSLAM_TEST_PORT"; return; fi
  if command -v python3 >/dev/null 2>&1; then
    python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
    return
  fi
  for p in $(seq 50151 50999); do
    if [[ -z "$(ss -Hltn "sport = :$p" 2>/dev/null)" ]]; then echo "$p"; return; fi
  done
  fail "no free loopback port found"
}

bah from --pull-never --name "$RUN_CTR" "$IMAGE" >/dev/null || fail "buildah from $IMAGE failed"
crun() { bah run --isolation chroot "$RUN_CTR" -- "$@"; }

failures=0
check() {  # check NAME: passes when the previous command's status was 0
  if [[ $1 -eq 0 ]]; then log "PASS: $2"; else echo "container-test: FAIL: $2" >&2; failures=$((failures + 1)); fi
}

# (b) every shared library of both binaries resolves inside the image
ldd_out=$(crun sh -c 'ldd /usr/local/bin/fleetslam-server /usr/local/bin/fleetslam' 2>&1) || true
if grep -q 'not found' <<<"$ldd_out"; then
  grep 'not found' <<<"$ldd_out" >&2
  check 1 "ldd: missing shared libraries in the runtime image (above)"
elif ! grep -q 'libc.so' <<<"$ldd_out"; then
  echo "$ldd_out" >&2
  check 1 "ldd did not run on the binaries"
else
  check 0 "ldd: all $(grep -c '=>' <<<"$ldd_out") library references of both binaries resolve, none 'not found'"
fi

# no -dev package in the runtime image
dev_pkgs=$(crun sh -c "dpkg-query -W -f='\${Package}\n' | grep -E -- '-dev(:|\$)' || true")
[[ -z "$dev_pkgs" ]]
check $? "no -dev package in the runtime image${dev_pkgs:+ (found: ${dev_pkgs//$'\n'/ })}"

# runs as the non-root user fleetslam
user_out=$(crun id -un 2>&1 || true)
[[ "$user_out" == fleetslam ]]
check $? "container user is fleetslam (got: $user_out)"

# (a) the server answers the gRPC health check as SERVING
port=$(free_port)
log "starting fleetslam-server in container $RUN_CTR on 127.0.0.1:$port"
# Plain text on the container's loopback (the shipped config says neither TLS nor insecure; docs/security.md).
bah run --isolation chroot "$RUN_CTR" -- fleetslam-server --config /etc/fleetslam/server.yaml \
  --listen "127.0.0.1:$port" --insecure >"$workdir/server.log" 2>&1 &
server_pid=$!

status_out=
serving=1
deadline=$(( $(date +%s) + TIMEOUT ))
while [[ $(date +%s) -lt $deadline ]]; do
  if ! kill -0 "$server_pid" 2>/dev/null; then
    log "server exited early; its log:"; sed 's/^/  | /' "$workdir/server.log" >&2
    break
  fi
  if status_out=$(crun fleetslam --server "127.0.0.1:$port" status --json 2>&1) \
      && grep -Eq '"serving": *true' <<<"$status_out"; then
    serving=0
    break
  fi
  sleep 1
done
if [[ $serving -eq 0 ]]; then
  log "health check output: $(echo "$status_out" | tr -s ' \n' ' ')"
else
  echo "last status output: $status_out" >&2
  sed 's/^/  server| /' "$workdir/server.log" >&2 || true
fi
check $serving "CLI query: 'fleetslam --server 127.0.0.1:$port status --json' reports serving"
if [[ $serving -eq 0 ]]; then
  health_out=$(crun fleetslam --server "127.0.0.1:$port" health 2>&1)
  [[ "$health_out" == SERVING ]]
  check $? "gRPC health check (grpc.health.v1) answers SERVING via 'fleetslam health' (got: $health_out)"
fi

# the image's own HEALTHCHECK command (it targets port 50051: run it with the port substituted)
hc=$(bah inspect --type image --format '{{if .Docker.Config.Healthcheck}}{{range .Docker.Config.Healthcheck.Test}}{{.}}{{"\x1f"}}{{end}}{{end}}' "$IMAGE" 2>/dev/null || true)
if [[ -z "$hc" ]]; then
  check 1 "image has a HEALTHCHECK"
elif [[ $serving -eq 0 ]]; then
  IFS=$'\x1f' read -r -a hc_argv <<<"${hc%$'\x1f'}"
  kind=${hc_argv[0]}; hc_argv=("${hc_argv[@]:1}")
  hc_argv=("${hc_argv[@]//127.0.0.1:50051/127.0.0.1:$port}")
  if [[ $kind == CMD-SHELL ]]; then crun sh -c "${hc_argv[*]}" >/dev/null 2>&1; else crun "${hc_argv[@]}" >/dev/null 2>&1; fi
  check $? "image HEALTHCHECK command ($kind ${hc_argv[*]}) exits 0"
fi

# SIGTERM to the server itself (buildah run would pass a SIGTERM it gets on as a kill): it drains
# and exits 0, and buildah run returns its exit status.
if [[ -n "$server_pid" ]] && kill -0 "$server_pid" 2>/dev/null; then
  leaf=$server_pid   # buildah -> buildah-chroot-runtime -> buildah-chroot-exec -> fleetslam-server
  while child=$(ps -o pid= --ppid "$leaf" 2>/dev/null | head -n1) && [[ -n "${child// /}" ]]; do
    leaf=${child// /}
  done
  kill -TERM "$leaf" 2>/dev/null || true
  for _ in $(seq 1 400); do kill -0 "$server_pid" 2>/dev/null || break; sleep 0.1; done
  if kill -0 "$server_pid" 2>/dev/null; then
    check 1 "server exits within 40 s of SIGTERM"
  else
    server_rc=0
    wait "$server_pid" 2>/dev/null || server_rc=$?
    server_pid=
    [[ $server_rc -eq 0 ]] && grep -q 'draining' "$workdir/server.log"
    check $? "server drains and exits 0 on SIGTERM (exit status $server_rc)"
  fi
fi

# ---------------------------------------------------------------------------------------------
# 5. size
# ---------------------------------------------------------------------------------------------
log "images:"
bah images | sed 's/^/  /'
size=$(bah images --format '{{.Size}}' "$IMAGE" 2>/dev/null | head -n1)
log "image $IMAGE size: ${size:-unknown}"

if [[ $failures -ne 0 ]]; then
  fail "$failures check(s) failed"
fi
log "all checks passed"
