#include "hem_server/effects_json.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "hem/io/text.hpp"
#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"
#include "hem_server/json_text.hpp"

namespace hem::server {
namespace {

using nlohmann::json;

// Reads the fields of one effect's object, refusing any it does not know.
class FieldReader {
 public:
  FieldReader(const json& object, std::string where) : object_(object), where_(std::move(where)) {
    if (!object_.is_object()) throw InvalidInput(where_ + " must be a JSON object");
  }

  double number(const std::string& key) {
    seen_.insert(key);
    const auto it = object_.find(key);
    if (it == object_.end()) throw InvalidInput(where_ + ": missing " + key);
    if (!it->is_number())
      throw InvalidInput(where_ + ": " + key + " must be a number, got " + json_excerpt(*it));
    return it->get<double>();
  }

  double number_or(const std::string& key, double fallback) {
    return object_.contains(key) ? number(key) : (seen_.insert(key), fallback);
  }

  const json& array(const std::string& key) {
    seen_.insert(key);
    const auto it = object_.find(key);
    if (it == object_.end() || !it->is_array())
      throw InvalidInput(where_ + ": " + key + " must be a list");
    return *it;
  }

  void finish() const {
    for (const auto& [key, value] : object_.items()) {
      if (!seen_.contains(key))
        throw InvalidInput(where_ + ": unknown field '" + excerpt(key, 60) + "'");
    }
  }

 private:
  const json& object_;
  std::string where_;
  std::set<std::string> seen_;
};

}  // namespace

Effects effects_from_json(const json& object, std::string_view where_view) {
  const std::string where(where_view);
  if (!object.is_object()) throw InvalidInput(where + ": effects must be a JSON object");
  Effects effects;
  for (const auto& [id, value] : object.items()) {
    const std::string here = where + ": effect " + excerpt(id, 60);
    FieldReader r(value, here);
    const ModelTerm* term = nullptr;
    for (const auto* t : model_terms()) {
      if (t->id() == id) term = t;
    }
    if (!term) {
      std::string known;
      for (const auto k : effect_ids())
        known += (known.empty() ? "" : ", ") + std::string(k);
      throw InvalidInput(where + ": unknown effect '" + excerpt(id, 60) + "' (known: " + known +
                         ")");
    }
    // Plain keys, or a list of elements with the keys of the first element's parameters.
    std::vector<TermValue> values;
    const auto parameters = term->info().parameters;
    const bool listed = std::any_of(parameters.begin(), parameters.end(),
                                    [](const EffectParameterInfo& p) { return p.element >= 0; });
    if (listed) {
      int index = 0;
      for (const auto& element : r.array("elements")) {
        FieldReader e(element, here + " element " + std::to_string(index + 1));
        for (const auto& p : parameters) {
          if (p.element == 0) values.push_back({p.key, index, e.number(std::string(p.key))});
        }
        e.finish();
        ++index;
      }
    } else {
      // A key left out is the term's to refuse or to default (ModelTerm::assign).
      for (const auto& p : parameters) {
        const std::string key(p.key);
        if (value.contains(key)) values.push_back({p.key, -1, r.number(key)});
      }
    }
    try {
      term->assign(effects, values);  // a missing key is named before an unknown one
    } catch (const InvalidInput& e) {
      throw InvalidInput(where + ": " + e.what());
    }
    r.finish();
  }
  try {
    validate(effects);
  } catch (const InvalidInput& e) {
    throw InvalidInput(where + ": " + e.what());
  }
  return effects;
}

json effects_to_json(const Effects& e) {
  json out = json::object();
  for (const auto* term : model_terms()) {
    if (!term->present(e)) continue;
    json entry = json::object();
    for (const auto& v : term->values(e)) {
      if (v.element < 0) {
        entry[std::string(v.key)] = v.value;
        continue;
      }
      auto& elements = entry["elements"];
      if (elements.is_null()) elements = json::array();
      while (static_cast<int>(elements.size()) <= v.element)
        elements.push_back(json::object());
      elements[static_cast<std::size_t>(v.element)][std::string(v.key)] = v.value;
    }
    out[std::string(term->id())] = entry;
  }
  return out;
}

}  // namespace hem::server
