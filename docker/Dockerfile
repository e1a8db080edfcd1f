# hem in a container. The image runs the same setup script as the README, so what CI tests is
# what the image runs. Build from the repository root: docker build -f docker/Dockerfile .
# Run: docker run -p 8080:8080 -e HEM_API_TOKEN=... -v hem-data:/srv/hem/data IMAGE
# (listening on 0.0.0.0 inside the container is off loopback, so writes need the token).
FROM debian:12
WORKDIR /srv/hem
COPY . .
RUN scripts/setup.sh && rm -rf build/release/tests build/release/bench
EXPOSE 8080
VOLUME /srv/hem/data
CMD ["build/release/hem", "serve", "--host", "0.0.0.0", "--port", "8080", "--db", "data/hem.sqlite"]
