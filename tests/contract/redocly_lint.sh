#!/usr/bin/env bash
# Redocly CLI's recommended lint of api_spec/openapi.yaml (rules: api_spec/redocly.yaml):
# fails on any error or warning. Usage: redocly_lint.sh SOURCE_DIR
set -euo pipefail
src=$1
bin="$src/tests/contract/node_modules/.bin/redocly"
[ -x "$bin" ] || { echo "skip: $bin missing (run scripts/install-deps)"; exit 77; }
# No network beyond loopback: no usage data, no update check.
export REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_NOTIFICATIONS=true
out=$("$bin" lint --config "$src/api_spec/redocly.yaml" --format=stylish "$src/api_spec/openapi.yaml" 2>&1) || {
  echo "$out"; echo "redocly lint failed"; exit 1; }
echo "$out" | grep -v '[║╔╚]'
if echo "$out" | grep -Eq '^\s*[0-9]+:[0-9]+\s+(error|warning)'; then
  echo "redocly lint reported problems"; exit 1
fi
echo "contract: redocly recommended lint clean"
