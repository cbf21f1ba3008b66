#!/bin/sh
# Sweep seeds of `gatebot evolve` on one world and print one line per seed and a total.
# usage: scripts/sweep.sh WORLD FIRST LAST [CONFIG.toml] [OUTROOT]
# env: GATEBOT (binary, default target/release/gatebot)
# Runs one seed at a time with --threads 1.
set -eu
world=$1; first=$2; last=$3; cfg=${4:-}; root=${5:-runs/sweep}
bin=${GATEBOT:-target/release/gatebot}
tag=$(basename "$world" .toml)
mkdir -p "$root"
ok=0; n=0; gens=""
for s in $(seq "$first" "$last"); do
  out="$root/$tag-seed$s"
  if [ -n "$cfg" ]; then set -- --config "$cfg"; else set --; fi
  "$bin" evolve --world "$world" --seed "$s" --threads 1 --out "$out" --json --force "$@" > "$out.json"
  line=$(python3 -c 'import json,sys; s=json.load(open(sys.argv[1]))["summary"]; print(s["solved"], s["best_generation"], s["reaches"], s["outcome"])' "$out.json")
  set -- $line
  n=$((n+1))
  if [ "$1" = True ]; then ok=$((ok+1)); gens="$gens $2"; echo "seed $s: solved at gen $2";
  else echo "seed $s: failed, $3 reaches ($4), best at gen $2"; fi
done
echo "$tag seeds $first-$last: $ok/$n solved; gens:$gens"
