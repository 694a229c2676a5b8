#!/usr/bin/env bash
# `make demo`: generate a demo collection with topomatch's own generator, ingest it into
# DB, then serve it on 127.0.0.1:PORT. A second run reuses the generated files and
# the database (ingest skips models it already holds).
#   usage: docs/demo-serve.sh TOPOMATCH_BINARY [DB] [PORT]
set -euo pipefail
bin=${1:?usage: $0 TOPOMATCH_BINARY [DB] [PORT]}
db=${2:-demo.db}
port=${3:-8080}
data=${DEMO_DATA:-demo-data}
vertices=${DEMO_VERTICES:-4000}
mkdir -p "$data"

# 8 creature species (limb count x build), 6 poses each, plus plain shapes.
species=("2 0" "2 1" "4 0" "4 1" "5 2" "6 0" "6 3" "8 1")
labels="$data/labels.csv"
tmp_labels=$(mktemp)
echo "file,class" > "$tmp_labels"
generated=0
for s in "${species[@]}"; do
  read -r limbs sp <<<"$s"
  for pose in 0 1 2 3 4 5; do
    name="creature-k${limbs}-s${sp}-p${pose}.off"
    if [ ! -s "$data/$name" ]; then
      "$bin" generate --shape creature --limbs "$limbs" --species "$sp" --pose "$pose" \
        --vertices "$vertices" -o "$data/$name"
      generated=$((generated + 1))
    fi
    echo "$name,creature-k${limbs}-s${sp}" >> "$tmp_labels"
  done
done
for shape in sphere ellipsoid torus double_torus; do
  for seed in 0 1 2; do
    name="$shape-$seed.off"
    if [ ! -s "$data/$name" ]; then
      "$bin" generate --shape "$shape" --seed "$seed" --vertices $((vertices - 1000 * seed)) -o "$data/$name"
      generated=$((generated + 1))
    fi
    echo "$name,$shape" >> "$tmp_labels"
  done
done
mv "$tmp_labels" "$labels"
echo "demo: $generated meshes generated in $data/"

"$bin" ingest --db "$db" --labels "$labels" --jobs "$(nproc)" "$data"

token_file="$data/admin-token"
if [ ! -s "$token_file" ]; then
  head -c 24 /dev/urandom | od -An -tx1 | tr -d ' \n' > "$token_file"
  chmod 600 "$token_file"
fi
token=$(cat "$token_file")
base="http://127.0.0.1:$port/api/v1"
cat <<EOT

topomatch demo: $("$bin" models --db "$db" --json | jq .total) models in $db
admin token: $token   (in $token_file)

Open the web page: http://127.0.0.1:$port/
  (drop a file from $data/ on it; Admin takes the token above)

Try, in another terminal:
  # search by upload
  curl -s --data-binary @$data/creature-k4-s1-p3.off "$base/search?k=5" | jq '.results[] | {name, score}'
  # search by stored id
  curl -s "$base/models/1/similar?k=5" | jq '.results[] | {name, score}'
  # admin ingest
  curl -s -H "Authorization: Bearer $token" --data-binary @$data/torus-1.off "$base/admin/models?name=my-torus&label=torus"
  # the whole walkthrough
  docs/demo.sh http://127.0.0.1:$port $token_file $data/creature-k6-s0-p2.off

Serving http://127.0.0.1:$port/ (Ctrl-C to stop)
EOT
exec "$bin" serve --db "$db" --host 127.0.0.1 --port "$port" --admin-token-file "$token_file"
