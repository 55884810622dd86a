#!/usr/bin/env bash
# Regenerate the figures of docs/reproduction.md (docs/img/*.png) with `vtolkit reproduce --plot`.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p docs/img
for name in fig3.4 fig3.5 fig3.6 fig3.8 fig4.2 table-3.1 fig2.12; do
  build/release/vtolkit reproduce "$name" --plot --output-dir "$tmp/$name" > "$tmp/$name.txt"
  for png in "$tmp/$name"/*.png; do cp "$png" docs/img/; done
done
ls -l docs/img
