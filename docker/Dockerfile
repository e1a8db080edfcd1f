# hem in a container, on Debian 12. The build stage runs the README's own setup script, so the
# image runs what CI tests; the runtime stage holds hem, the dashboard and the Debian packages
# of the libraries hem links. Build from the repository root:
#
#   docker build -f docker/Dockerfile -t hem .
#   docker run -p 127.0.0.1:8080:8080 -e HEM_API_TOKEN=... -v hem-data:/srv/hem/data hem
#
# or docker compose -f docker/compose.yaml up --build. Inside the container hem listens on
# 0.0.0.0, which is off loopback, so it needs HEM_API_TOKEN and writes need the token.

FROM debian:12 AS build
WORKDIR /src/hem
COPY . .
RUN scripts/setup.sh && docker/runtime-packages.sh build/release/hem >/runtime-packages

FROM debian:12-slim
COPY --from=build /runtime-packages /tmp/runtime-packages
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive xargs -a /tmp/runtime-packages \
      apt-get install -y -q --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages \
 && useradd --system --home-dir /srv/hem --shell /usr/sbin/nologin hem \
 && mkdir -p /srv/hem/data && chown hem:hem /srv/hem/data
COPY --from=build /src/hem/build/release/hem /opt/hem/bin/hem
COPY --from=build /src/hem/web /opt/hem/web
COPY docker/healthcheck.sh /opt/hem/bin/healthcheck
USER hem
WORKDIR /srv/hem
VOLUME /srv/hem/data
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=60s --retries=3 CMD ["/opt/hem/bin/healthcheck"]
ENTRYPOINT ["/opt/hem/bin/hem"]
CMD ["serve", "--host", "0.0.0.0", "--port", "8080", "--db", "/srv/hem/data/hem.sqlite", "--web", "/opt/hem/web"]
