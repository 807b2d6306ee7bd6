# syntax=docker/dockerfile:1
# photonfarm worker (and the `photonfarm render` CLI for the Indexed Job). Build from the repository root:
#   docker build -f deploy/docker/worker.Dockerfile -t photonfarm-worker .
# Run on a GPU host with the NVIDIA Container Toolkit: `docker run --gpus all ...` (or
# `--runtime nvidia`); the toolkit injects the driver's libEGL_nvidia.so.0 because of
# NVIDIA_DRIVER_CAPABILITIES=graphics below, and libglvnd finds it through 10_nvidia.json.

# ---- build stage: the project's own install-deps + build scripts, tests off ----
FROM debian:12 AS build
SHELL ["/bin/bash", "-o", "pipefail", "-c"]
WORKDIR /src
COPY scripts/install-deps scripts/install-deps
RUN bash scripts/install-deps && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPHOTONFARM_BUILD_TESTS=OFF \
 && bash scripts/build \
 && mkdir -p /out/bin \
 && install -m 0755 build/worker/photonfarm /out/bin/ \
 && strip --strip-debug /out/bin/*

# ---- runtime stage ----
FROM debian:12-slim
ARG UID=10001
# libglvnd dispatch (libEGL.so.1, libOpenGL.so.0); the vendor library comes from the host
# driver (NVIDIA) or, as a software fallback without a GPU, Mesa's llvmpipe (libegl-mesa0 +
# libgl1-mesa-dri). `photonfarm worker --require-gpu` refuses to serve on the fallback.
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libegl1 libopengl0 libegl-mesa0 libgl1-mesa-dri \
      libopenimageio2.4 libsqlite3-0 libcpp-httplib0.11 libzip4 ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && mkdir -p /usr/share/glvnd/egl_vendor.d \
 && printf '{\n  "file_format_version": "1.0.0",\n  "ICD": { "library_path": "libEGL_nvidia.so.0" }\n}\n' \
      > /usr/share/glvnd/egl_vendor.d/10_nvidia.json \
 && groupadd --system --gid "${UID}" photonfarm \
 && useradd --system --uid "${UID}" --gid photonfarm --groups video --home-dir /cache --shell /usr/sbin/nologin photonfarm \
 && mkdir -p /cache /out && chown photonfarm:photonfarm /cache /out
COPY --from=build /out/bin/photonfarm /usr/local/bin/photonfarm
ENV NVIDIA_VISIBLE_DEVICES=all \
    NVIDIA_DRIVER_CAPABILITIES=graphics,compute,utility
USER ${UID}:${UID}
VOLUME ["/cache"]
# SIGTERM: the worker finishes its current pass, uploads a checkpoint, and exits; give it time
# (docker stop -t / terminationGracePeriodSeconds).
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/photonfarm"]
CMD ["--help"]
