#pragma once
// Strict reading of JSON request bodies: every key must be known, every value of its type.
// Errors are hem::InvalidInput naming the key, so the API answers 400 with a useful message.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hem/support/error.hpp"

namespace hem::server {

class JsonObjectReader {
 public:
  // `where` names the object in messages ("request body", "params").
  JsonObjectReader(const nlohmann::json& object, std::string where);

  bool has(const std::string& key) const;
  std::string string(const std::string& key);
  std::optional<std::string> optional_string(const std::string& key);
  double number(const std::string& key);
  std::optional<double> optional_number(const std::string& key);
  std::optional<long long> optional_integer(const std::string& key);
  std::optional<bool> optional_boolean(const std::string& key);
  // Lists are counted before they are copied: more than `max_items` is TooCostly (HTTP 422).
  // The default is the largest grid a request may ask for (POST /api/simulate).
  static constexpr std::size_t kMaxListItems = 200'000;
  // Each id is a sample a request loads whole.
  static constexpr std::size_t kMaxIdListItems = 1'000;
  std::vector<double> number_list(const std::string& key, std::size_t max_items = kMaxListItems);
  std::optional<std::vector<double>> optional_number_list(const std::string& key,
                                                          std::size_t max_items = kMaxListItems);
  // A list of record ids (whole numbers >= 1): "<where>: <key> must hold sample ids" otherwise.
  // Each id at most once and at most `max_items` of them (400 past it): work is done per item,
  // and a repeated item would only repeat it ("<where>: <key> names 5 twice").
  std::optional<std::vector<long long>> optional_id_list(const std::string& key,
                                                         std::size_t max_items = kMaxIdListItems);
  // A list of strings (effect ids...), each at most once, at most `max_items`.
  std::optional<std::vector<std::string>> optional_string_list(
      const std::string& key, std::size_t max_items = kMaxIdListItems);
  // The raw value (marked as known), or nullptr if absent.
  const nlohmann::json* raw(const std::string& key);
  // Throws InvalidInput naming the first key that no getter asked for.
  void finish() const;

 private:
  void require_at_most(const std::string& key, std::size_t count, std::size_t max_items) const;
  // Throws InvalidInput naming the first item of `items` that appears twice.
  template <typename Item, typename Name>
  void refuse_repeats(const std::string& key, const std::vector<Item>& items, Name name) const {
    std::set<Item> seen;
    for (const auto& item : items) {
      if (!seen.insert(item).second) {
        throw InvalidInput(where_ + ": " + key + " names " + name(item) + " twice; give each once");
      }
    }
  }

  const nlohmann::json& object_;
  std::string where_;
  std::set<std::string> known_;
};

}  // namespace hem::server
