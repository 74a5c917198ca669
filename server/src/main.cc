// fabric-server: opens (creating, migrating and seeding) the catalogue database, then serves
// the API until SIGTERM or SIGINT, finishing the requests in flight.
#include <filesystem>
#include <iostream>
#include <thread>

#include <boost/asio/signal_set.hpp>

#include "fabric/catalog/postgres_store.h"
#include "fabric/catalog/seed.h"
#include "fabric/catalog/sqlite_store.h"
#include "fabric/server/api.h"
#include "fabric/server/auth.h"
#include "fabric/server/http_server.h"
#include "fabric/server/server_options.h"

#ifndef FABRIC_DEFAULT_WEB_ROOT
#define FABRIC_DEFAULT_WEB_ROOT ""
#endif

namespace {

using namespace fabric;

Result<std::unique_ptr<catalog::Store>> OpenStore(const std::string& requested) {
  if (catalog::IsPostgresConninfo(requested)) return catalog::OpenPostgresStore(requested);
  const std::string path = requested.empty() ? server::DefaultDatabasePath() : requested;
  std::error_code ec;
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  auto store = catalog::OpenSqliteStore(path);
  if (!store) return Error{store.error()};
  return store;
}

int CreateTokenCommand(const server::ServerOptions& o) {
  auto role = server::RoleFromString(o.token_role);
  if (!role) {
    std::cerr << "fabric-server: " << role.error() << "\n";
    return 2;
  }
  auto store = OpenStore(o.db_path);
  if (!store) {
    std::cerr << "fabric-server: " << store.error() << "\n";
    return 1;
  }
  auto token = server::CreateToken(**store, *role, o.token_label);
  if (!token) {
    std::cerr << "fabric-server: " << token.error() << "\n";
    return 1;
  }
  std::cout << *token << std::endl;
  std::cerr << "a " << server::ToString(*role) << " token; it is shown only now (the database keeps its hash)\n";
  return 0;
}

int Serve(const server::ServerOptions& o) {
  auto store = OpenStore(o.db_path);
  if (!store) {
    std::cerr << "fabric-server: " << store.error() << "\n";
    return 1;
  }
  auto seeded = catalog::SeedMissing(**store);
  if (!seeded.ok()) {
    std::cerr << "fabric-server: seeding failed: " << seeded.message << "\n";
    return 1;
  }
  if (*seeded.value > 0) std::cerr << "fabric-server: seeded " << *seeded.value << " fabrics\n";
  auto interrupted = (*store)->FailInterruptedSessions("interrupted: the server stopped while it ran");
  if (interrupted.ok() && *interrupted.value > 0) {
    std::cerr << "fabric-server: " << *interrupted.value << " interrupted headless sessions marked failed\n";
  }

  server::Metrics metrics;
  server::JobPool jobs(o.workers, o.queue_limit, std::chrono::seconds(o.job_timeout_s));
  server::ApiConfig config;
  config.public_portfolio = o.public_portfolio;
  config.web_root = o.web_root.empty() ? FABRIC_DEFAULT_WEB_ROOT : o.web_root;
  config.body_limit = o.body_limit;
  server::Api api(**store, jobs, metrics, config);

  boost::asio::io_context ioc(o.io_threads);
  server::HttpLimits limits;
  limits.body_limit = o.body_limit;
  limits.read_timeout = std::chrono::milliseconds(o.read_timeout_ms);
  std::unique_ptr<server::HttpServer> http;
  try {
    const auto address = boost::asio::ip::make_address(o.host);
    http = std::make_unique<server::HttpServer>(
        ioc, boost::asio::ip::tcp::endpoint(address, static_cast<unsigned short>(o.port)),
        [&api](const server::Request& req) { return api.Handle(req); }, limits, metrics);
  } catch (const std::exception& e) {
    std::cerr << "fabric-server: cannot listen on " << o.host << ":" << o.port << ": " << e.what() << "\n";
    return 1;
  }
  http->Start();
  const auto ep = http->local_endpoint();
  // tests and scripts read this line to learn the port
  std::cout << "fabric-server listening on http://" << ep.address().to_string() << ":" << ep.port() << std::endl;

  boost::asio::signal_set signals(ioc, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) {
    if (ec) return;
    std::cerr << "fabric-server: shutting down, finishing requests in flight\n";
    http->Shutdown();
  });
  std::vector<std::thread> threads;
  for (int i = 1; i < o.io_threads; ++i) threads.emplace_back([&ioc] { ioc.run(); });
  ioc.run();
  for (auto& t : threads) t.join();
  jobs.Shutdown();  // queued headless sessions are marked cancelled, running ones stop
  std::cerr << "fabric-server: stopped\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  auto options = server::ParseServerOptions(args);
  if (!options) {
    std::cerr << "fabric-server: " << options.error() << "\n\n" << server::ServerUsage();
    return 2;
  }
  if (options->help) {
    std::cout << server::ServerUsage();
    return 0;
  }
  try {
    return options->token_create ? CreateTokenCommand(*options) : Serve(*options);
  } catch (const std::exception& e) {
    std::cerr << "fabric-server: " << e.what() << "\n";
    return 1;
  }
}
