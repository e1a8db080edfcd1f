# hem with its SQLite database on a named volume, health-checked on GET /api/health.
#
#   export HEM_API_TOKEN=$(openssl rand -hex 16); echo "API token: $HEM_API_TOKEN"
#   docker compose -f docker/compose.yaml up --build      (or podman compose, the same file)
#
# The dashboard is then on http://127.0.0.1:8080/; it asks for the token on the first write, so
# keep the one printed above (scripts send it as Authorization: Bearer ...).
services:
  hem:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: hem:latest
    environment:
      # Listening on 0.0.0.0 inside the container is off loopback: hem refuses to start without it.
      HEM_API_TOKEN: ${HEM_API_TOKEN:?set HEM_API_TOKEN, the bearer token every write must carry}
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - hem-data:/srv/hem/data
    healthcheck:
      test: ["CMD", "/opt/hem/bin/healthcheck"]
      interval: 10s
      timeout: 3s
      start_period: 60s
      retries: 3
    restart: unless-stopped

volumes:
  hem-data:
