#!/usr/bin/env bash
# `make image-test`: runs the image as a user would and checks what they would.
# A named volume for /data, the admin token from a file, host networking on a
# free port; the health check; two generated creatures ingested through the
# admin endpoint; a search with another pose of the first, which must come
# first; the page at /; the container stopped and a new one started on the
# same volume, which must still hold both models.
#   usage: docker/image-test.sh [TAG]     (make image builds TAG first)
set -euo pipefail
cd "$(dirname "$0")/.."
tag=${1:-topomatch:latest}
engine=$(docker/engine.sh)
run_flags=()
case "$engine" in podman*) run_flags=(--ulimit nofile=1024:1024 --ulimit nproc=4096:4096) ;; esac
# podman without systemd says on every run and removal that it cannot add a
# timer for the health check; the check itself is run below by hand.
engine_quiet() { $engine "$@" 2> >(grep -v 'systemd connection' >&2); }
name=topomatch-image-test-$$
volume=$name-data
work=$(mktemp -d)
cleanup() {
  engine_quiet rm -f "$name" >/dev/null || true
  $engine volume rm -f "$volume" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "image-test: FAILED: $*" >&2
  $engine logs "$name" 2>&1 | tail -20 >&2 || true
  exit 1
}
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
base=http://127.0.0.1:$port
head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n' >"$work/token"
chmod 644 "$work/token"
$engine volume create "$volume" >/dev/null

start_server() {
  engine_quiet run -d --name "$name" --network=host "${run_flags[@]}" \
    -v "$volume:/data" -v "$work/token:/run/secrets/admin-token:ro" \
    -e TOPOMATCH_ADMIN_TOKEN_FILE=/run/secrets/admin-token -e TOPOMATCH_PORT="$port" "$tag" >/dev/null
  for _ in $(seq 1 60); do
    curl -fsS "$base/api/v1/healthz" >/dev/null 2>&1 && return 0
    sleep 0.5
  done
  fail "no answer on $base/api/v1/healthz within 30 s"
}
generate() {  # the image's own binary writes the meshes
  $engine run --rm "${run_flags[@]}" --entrypoint /bin/sh "$tag" -c \
    "topomatch generate $* -o /tmp/m.off >/dev/null && cat /tmp/m.off"
}

t0=$(date +%s)
start_server
case "$engine" in
  podman*) $engine healthcheck run "$name" >/dev/null || fail "the image's HEALTHCHECK fails" ;;
esac
[ "$($engine exec "$name" id -u)" != 0 ] || fail "the server runs as root"
generate --limbs 4 --species 1 --pose 2 --vertices 3000 >"$work/four.off"
generate --limbs 6 --species 3 --pose 2 --vertices 3000 >"$work/six.off"
generate --limbs 4 --species 1 --pose 9 --vertices 3000 >"$work/four-again.off"
for model in four:quadruped six:hexapod; do
  file=${model%%:*}
  status=$(curl -s -o "$work/ingest.json" -w '%{http_code}' -H "Authorization: Bearer $(cat "$work/token")" \
    --data-binary @"$work/$file.off" "$base/api/v1/admin/models?name=$file&label=${model##*:}")
  [ "$status" = 201 ] || fail "ingest of $file answered $status: $(cat "$work/ingest.json")"
done
status=$(curl -s -o "$work/unauthorised.json" -w '%{http_code}' --data-binary @"$work/six.off" \
  "$base/api/v1/admin/models?name=intruder")
[ "$status" = 401 ] || fail "an ingest without the token answered $status"
curl -fsS --data-binary @"$work/four-again.off" "$base/api/v1/search?k=2" >"$work/search.json" ||
  fail "search failed"
first=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["results"][0]["name"])' "$work/search.json")
[ "$first" = four ] || fail "another pose of 'four' ranked '$first' first: $(cat "$work/search.json")"
curl -fsS "$base/" | grep -q '<html' || fail "the page at / is not served"

engine_quiet stop -t 10 "$name" >/dev/null
engine_quiet rm "$name" >/dev/null
start_server
count=$(curl -fsS "$base/api/v1/models" | python3 -c 'import json, sys; print(len(json.load(sys.stdin)["models"]))')
[ "$count" = 2 ] || fail "after a restart on the same volume the server holds $count models, not 2"
echo "image-test: passed in $(( $(date +%s) - t0 )) s ($tag: health, non-root, ingest 201 and 401, search ranks the pose first, page, restart keeps the models)"
