// JSON Schema (draft-07) validation with valijson, Debian's maintained validator.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "fabric/common/result.h"

namespace fabric::schemas {

class Validator {
 public:
  // Parses a schema document. Fails with a message when the text is not a valid schema.
  static Result<std::shared_ptr<const Validator>> FromText(std::string_view schema_text);

  // Ok, or one message listing each violation as "<json pointer>: <reason>" (at most a few).
  Status Validate(const nlohmann::json& document) const;

  ~Validator();

 private:
  Validator();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fabric::schemas
