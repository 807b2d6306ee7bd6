# syntax=docker/dockerfile:1
# photonfarm-server: the HTTP API + SQLite store. Build from the repository root:
#   docker build -f deploy/docker/server.Dockerfile -t photonfarm-server .
# (server.Dockerfile.dockerignore beside this file is the build context's ignore list.)

# ---- build stage: the project's own install-deps + build scripts, tests off ----
FROM debian:12 AS build
SHELL ["/bin/bash", "-o", "pipefail", "-c"]
WORKDIR /src
COPY scripts/install-deps scripts/install-deps
RUN bash scripts/install-deps && rm -rf /var/lib/apt/lists/*
COPY . .
# Configure first with tests off; scripts/build re-runs cmake on the same dir, which keeps the cache.
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPHOTONFARM_BUILD_TESTS=OFF \
 && bash scripts/build \
 && mkdir -p /out/bin /out/web \
 && install -m 0755 build/server/photonfarm-server /out/bin/ \
 && if [ -d web ]; then cp -r web/. /out/web/; fi \
 && strip --strip-debug /out/bin/*

# ---- runtime stage: runtime libraries + the binary only ----
FROM debian:12-slim
ARG UID=10001
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libsqlite3-0 libcpp-httplib0.11 libzip4 curl \
 && rm -rf /var/lib/apt/lists/* \
 && groupadd --system --gid "${UID}" photonfarm \
 && useradd --system --uid "${UID}" --gid photonfarm --home-dir /data --shell /usr/sbin/nologin photonfarm \
 && mkdir -p /data && chown photonfarm:photonfarm /data
COPY --from=build /out/bin/photonfarm-server /usr/local/bin/photonfarm-server
COPY --from=build /out/web /usr/share/photonfarm/web
ENV PHOTONFARM_DATA_DIR=/data \
    PHOTONFARM_PORT=8080 \
    PHOTONFARM_WEB_DIR=/usr/share/photonfarm/web
USER ${UID}:${UID}
VOLUME ["/data"]
EXPOSE 8080
STOPSIGNAL SIGTERM
# (the check assumes the default port 8080; change it with PHOTONFARM_PORT)
HEALTHCHECK --interval=15s --timeout=3s --start-period=10s --retries=3 \
  CMD ["curl", "-fsS", "-o", "/dev/null", "http://127.0.0.1:8080/healthz"]
# Tokens come from the environment (PHOTONFARM_CLIENT_TOKEN, PHOTONFARM_WORKER_TOKEN).
ENTRYPOINT ["/usr/local/bin/photonfarm-server"]
CMD ["--host", "0.0.0.0"]
