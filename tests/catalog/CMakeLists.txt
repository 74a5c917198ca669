find_package(SQLite3 REQUIRED)
fabric_add_test(catalog_kes_to_material_test SOURCES kes_to_material_test.cc LIBS fabric::catalog)
fabric_add_test(catalog_fabric_validation_test SOURCES fabric_validation_test.cc LIBS fabric::catalog)
fabric_add_test(catalog_fabric_json_test SOURCES fabric_json_test.cc LIBS fabric::catalog)
fabric_add_test(catalog_seed_test SOURCES seed_test.cc LIBS fabric::catalog)
fabric_add_test(catalog_sqlite_store_test SOURCES sqlite_store_test.cc store_contract_test.cc
                LIBS fabric::catalog SQLite::SQLite3 PREFIX "sqlite.")
# the same contract on the test PostgreSQL server (tests/CMakeLists.txt); each test makes a
# schema of its own on it, so they may run at once
fabric_add_test(catalog_postgres_store_test SOURCES postgres_store_test.cc store_contract_test.cc
                LIBS fabric::catalog fabric_postgres_test_support PREFIX "postgres."
                PROPERTIES ${FABRIC_POSTGRES_TEST_PROPERTIES})
