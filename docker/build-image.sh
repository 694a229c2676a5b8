#!/usr/bin/env bash
# `make image`: the Debian base images where they are missing
# (docker/base-images.sh), then docker/Dockerfile built as topomatch:latest.
#   usage: docker/build-image.sh [TAG]
set -euo pipefail
cd "$(dirname "$0")/.."
tag=${1:-topomatch:latest}
engine=$(docker/engine.sh)
docker/base-images.sh
flags=()
case "$engine" in
  # Host networking: the build stage's apt-get and npm need the network, and
  # podman's own network setup is not available in every sandbox. The limits
  # are those runc can set there; the base images are local only.
  # The docker format: OCI images drop HEALTHCHECK.
  podman*) flags=(--format docker --network=host --ulimit nofile=1024:1024 --ulimit nproc=4096:4096 --pull=never) ;;
  docker*) flags=(--network=host) ;;
esac
# The host's CA bundle, for the build stage's npm (docker/Dockerfile).
for bundle in /etc/ssl/certs/ca-certificates.crt /etc/pki/tls/certs/ca-bundle.crt; do
  if [ -f "$bundle" ]; then flags+=(--secret "id=hostca,src=$bundle"); break; fi
done
start=$(date +%s)
$engine build "${flags[@]}" -f docker/Dockerfile -t "$tag" .
echo "image: built $tag in $(( $(date +%s) - start )) s; $($engine image inspect --format '{{.Size}}' "$tag" | awk '{printf "%.1f MB", $1 / 1e6}')"
