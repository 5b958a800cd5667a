#!/usr/bin/env bash
# Prints the ```sh block between <!-- NAME:begin --> and <!-- NAME:end --> of a Markdown
# file: what the README tests run verbatim. Usage: readme_block.sh README.md NAME
set -euo pipefail
awk -v b="<!-- $2:begin -->" -v e="<!-- $2:end -->" '$0==b{on=1; next} $0==e{on=0} on' "$1" \
  | awk '/^```sh$/{on=1; next} /^```$/{on=0} on'
