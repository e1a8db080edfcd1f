#include "hem_server/json_body.hpp"

#include <cmath>

#include "hem/io/text.hpp"
#include "hem/support/error.hpp"
#include "hem/support/step_budget.hpp"
#include "hem_server/json_text.hpp"

namespace hem::server {

JsonObjectReader::JsonObjectReader(const nlohmann::json& object, std::string where)
    : object_(object), where_(std::move(where)) {
  if (!object_.is_object()) throw InvalidInput(where_ + " must be a JSON object");
}

bool JsonObjectReader::has(const std::string& key) const {
  return object_.contains(key);
}

const nlohmann::json* JsonObjectReader::raw(const std::string& key) {
  known_.insert(key);
  const auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

std::optional<std::string> JsonObjectReader::optional_string(const std::string& key) {
  const auto* value = raw(key);
  if (value == nullptr) return std::nullopt;
  if (!value->is_string()) {
    throw InvalidInput(where_ + ": " + key + " must be a string, got " + json_excerpt(*value));
  }
  return value->get<std::string>();
}

std::string JsonObjectReader::string(const std::string& key) {
  if (auto v = optional_string(key)) return *v;
  throw InvalidInput(where_ + ": missing " + key);
}

std::optional<double> JsonObjectReader::optional_number(const std::string& key) {
  const auto* value = raw(key);
  if (value == nullptr) return std::nullopt;
  if (!value->is_number()) {
    throw InvalidInput(where_ + ": " + key + " must be a number, got " + json_excerpt(*value));
  }
  const double number = value->get<double>();
  if (!std::isfinite(number)) throw InvalidInput(where_ + ": " + key + " must be finite");
  return number;
}

double JsonObjectReader::number(const std::string& key) {
  if (auto v = optional_number(key)) return *v;
  throw InvalidInput(where_ + ": missing " + key);
}

std::optional<long long> JsonObjectReader::optional_integer(const std::string& key) {
  const auto* value = raw(key);
  if (value == nullptr) return std::nullopt;
  if (!value->is_number_integer()) {
    throw InvalidInput(where_ + ": " + key + " must be a whole number, got " +
                       json_excerpt(*value));
  }
  return value->get<long long>();
}

std::optional<bool> JsonObjectReader::optional_boolean(const std::string& key) {
  const auto* value = raw(key);
  if (value == nullptr) return std::nullopt;
  if (!value->is_boolean()) {
    throw InvalidInput(where_ + ": " + key + " must be true or false, got " + json_excerpt(*value));
  }
  return value->get<bool>();
}

std::optional<std::vector<double>> JsonObjectReader::optional_number_list(const std::string& key,
                                                                          std::size_t max_items) {
  const auto* value = raw(key);
  if (value == nullptr) return std::nullopt;
  if (!value->is_array()) {
    throw InvalidInput(where_ + ": " + key + " must be a list of numbers, got " +
                       json_excerpt(*value));
  }
  if (value->size() > max_items) {
    throw TooCostly(where_ + ": " + key + " has " + std::to_string(value->size()) +
                    " items, at most " + std::to_string(max_items) + " are taken");
  }
  std::vector<double> numbers;
  for (const auto& item : *value) {
    if (!item.is_number() || !std::isfinite(item.get<double>())) {
      throw InvalidInput(where_ + ": " + key + " must be a list of finite numbers, got " +
                         json_excerpt(item));
    }
    numbers.push_back(item.get<double>());
  }
  return numbers;
}

std::optional<std::vector<long long>> JsonObjectReader::optional_id_list(const std::string& key,
                                                                         std::size_t max_items) {
  const auto numbers = optional_number_list(key);
  if (!numbers) return std::nullopt;
  require_at_most(key, numbers->size(), max_items);
  std::vector<long long> ids;
  for (const double v : *numbers) {
    if (!(v >= 1 && v == std::floor(v) && v < 9e15)) {
      throw InvalidInput(where_ + ": " + key + " must hold sample ids");
    }
    ids.push_back(static_cast<long long>(v));
  }
  refuse_repeats(key, ids, [](long long id) { return std::to_string(id); });
  return ids;
}

std::optional<std::vector<std::string>> JsonObjectReader::optional_string_list(
    const std::string& key, std::size_t max_items) {
  const auto* value = raw(key);
  if (value == nullptr) return std::nullopt;
  if (!value->is_array()) {
    throw InvalidInput(where_ + ": " + key + " must be a list of strings, got " +
                       json_excerpt(*value));
  }
  require_at_most(key, value->size(), max_items);
  std::vector<std::string> strings;
  for (const auto& item : *value) {
    if (!item.is_string()) {
      throw InvalidInput(where_ + ": " + key + " must be a list of strings, got " +
                         json_excerpt(item));
    }
    strings.push_back(item.get<std::string>());
  }
  refuse_repeats(key, strings, [](const std::string& s) { return hem::quoted(s); });
  return strings;
}

void JsonObjectReader::require_at_most(const std::string& key, std::size_t count,
                                       std::size_t max_items) const {
  if (count > max_items) {
    throw InvalidInput(where_ + ": " + key + " holds " + std::to_string(count) +
                       " items, at most " + std::to_string(max_items));
  }
}

std::vector<double> JsonObjectReader::number_list(const std::string& key, std::size_t max_items) {
  if (auto v = optional_number_list(key, max_items)) return *v;
  throw InvalidInput(where_ + ": missing " + key);
}

void JsonObjectReader::finish() const {
  for (const auto& [key, value] : object_.items()) {
    if (!known_.contains(key))
      throw InvalidInput(where_ + ": unknown key '" + excerpt(key, 60) + "'");
  }
}

}  // namespace hem::server
