#!/usr/bin/env bash
# A curl-driven walkthrough of a running topomatch server. Each step checks the
# answer and the script exits non-zero at the first one that is wrong.
#   usage: docs/demo.sh BASE_URL TOKEN_FILE QUERY_MESH
#   e.g.   docs/demo.sh http://127.0.0.1:8080 demo-data/admin-token demo-data/creature-k4-s1-p3.off
set -euo pipefail
base=${1:?usage: $0 BASE_URL TOKEN_FILE QUERY_MESH}/api/v1
token=$(cat "${2:?token file}")
query=${3:?query mesh}
body=$(mktemp); variant=$(mktemp --suffix=.off); trap 'rm -f "$body" "$variant"' EXIT

fail() { echo "demo.sh: FAIL: $*" >&2; exit 1; }
# call METHOD PATH [curl args...]: sets $status, leaves the body in $body
call() {
  local method=$1 path=$2; shift 2
  status=$(curl -sS -o "$body" -w '%{http_code}' -X "$method" "$@" "$base$path") || fail "$method $path: no answer"
}
expect() { [ "$status" = "$1" ] || fail "expected HTTP $1, got $status: $(head -c 300 "$body")"; }

echo "== health"
call GET /healthz; expect 200
jq -e '.status == "ok"' "$body" >/dev/null || fail "healthz is not ok"
echo "server is up with $(jq -r '.models' "$body") models"

echo; echo "== search by upload: $query"
call POST "/search?k=5" --data-binary @"$query"; expect 200
n=$(jq '.results | length' "$body")
[ "$n" -gt 0 ] || fail "no results"
printf '%-4s %-32s %-20s %s\n' rank name label score
jq -r '.results | to_entries[] | [(.key+1), .value.name, (.value.label // "-"), (.value.score*1000|round/1000)] | @tsv' "$body" |
  while IFS=$'\t' read -r r name label score; do printf '%-4s %-32s %-20s %s\n' "$r" "$name" "$label" "$score"; done
jq -e '[.results[].score] | . == (sort | reverse)' "$body" >/dev/null || fail "results are not sorted by score"

echo; echo "== ingest as admin"
# A comment line makes the bytes new, so the server stores a new model (identical
# bytes would return the stored one, and deleting that would change the collection).
{ cat "$query"; echo "# demo.sh walkthrough $(date +%s%N)"; } > "$variant"
call POST "/admin/models?name=walkthrough-model&label=walkthrough" \
  -H "Authorization: Bearer $token" -H "Content-Type: model/off" --data-binary @"$variant"
expect 201
id=$(jq -r '.id' "$body")
[ -n "$id" ] && [ "$id" != null ] || fail "ingest returned no id"
echo "stored as model $id (HTTP $status)"
call GET "/models/$id"; expect 200
echo "model $id has $(jq '.points | length' "$body") topological points"

echo; echo "== similar to the stored model"
call GET "/models/$id/similar?k=3"; expect 200
jq -r '.results[] | "  \(.name)  \(.score)"' "$body"

echo; echo "== delete it again"
call DELETE "/admin/models/$id" -H "Authorization: Bearer $token"
[ "$status" = 200 ] || [ "$status" = 204 ] || fail "delete answered $status"
call GET "/models/$id"; expect 404
echo "model $id is gone (GET answers 404)"

echo; echo "== an error: a body that is no mesh"
call POST "/search" --data-binary "this is not a mesh"
[ "${status:0:1}" = 4 ] || fail "garbage upload answered $status, expected 4xx"
echo "HTTP $status: $(jq -c '.error' "$body")"
jq -e '.error.code and .error.message' "$body" >/dev/null || fail "error body lacks code/message"

echo; echo "demo.sh: all steps passed"
