#include "fabric/server/server_options.h"

#include <charconv>
#include <cstdlib>

namespace fabric::server {
namespace {

Result<long> Int(const std::string& flag, const std::string& text, long lo, long hi) {
  long v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi) {
    return Error{flag + " takes an integer from " + std::to_string(lo) + " to " + std::to_string(hi)};
  }
  return v;
}

}  // namespace

std::string ServerUsage() {
  return R"(fabric-server: the fabrichand catalogue of KES-F fabrics, its REST API and headless sessions.

usage:
  fabric-server [options]                      serve (no options: 127.0.0.1:8080, default database)
  fabric-server token create --role ROLE [--label TEXT] [--db DB]
                                               create an API token; it is printed once, only its
                                               SHA-256 is stored (roles: viewer, designer,
                                               reviewer, admin)

options:
  --db DB               the catalogue (created, migrated and seeded on first run): a SQLite
                        file, default $XDG_DATA_HOME/fabrichand/catalog.db, or a PostgreSQL
                        database that several servers may share, as a postgresql:// URI or
                        libpq key=value pairs ("host=/run/postgresql dbname=fabrichand")
  --listen HOST:PORT    address to serve on (default 127.0.0.1:8080; port 0 = any free port)
  --web-root DIR        static files served at / (default: the source tree's web/)
  --private             every read needs a token (default: the portfolio is public)
  --threads N           I/O threads (default 2)
  --workers N           headless-session workers (default 1)
  --queue-limit N       headless sessions allowed to wait (default 8)
  --job-timeout S       seconds a headless session may run (default 60)
  --body-limit BYTES    largest request body (default 1048576)
  --read-timeout MS     time a client has to send a whole request (default 10000)
  --help                this text
)";
}

std::string DefaultDatabasePath() {
  std::string base;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) {
    base = xdg;
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    base = std::string(home) + "/.local/share";
  } else {
    base = ".";
  }
  return base + "/fabrichand/catalog.db";
}

Result<ServerOptions> ParseServerOptions(const std::vector<std::string>& args) {
  ServerOptions o;
  size_t i = 0;
  if (args.size() >= 2 && args[0] == "token") {
    if (args[1] != "create") return Error{"unknown command 'token " + args[1] + "' (expected token create)"};
    o.token_create = true;
    i = 2;
  }
  auto value = [&](const std::string& flag) -> Result<std::string> {
    if (i + 1 >= args.size()) return Error{flag + " needs a value"};
    return args[++i];
  };
  for (; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      o.help = true;
      continue;
    }
    auto v = (a == "--private") ? Result<std::string>(std::string()) : value(a);
    if (!v) return Error{v.error()};
    if (a == "--db") {
      o.db_path = *v;
    } else if (a == "--role" && o.token_create) {
      o.token_role = *v;
    } else if (a == "--label" && o.token_create) {
      o.token_label = *v;
    } else if (o.token_create) {
      return Error{"token create takes --role, --label and --db, not " + a};
    } else if (a == "--listen") {
      const auto colon = v->rfind(':');
      if (colon == std::string::npos) return Error{"--listen takes HOST:PORT"};
      o.host = v->substr(0, colon);
      auto port = Int("--listen", v->substr(colon + 1), 0, 65535);
      if (!port) return Error{port.error()};
      o.port = static_cast<int>(*port);
    } else if (a == "--web-root") {
      o.web_root = *v;
    } else if (a == "--private") {
      o.public_portfolio = false;
    } else if (a == "--threads" || a == "--workers" || a == "--queue-limit" || a == "--job-timeout" ||
               a == "--body-limit" || a == "--read-timeout") {
      auto n = Int(a, *v, a == "--queue-limit" ? 0 : 1, a == "--body-limit" ? (64L << 20) : 1000000);
      if (!n) return Error{n.error()};
      if (a == "--threads") o.io_threads = static_cast<int>(*n);
      if (a == "--workers") o.workers = static_cast<int>(*n);
      if (a == "--queue-limit") o.queue_limit = static_cast<int>(*n);
      if (a == "--job-timeout") o.job_timeout_s = static_cast<int>(*n);
      if (a == "--body-limit") o.body_limit = static_cast<std::size_t>(*n);
      if (a == "--read-timeout") o.read_timeout_ms = static_cast<int>(*n);
    } else {
      return Error{"unknown option " + a + " (see --help)"};
    }
  }
  if (o.token_create && !o.help && o.token_role.empty()) return Error{"token create needs --role ROLE"};
  return o;
}

}  // namespace fabric::server
