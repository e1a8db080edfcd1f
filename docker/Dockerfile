# hem in a container, on Debian 12. The build stage installs the Debian packages of the README's
# setup script (its own list, read from it) and compiles hem alone: the tests and benchmarks,
# 70 % of a full build, are CI's. The runtime stage holds hem, the dashboard, the docs it serves
# as Help, and the Debian packages of the libraries hem links. Build from the repository root:
#
#   docker build -f docker/Dockerfile -t hem .          (podman build --format docker … alike)
#   docker run -p 127.0.0.1:8080:8080 -e HEM_API_TOKEN=... -v hem-data:/srv/hem/data hem
#
# or docker compose -f docker/compose.yaml up --build. Inside the container hem listens on
# 0.0.0.0, which is off loopback, so it needs HEM_API_TOKEN and writes need the token.
# scripts/test-container.sh builds this image and checks all of the above.

FROM debian:12 AS build
SHELL ["/bin/bash", "-o", "pipefail", "-c"]
WORKDIR /src/hem
# The packages first, from scripts/setup.sh's `packages=( … )`, so that a change of the sources
# does not download them again.
COPY scripts/setup.sh scripts/setup.sh
RUN eval "$(sed -n '/^packages=(/,/^)/p' scripts/setup.sh)" \
 && (( ${#packages[@]} > 5 )) \
 && apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${packages[@]}" \
 && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset release -DHEM_BUILD_TESTS=OFF -DHEM_BUILD_BENCHMARKS=OFF >/dev/null \
 && cmake --build --preset release --target hem \
 && docker/runtime-packages.sh build/release/hem >/runtime-packages

FROM debian:12-slim
COPY --from=build /runtime-packages /tmp/runtime-packages
# A fixed numeric uid, so that USER is numeric (Kubernetes' runAsNonRoot can check it) and a
# bind-mounted data folder can be given to it: chown 10001 DIR.
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive xargs -a /tmp/runtime-packages \
      apt-get install -y -q --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages \
 && groupadd --system --gid 10001 hem \
 && useradd --system --uid 10001 --gid 10001 --home-dir /srv/hem --shell /usr/sbin/nologin hem \
 && mkdir -p /srv/hem/data && chown 10001:10001 /srv/hem/data
# hem finds share/hem/web (and docs/ beside it for Help) from its own folder: no --web needed.
COPY --from=build /src/hem/build/release/hem /opt/hem/bin/hem
COPY --from=build /src/hem/web /opt/hem/share/hem/web
COPY --from=build /src/hem/docs /opt/hem/share/hem/docs
COPY docker/healthcheck.sh /opt/hem/bin/healthcheck
USER 10001:10001
WORKDIR /srv/hem
VOLUME /srv/hem/data
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=60s --retries=3 CMD ["/opt/hem/bin/healthcheck"]
ENTRYPOINT ["/opt/hem/bin/hem"]
CMD ["serve", "--host", "0.0.0.0", "--port", "8080", "--db", "/srv/hem/data/hem.sqlite"]
