#!/usr/bin/env bash
# A throwaway PostgreSQL server for the PostgreSQL store's tests (a ctest fixture):
#   postgres_test_server.sh start CONNINFO_FILE   initdb + start in a fresh directory, listening
#                                                 on a Unix socket only; writes the libpq
#                                                 conninfo to CONNINFO_FILE
#   postgres_test_server.sh stop CONNINFO_FILE    stops it and removes its directory
# Runs the server as the invoking user, or as the `postgres` user when invoked as root (which
# initdb refuses). Needs Debian's postgresql package (scripts/apt-packages.txt).
set -euo pipefail

usage() {
  sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
}
[ $# -eq 2 ] || { usage >&2; exit 2; }
action=$1
conninfo_file=$2

bindir=$(pg_config --bindir 2>/dev/null || true)
if [ ! -x "$bindir/initdb" ]; then
  bindir=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
fi
[ -x "$bindir/initdb" ] || { echo "postgres_test_server: no initdb (apt install postgresql)" >&2; exit 1; }

as_server() {
  if [ "$(id -u)" -eq 0 ]; then runuser -u postgres -- "$@"; else "$@"; fi
}

case "$action" in
  start)
    # a short path: a Unix socket's path is limited to about 100 bytes
    dir=$(mktemp -d /tmp/fabric-pg-XXXXXX)
    [ "$(id -u)" -eq 0 ] && chown postgres "$dir"
    as_server "$bindir/initdb" -D "$dir/data" -U postgres --auth=trust -E UTF8 --locale=C.UTF-8 > "$dir/initdb.log" 2>&1 ||
      { cat "$dir/initdb.log" >&2; exit 1; }
    as_server "$bindir/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 \
      -o "-c listen_addresses='' -k $dir -c fsync=off" start > /dev/null ||
      { cat "$dir/server.log" >&2; exit 1; }
    mkdir -p "$(dirname "$conninfo_file")"
    printf 'host=%s dbname=postgres user=postgres\n' "$dir" > "$conninfo_file"
    echo "postgres_test_server: started in $dir"
    ;;
  stop)
    [ -f "$conninfo_file" ] || exit 0
    dir=$(sed -n 's/^host=\([^ ]*\) .*/\1/p' "$conninfo_file")
    rm -f "$conninfo_file"
    case "$dir" in /tmp/fabric-pg-*) ;; *) echo "postgres_test_server: unexpected directory '$dir'" >&2; exit 1 ;; esac
    as_server "$bindir/pg_ctl" -D "$dir/data" -m fast -w stop > /dev/null || true
    rm -rf "$dir"
    echo "postgres_test_server: stopped"
    ;;
  *)
    usage >&2
    exit 2
    ;;
esac
