# Sourced by the shell tests that start a server on a fixed port.
# free_port prints a loopback TCP port no socket holds in any state (listening, connected,
# TIME_WAIT), taken below the kernel's ephemeral range so that other tests' outgoing
# connections, which draw their local ports from that range, cannot take it between this
# probe and the bind. A connect probe alone only sees listeners: CI once lost a port in the
# ephemeral range to a connection and the server could not listen.
free_port() {
  local low=32768
  if [ -r /proc/sys/net/ipv4/ip_local_port_range ]; then
    read -r low _ < /proc/sys/net/ipv4/ip_local_port_range
  fi
  local floor=10000
  [ "$low" -gt $((floor + 1000)) ] || floor=1024
  # Local ports of every TCP socket, as the kernel's upper-case hex.
  local used
  used=$(awk 'FNR > 1 { n = split($2, a, ":"); print a[n] }' /proc/net/tcp /proc/net/tcp6 \
           2>/dev/null | sort -u)
  for _ in $(seq 100); do
    local p=$(( floor + RANDOM % (low - floor) ))
    if ! grep -qx "$(printf '%04X' "$p")" <<< "$used" && ! (exec 3<>/dev/tcp/127.0.0.1/$p) 2>/dev/null; then
      echo "$p"; return 0
    fi
  done
  echo "free_port: no free port below $low" >&2
  return 1
}
