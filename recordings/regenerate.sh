#!/usr/bin/env bash
# Rewrites every recording listed in recordings/recordings.txt with the release binary (built first):
#   recordings/regenerate.sh            # all of them
#   recordings/regenerate.sh NAME.rrd   # only these
# The bytes differ each time (recording ids, timestamps); the data they hold do not, which is what the
# integration test `recordings::` compares.
set -euo pipefail
cd "$(dirname "$0")/.."
# The test build's feature set: `--bin` alone resolves features differently and rebuilds rerun's tree.
cargo build --release --all-targets
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
while read -r name args; do
  case "$name" in ''|'#'*) continue ;; esac
  if [ "$#" -gt 0 ] && ! printf '%s\n' "$@" | grep -qxF "$name"; then continue; fi
  out="recordings/$name"
  # shellcheck disable=SC2086 # the arguments are split on spaces, as the list says
  target/release/seatdyn ${args//\{out\}/$tmp/$name} > /dev/null
  mv "$tmp/$name" "$out"
  echo "wrote $out ($(du -h "$out" | cut -f1))"
done < recordings/recordings.txt
