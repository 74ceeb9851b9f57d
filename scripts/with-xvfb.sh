#!/usr/bin/env bash
# Runs a command with a private Xvfb display. Unlike `xvfb-run -a`, it waits
# until the server answers a client (xdpyinfo), so the command never starts
# before the display works. A display whose server starts but does not answer
# is described on stderr and left for the next number. If the command still
# cannot connect ("bad X server connection"), it is run once more on a fresh
# server (twice at most); any other failure is the command's own. The server
# runs with -noreset: without it, Xvfb resets when its last client (the
# readiness check) leaves, and a client may arrive during the reset.
set -u
if [ $# -eq 0 ]; then
  echo "usage: with-xvfb.sh COMMAND [ARGS...]" >&2
  exit 2
fi
ready=$(mktemp)
log=$(mktemp)
output=$(mktemp)
server=""
display=""
cleanup() {
  [ -n "$server" ] && kill "$server" 2>/dev/null && wait "$server" 2>/dev/null
  server=""
}
trap 'cleanup; rm -f "$ready" "$log" "$output"' EXIT

# What a failed connection needs explained: is the server alive, what it
# said, and which X sockets this machine has.
describe_display() {
  if kill -0 "$server" 2>/dev/null; then
    echo "with-xvfb.sh: Xvfb (pid $server) on :$display is running" >&2
  else
    echo "with-xvfb.sh: Xvfb (pid $server) on :$display has exited" >&2
  fi
  echo "with-xvfb.sh: Xvfb said:" >&2
  cat "$log" >&2
  echo "with-xvfb.sh: X sockets: $(ls -A /tmp/.X11-unix 2>&1 | tr '\n' ' ')" \
    "| locks: $(ls /tmp/.X*-lock 2>/dev/null | tr '\n' ' ')" \
    "| listening: $(grep -o '@\?/tmp/.X11-unix/X[0-9]*' /proc/net/unix 2>/dev/null | sort -u | tr '\n' ' ')" >&2
  if command -v xdpyinfo > /dev/null; then
    if xdpyinfo -display ":$display" > /dev/null 2>&1; then
      echo "with-xvfb.sh: xdpyinfo still connects to :$display" >&2
    else
      echo "with-xvfb.sh: xdpyinfo cannot connect to :$display either" >&2
    fi
  fi
}

# A display number no other server holds: no lock file, no socket file and
# no abstract socket (which a server in another mount namespace may own).
free_display_from() {
  local n=$1
  while [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] ||
        grep -q "@/tmp/.X11-unix/X$n\$" /proc/net/unix 2>/dev/null; do
    n=$((n + 1))
  done
  echo "$n"
}

# Starts a server that answers on the first free display from $1; sets
# $server and $display.
start_server() {
  local candidate=$1
  for _ in $(seq 1 10); do
    candidate=$(free_display_from "$candidate")
    : > "$ready"
    Xvfb ":$candidate" -displayfd 3 -screen 0 1600x1200x24 -nolisten tcp -noreset 3>"$ready" 2>"$log" &
    server=$!
    display=$candidate
    for _ in $(seq 1 200); do
      [ -s "$ready" ] && break
      kill -0 "$server" 2>/dev/null || break
      sleep 0.05
    done
    if [ -s "$ready" ]; then
      command -v xdpyinfo > /dev/null || return 0  # x11-utils absent: trust -displayfd
      for _ in $(seq 1 50); do
        xdpyinfo -display ":$display" > /dev/null 2>&1 && return 0
        kill -0 "$server" 2>/dev/null || break
        sleep 0.1
      done
      echo "with-xvfb.sh: Xvfb reported :$display but no client could connect" >&2
      describe_display
    fi
    cleanup
    candidate=$((candidate + 1))
  done
  echo "with-xvfb.sh: no Xvfb display answered; the last one said:" >&2
  cat "$log" >&2
  return 2
}

# Runs the command ($2...) on a server from display $1 on.
run_once() {
  start_server "$1" || return 2
  shift
  DISPLAY=":$display" "$@" 2>&1 | tee "$output"
  local status=${PIPESTATUS[0]}
  if [ "$status" -ne 0 ]; then
    echo "with-xvfb.sh: the command failed ($status) on display :$display" >&2
    describe_display
  fi
  cleanup
  return "$status"
}

run_once 0 "$@"
status=$?
for _ in 1 2; do
  if [ $status -eq 0 ] || ! grep -q "bad X server connection" "$output"; then
    break
  fi
  echo "with-xvfb.sh: no connection to the X server; once more on a new one" >&2
  run_once $((display + 1)) "$@"
  status=$?
done
exit $status
