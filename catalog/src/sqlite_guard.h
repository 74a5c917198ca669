// Turns the backend's exceptions into Outcomes at the Store boundary.
#pragma once

#include <exception>

#include "fabric/catalog/store.h"
#include "sqlite_db.h"

namespace fabric::catalog::sqlite {

template <typename T, typename F>
Outcome<T> Guard(F&& body) {
  try {
    return body();
  } catch (const SqliteError& e) {
    // a constraint (unique id, foreign key, immutability trigger) is the caller's conflict
    const bool constraint = (e.code() & 0xff) == SQLITE_CONSTRAINT;
    return Outcome<T>::Fail(constraint ? StoreCode::kConflict : StoreCode::kUnavailable, e.what());
  } catch (const std::exception& e) {
    return Outcome<T>::Fail(StoreCode::kUnavailable, e.what());
  }
}

}  // namespace fabric::catalog::sqlite
