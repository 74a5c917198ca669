// fabric-server's command line.
#pragma once

#include <string>
#include <vector>

#include "fabric/common/result.h"

namespace fabric::server {

struct ServerOptions {
  std::string db_path;                 // empty: the default embedded database
  std::string host = "127.0.0.1";      // loopback unless told otherwise
  int port = 8080;                     // 0: any free port (printed at start)
  std::string web_root;                // static files; empty: the source tree's web/
  bool public_portfolio = true;
  int io_threads = 2;
  int workers = 1;                     // headless-session workers
  int queue_limit = 8;                 // waiting headless sessions
  int job_timeout_s = 60;
  std::size_t body_limit = 1 << 20;
  int read_timeout_ms = 10000;

  // `token create`
  bool token_create = false;
  std::string token_role;
  std::string token_label = "cli";

  bool help = false;
};

Result<ServerOptions> ParseServerOptions(const std::vector<std::string>& args);
std::string ServerUsage();
std::string DefaultDatabasePath();  // $XDG_DATA_HOME or ~/.local/share, /fabrichand/catalog.db

}  // namespace fabric::server
