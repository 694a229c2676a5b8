# docker compose -f docker/compose.yaml up --build
# Put the admin token in docker/admin-token.txt first (e.g. `openssl rand -hex 24 > docker/admin-token.txt`).
services:
  topomatch:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: topomatch:latest
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - topomatch-data:/data
    environment:
      TOPOMATCH_ADMIN_TOKEN_FILE: /run/secrets/topomatch_admin_token
    secrets:
      - topomatch_admin_token
    restart: unless-stopped
    # Limits runc can set in an unprivileged sandbox (docs/operations.md).
    ulimits:
      nofile: 1024
      nproc: 4096

volumes:
  topomatch-data:

secrets:
  topomatch_admin_token:
    file: ./admin-token.txt
