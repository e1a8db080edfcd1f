# hem in a container. The image runs the same setup script as the README, so what CI tests is
# what the image runs. Build from the repository root: docker build -f docker/Dockerfile .
FROM debian:12 AS build
WORKDIR /src
COPY . .
RUN scripts/setup.sh

FROM debian:12-slim
RUN apt-get update -q && apt-get install -y -q --no-install-recommends libstdc++6 \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/build/release/hem /usr/local/bin/hem
ENTRYPOINT ["hem"]
CMD ["presets"]
