# fabric::catalog — fabric records (KES-F values, metadata, versions), the KES -> SI material
# mapping, and storage (SQLite by default, PostgreSQL for a catalogue several servers share). Uses
# sim's material types and nothing of the server.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET GLOBAL libpq)
fabric_embed_text(${CMAKE_CURRENT_BINARY_DIR}/seed_json.cc fabric::catalog catalog_seed_json
                  ${CMAKE_CURRENT_SOURCE_DIR}/data/kes-fabrics.json)
add_library(fabric_catalog
  src/berkeley_material.cc
  src/fabric_json.cc
  src/fabric_validation.cc
  src/ids.cc
  src/kes.cc
  src/kes_to_material.cc
  src/pg_db.cc
  src/pg_migrations.cc
  src/pg_store.cc
  src/pg_store_sessions.cc
  src/seed.cc
  src/sqlite_db.cc
  src/sqlite_migrations.cc
  src/sqlite_store.cc
  src/sqlite_store_sessions.cc
  src/store_sql.cc
  ${CMAKE_CURRENT_BINARY_DIR}/seed_json.cc)
add_library(fabric::catalog ALIAS fabric_catalog)
target_include_directories(fabric_catalog PUBLIC include PRIVATE src)
target_link_libraries(fabric_catalog PUBLIC fabric::sim fabric::common nlohmann_json::nlohmann_json
                      PRIVATE SQLite::SQLite3 PkgConfig::LIBPQ fabric_warnings)
