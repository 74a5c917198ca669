#include "fabric/schemas/validator.h"

#include <sstream>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

namespace fabric::schemas {

struct Validator::Impl {
  nlohmann::json document;
  valijson::Schema schema;
};

Validator::Validator() : impl_(std::make_unique<Impl>()) {}
Validator::~Validator() = default;

Result<std::shared_ptr<const Validator>> Validator::FromText(std::string_view schema_text) {
  std::shared_ptr<Validator> v(new Validator());
  try {
    v->impl_->document = nlohmann::json::parse(schema_text);
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(v->impl_->document);
    parser.populateSchema(adapter, v->impl_->schema);
  } catch (const std::exception& e) {
    return Error{std::string("invalid JSON Schema: ") + e.what()};
  }
  return std::shared_ptr<const Validator>(std::move(v));
}

Status Validator::Validate(const nlohmann::json& document) const {
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(document);
  if (validator.validate(impl_->schema, adapter, &results)) return Status::Ok();
  // valijson reports the innermost failure last; keep the most specific few
  std::ostringstream out;
  valijson::ValidationResults::Error error;
  int shown = 0;
  std::string last;
  while (results.popError(error)) {
    std::string where;
    for (const auto& part : error.context) where += part == "<root>" ? "" : part;
    if (where.empty()) where = "/";
    std::string line = where + ": " + error.description;
    if (line == last) continue;
    last = line;
    if (shown++ < 4) out << (shown > 1 ? "; " : "") << line;
  }
  return Error{"schema violation: " + out.str()};
}

}  // namespace fabric::schemas
