# fleetslam: gRPC SLAM server + CLI, on Debian bookworm.
#
#   docker build -t fleetslam:latest .            (or: podman build / buildah bud)
#   docker run --rm -p 50051:50051 fleetslam:latest --insecure      (plain text; TLS and tokens: docs/security.md)
#
# Two stages: "build" has the whole toolchain and the -dev packages (about 3.2 GB, thrown away);
# the runtime stage has only the shared libraries the two binaries load, verified with ldd by
# scripts/container-test.sh. See docs/container.md.

ARG DEBIAN_IMAGE=debian:bookworm

# ---------------------------------------------------------------------------------------------
FROM ${DEBIAN_IMAGE} AS build

ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src

# Dependencies first: this layer is reused as long as install-deps.sh does not change.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh --no-browser

COPY . .

# Parallel compile jobs; empty means ninja's default (cores + 2).
ARG BUILD_JOBS=
# ccache has nothing to reuse in a fresh build stage: CCACHE_DISABLE avoids filling the layer.
RUN export CCACHE_DISABLE=1 \
 && cmake -S . -B /build -G Ninja \
        -DCMAKE_BUILD_TYPE=Release \
        -DFLEETSLAM_BUILD_TESTS=OFF \
        -DFLEETSLAM_BUILD_BENCHMARKS=OFF \
 && cmake --build /build ${BUILD_JOBS:+--parallel ${BUILD_JOBS}} \
 && strip --strip-unneeded /build/bin/fleetslam-server /build/bin/fleetslam \
 && /build/bin/fleetslam-server --help >/dev/null \
 && /build/bin/fleetslam --help >/dev/null

# ---------------------------------------------------------------------------------------------
FROM ${DEBIAN_IMAGE} AS runtime

ARG VERSION=dev
LABEL org.opencontainers.image.title="fleetslam" \
      org.opencontainers.image.description="fleetslam gRPC SLAM server (fleetslam-server) and CLI (fleetslam)" \
      org.opencontainers.image.version="${VERSION}" \
      org.opencontainers.image.base.name="docker.io/library/debian:bookworm"

# Runtime shared libraries only (Debian bookworm package names, no -dev packages). Their own
# dependencies (Abseil, SuiteSparse, BLAS/LAPACK, glog, Boost, OpenMP ...) come along.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
        libgrpc++1.51 libgrpc29 libprotobuf32 \
        libyaml-cpp0.7 \
        libspdlog1.10 libfmt9 \
        libpng16-16 \
        libceres3 \
        liboctomap1.9 \
        libgeographiclib23 \
        libsqlite3-0 \
        libssl3 \
        libprometheus-cpp-core1.0 libprometheus-cpp-pull1.0 \
        libcpp-httplib0.11 \
        libpcl-common1.13 libpcl-kdtree1.13 libpcl-search1.13 libpcl-registration1.13 \
        libpcl-features1.13 libpcl-filters1.13 libpcl-segmentation1.13 \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/log/apt/* /var/log/dpkg.log

RUN groupadd --system --gid 10001 fleetslam \
 && useradd --system --uid 10001 --gid fleetslam --home-dir /var/lib/fleetslam --create-home \
        --shell /usr/sbin/nologin fleetslam

COPY --from=build /build/bin/fleetslam-server /build/bin/fleetslam /usr/local/bin/
COPY config/server.yaml /etc/fleetslam/server.yaml

USER fleetslam
WORKDIR /var/lib/fleetslam

EXPOSE 50051

# Uses the image's own CLI: it asks the standard gRPC health service (grpc.health.v1) and exits 0 on SERVING.
# (Kept by docker and by podman/buildah with --format docker; the OCI image format has no HEALTHCHECK.)
HEALTHCHECK --interval=30s --timeout=10s --start-period=15s --retries=3 \
    CMD ["fleetslam", "--server", "127.0.0.1:50051", "health"]

# Arguments given to `docker run IMAGE ...` are appended (e.g. --ready-file /tmp/ready).
ENTRYPOINT ["fleetslam-server", "--config", "/etc/fleetslam/server.yaml", "--listen", "0.0.0.0:50051"]
