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
  // valijson lists the specific failure first, then one "Failed to validate ..." line per
  // enclosing schema; keep the specific ones, with the location as a JSON pointer
  std::ostringstream out;
  valijson::ValidationResults::Error error;
  int shown = 0;
  while (results.popError(error)) {
    if (error.description.rfind("Failed to validate", 0) == 0) continue;
    std::string pointer;
    for (const auto& part : error.context) {
      if (part == "<root>") continue;
      const bool bracketed = part.size() >= 2 && part.front() == '[' && part.back() == ']';
      std::string name = bracketed ? part.substr(1, part.size() - 2) : part;
      if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = name.substr(1, name.size() - 2);
      pointer += "/" + name;
    }
    if (pointer.empty()) pointer = "/";
    if (shown++ < 4) out << (shown > 1 ? "; " : "") << pointer << ": " << error.description;
  }
  if (shown == 0) out << "the document does not match the schema";
  return Error{"schema violation: " + out.str()};
}

}  // namespace fabric::schemas
