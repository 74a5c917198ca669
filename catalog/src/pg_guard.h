// Turns the PostgreSQL backend's exceptions into Outcomes at the Store boundary.
#pragma once

#include <exception>

#include "fabric/catalog/store.h"
#include "pg_db.h"

namespace fabric::catalog::pg {

template <typename T, typename F>
Outcome<T> Guard(F&& body) {
  try {
    return body();
  } catch (const PgError& e) {
    // a constraint (unique id, foreign key, immutability trigger) is the caller's conflict
    return Outcome<T>::Fail(e.IsConstraint() ? StoreCode::kConflict : StoreCode::kUnavailable, e.what());
  } catch (const std::exception& e) {
    return Outcome<T>::Fail(StoreCode::kUnavailable, e.what());
  }
}

// Guard for a call that only reads: one that met a connection the server had closed runs once
// more, on a connection the pool reopens. (A change is not run again: its COMMIT may have
// reached the server before the connection went.)
template <typename T, typename F>
Outcome<T> GuardRead(F&& body) {
  return Guard<T>([&] {
    try {
      return body();
    } catch (const PgError& e) {
      if (!e.IsConnectionLost()) throw;
    }
    return body();
  });
}

}  // namespace fabric::catalog::pg
