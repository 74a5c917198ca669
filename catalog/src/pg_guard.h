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

}  // namespace fabric::catalog::pg
