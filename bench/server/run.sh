#!/usr/bin/env bash
# Load benchmark (not a test): wrk on loopback against fabric-server and, in the same run,
# against nginx serving byte-identical JSON as static files. Endpoints: the fabric list and
# one fabric's solver material. Prints a markdown table; raw wrk output stays in $keep_dir.
#
#   bench/server/run.sh                       (DURATION=10s CONNECTIONS=32 THREADS=2)
#   DURATION=30s CONNECTIONS=64 bench/server/run.sh
#   BACKEND=postgres bench/server/run.sh      the catalogue on a throw-away PostgreSQL server
#                                             (tests/support/postgres_test_server.sh), not SQLite
#
# Needs build/bin/fabric-server (cmake --build build), wrk, nginx (nginx-light) and curl.
set -euo pipefail
cd "$(dirname "$0")/../.."
duration=${DURATION:-10s}
connections=${CONNECTIONS:-32}
threads=${THREADS:-2}
backend=${BACKEND:-sqlite}
case "$backend" in sqlite | postgres) ;; *) echo "run.sh: BACKEND must be sqlite or postgres"; exit 2 ;; esac
bin=build/bin/fabric-server
# the benchmark's own tools stay out of the main set-up: install them here when missing
if ! command -v wrk > /dev/null || ! command -v nginx > /dev/null || ! command -v curl > /dev/null; then
  [ "$(id -u)" -eq 0 ] && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends wrk nginx-light curl > /dev/null
fi
for tool in wrk nginx curl python3; do
  command -v "$tool" > /dev/null || { echo "run.sh: $tool is missing (apt-get install wrk nginx-light curl)"; exit 1; }
done
[ -x "$bin" ] || { echo "run.sh: build $bin first"; exit 1; }

work=$(mktemp -d)
keep_dir=${KEEP_DIR:-$work}
server_pid=""
nginx_pid=""
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2> /dev/null && wait "$server_pid" 2> /dev/null || true
  [ -n "$nginx_pid" ] && kill "$nginx_pid" 2> /dev/null && wait "$nginx_pid" 2> /dev/null || true
  [ "$backend" = postgres ] && tests/support/postgres_test_server.sh stop "$work/postgres-conninfo" > /dev/null || true
  [ "$keep_dir" = "$work" ] || rm -rf "$work"
}
trap cleanup EXIT
free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

# fabric-server on a throw-away seeded database
db="$work/catalog.db"
if [ "$backend" = postgres ]; then
  tests/support/postgres_test_server.sh start "$work/postgres-conninfo" > /dev/null
  db=$(cat "$work/postgres-conninfo")
fi
"$bin" --db "$db" --listen 127.0.0.1:0 --threads 2 > "$work/server.out" 2> "$work/server.err" &
server_pid=$!
for _ in $(seq 100); do grep -q "listening on" "$work/server.out" 2> /dev/null && break; sleep 0.1; done
port=$(sed -n 's/.*127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/server.out")
[ -n "$port" ] || { echo "run.sh: fabric-server did not start"; cat "$work/server.err"; exit 1; }
token=$("$bin" token create --role designer --db "$db" 2> /dev/null)
id=$(curl -sf -X POST -H "Authorization: Bearer $token" -H 'Content-Type: application/json' \
  --data @bench/server/fixture-fabric.json "http://127.0.0.1:$port/api/v1/fabrics" |
  python3 -c 'import json, sys; print(json.load(sys.stdin)["id"])')

# the same bytes for nginx
mkdir -p "$work/www"
curl -sf "http://127.0.0.1:$port/api/v1/fabrics" -o "$work/www/fabrics.json"
curl -sf "http://127.0.0.1:$port/api/v1/fabrics/$id/material" -o "$work/www/material.json"
chmod 755 "$work" "$work/www" && chmod 644 "$work/www/"*.json
nginx_port=$(free_port)
cat > "$work/nginx.conf" << CONF
worker_processes 2;
daemon off;
pid $work/nginx.pid;
error_log $work/nginx-error.log;
events { worker_connections 1024; }
http {
  access_log off;
  default_type application/json;
  sendfile on;
  keepalive_requests 1000000;
  client_body_temp_path $work/nginx-body;
  proxy_temp_path $work/nginx-proxy;
  fastcgi_temp_path $work/nginx-fastcgi;
  uwsgi_temp_path $work/nginx-uwsgi;
  scgi_temp_path $work/nginx-scgi;
  server { listen 127.0.0.1:$nginx_port; root $work/www; }
}
CONF
nginx -c "$work/nginx.conf" -p "$work" &
nginx_pid=$!
for _ in $(seq 50); do curl -sf "http://127.0.0.1:$nginx_port/material.json" > /dev/null && break; sleep 0.1; done

bench() {  # name url
  local out="$keep_dir/wrk-$1.txt"
  wrk -t"$threads" -c"$connections" -d"$duration" --latency "$2" > "$out"
  local rps p99 errors
  rps=$(awk '/Requests\/sec/ {print $2}' "$out")
  p99=$(awk '$1 == "99%" {print $2}' "$out")
  errors=$(grep -E "Non-2xx|Socket errors" "$out" | tr '\n' ' ' || true)
  printf '| %s | %s | %s | %s |\n' "$1" "$rps" "$p99" "${errors:-none}"
}

echo "wrk -t$threads -c$connections -d$duration --latency, loopback, $(nproc) CPUs, $(date -u +%Y-%m-%dT%H:%MZ), catalogue on $backend"
echo "list: $(wc -c < "$work/www/fabrics.json") bytes, material: $(wc -c < "$work/www/material.json") bytes"
echo
echo "| endpoint | requests/s | p99 latency | errors |"
echo "|---|---|---|---|"
bench fabric-server-list "http://127.0.0.1:$port/api/v1/fabrics"
bench nginx-list "http://127.0.0.1:$nginx_port/fabrics.json"
bench fabric-server-material "http://127.0.0.1:$port/api/v1/fabrics/$id/material"
bench nginx-material "http://127.0.0.1:$nginx_port/material.json"
