#!/usr/bin/env bash
# Builds the Debian package from BUILD_DIR (cpack -G DEB), checks what it holds, verifies
# its systemd unit where systemd-analyze exists, unpacks it (dpkg-deb -x) and runs the
# packaged binary from a config file on 127.0.0.1 and a free port: /healthz answers, a flag
# given on the command line wins over the file, an unknown key is refused naming the key
# and the file, secrets come from systemd credential files, and SIGTERM stops it with exit 0. Waits observe events, with deadlines.
# Usage: package_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=${1:?source dir}
build=${2:?build dir}
. "$src/tests/e2e/pg_e2e.sh"
e2e_init package

cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work/out" > "$work/cpack.log" 2>&1 || fail "cpack: $(tail -20 "$work/cpack.log")"
deb=$(ls "$work"/out/rewardaudit_*.deb)
echo "built $(basename "$deb") ($(stat -c %s "$deb") bytes)"

dpkg-deb -c "$deb" > "$work/contents.txt"
for path in ./usr/bin/rewardaudit ./lib/systemd/system/rewardaudit.service ./etc/rewardaudit/serve.yaml \
            ./usr/share/doc/rewardaudit/copyright ./usr/share/doc/rewardaudit/operations.md \
            ./usr/share/doc/rewardaudit/examples/slurm/rewardaudit-workers.sbatch; do
  grep -q " $path\$" "$work/contents.txt" || fail "the package has no $path: $(cat "$work/contents.txt")"
done
grep -qE '^-rwxr-xr-x .* \./usr/bin/rewardaudit$' "$work/contents.txt" || fail "the binary is not mode 0755"
if grep -vE ' \./(usr/(bin|share/doc/rewardaudit)|lib/systemd/system|etc/rewardaudit)(/|$)| \./(usr/|usr/share/|usr/share/doc/|lib/|lib/systemd/|etc/)?$' \
     "$work/contents.txt" > "$work/stray.txt"; then
  fail "files outside the package's places: $(cat "$work/stray.txt")"
fi
dpkg-deb -f "$deb" Package Version Architecture Depends > "$work/control.txt"
cat "$work/control.txt"
grep -q '^Depends:.*adduser' "$work/control.txt" || fail "Depends lacks adduser"
grep -q '^Depends:.*libsqlite3' "$work/control.txt" || fail "Depends lacks the shared libraries (dpkg-shlibdeps)"
mkdir "$work/control"
dpkg-deb -e "$deb" "$work/control"
grep -qx /etc/rewardaudit/serve.yaml "$work/control/conffiles" || fail "serve.yaml is not a conffile"
grep -q 'adduser --system' "$work/control/postinst" || fail "postinst does not create the system user"

dpkg-deb -x "$deb" "$work/root"
unit=$work/root/lib/systemd/system/rewardaudit.service
for line in 'User=rewardaudit' 'ProtectSystem=strict' 'StateDirectory=rewardaudit' 'ReadWritePaths=/var/lib/rewardaudit' \
            'ExecStart=/usr/bin/rewardaudit serve --config /etc/rewardaudit/serve.yaml'; do
  grep -qx "$line" "$unit" || fail "the unit lacks $line"
done
grep -qx 'db: /var/lib/rewardaudit/rewardaudit.db' "$work/root/etc/rewardaudit/serve.yaml" ||
  fail "the default config does not put the store under /var/lib/rewardaudit"
if command -v systemd-analyze >/dev/null 2>&1; then
  # verify checks that ExecStart's program exists: the copy checked differs from the
  # packaged unit only in naming the unpacked binary (the diff below proves it).
  mkdir "$work/unit"
  sed "s|^ExecStart=/usr/bin/rewardaudit |ExecStart=$work/root/usr/bin/rewardaudit |" "$unit" > "$work/unit/rewardaudit.service"
  [ "$(diff "$unit" "$work/unit/rewardaudit.service" | grep -c '^[<>]')" = 2 ] || fail "the unit's copy differs in more than ExecStart"
  if ! systemd-analyze verify "$work/unit/rewardaudit.service" > "$work/verify.log" 2>&1; then
    fail "systemd-analyze verify: $(cat "$work/verify.log")"
  fi
  if [ -s "$work/verify.log" ]; then fail "systemd-analyze verify warned: $(cat "$work/verify.log")"; fi
  echo "systemd-analyze verify: clean"
else
  echo "skipped systemd-analyze verify: systemd-analyze is not installed (Debian: apt-get install systemd)"
fi

# The packaged binary from the unpacked tree, against a config file.
ra=$work/root/usr/bin/rewardaudit
port=$(free_port)
cat > "$work/serve.yaml" <<YAML
db: $work/store.db
host: 127.0.0.1
port: 1
workers: 1
log-level: info
webhook-allow: [hooks.test, other.test]
YAML
rc=0
env -u RA_WEBHOOK_SECRET -u CREDENTIALS_DIRECTORY "$ra" serve --config "$work/serve.yaml" --port "$port" > "$work/nosecret.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q 'webhook-allow needs a signing secret' "$work/nosecret.log" ||
  fail "a webhook-allow list from the file was not applied (exit $rc): $(cat "$work/nosecret.log")"
# Secrets as systemd hands them over with LoadCredential= (docs/operations.md, "Secrets").
mkdir -m 0700 "$work/creds"
printf 'pkg-token\n' > "$work/creds/token"
printf 's3cret' > "$work/creds/webhook-secret"
env -u RA_TOKEN -u RA_WEBHOOK_SECRET CREDENTIALS_DIRECTORY="$work/creds" \
  "$ra" serve --config "$work/serve.yaml" --port "$port" > "$work/serve.log" 2>&1 &
pids+=($!)
server=$!
wait_until 60 "the packaged server did not answer /healthz on port $port" curl -sf "http://127.0.0.1:$port/healthz"
health=$(curl -sS "http://127.0.0.1:$port/healthz")
[ "$(echo "$health" | json 'd["status"]')" = ok ] || fail "healthz: $health"
[ -f "$work/store.db" ] || fail "the store is not where the config file put it"
[ "$(echo "$health" | json 'd["auth"]')" = True ] || fail "the token credential was not read: $health"
code() { curl -sS -o /dev/null -w '%{http_code}' "$@"; }
rwd=$src/reward/specs/paper_r1.rwd
[ "$(code -H 'Content-Type: text/plain' --data-binary "@$rwd" "http://127.0.0.1:$port/v1/rewards?name=p")" = 401 ] ||
  fail "a write without the token was not refused"
[ "$(code -H 'Authorization: Bearer pkg-token' -H 'Content-Type: text/plain' --data-binary "@$rwd" \
      "http://127.0.0.1:$port/v1/rewards?name=p")" = 201 ] || fail "the credential's token (newline dropped) was not accepted"
echo "packaged binary serves /healthz on the command line's port $port: $health"
kill -TERM "$server"
wait "$server" || fail "the server exited non-zero after SIGTERM: $(tail "$work/serve.log")"

printf 'db: %s\nprot: 9\n' "$work/store.db" > "$work/typo.yaml"
rc=0
"$ra" serve --config "$work/typo.yaml" > "$work/typo.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q "$work/typo.yaml: unknown key 'prot'" "$work/typo.log" ||
  fail "an unknown key was not refused by name (exit $rc): $(cat "$work/typo.log")"
printf 'port: 70000\n' > "$work/range.yaml"
rc=0
"$ra" serve --config "$work/range.yaml" > "$work/range.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q "$work/range.yaml: key 'port'" "$work/range.log" ||
  fail "an out-of-range value was not refused by key (exit $rc): $(cat "$work/range.log")"
echo "PASS"
