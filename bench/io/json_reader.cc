#include "bench/io/json_reader.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace stobench {

std::string json_snippet(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string type_name(const nlohmann::json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

std::string expected(const std::string& what, const nlohmann::json& got) {
  return "expected " + what + ", got " + type_name(got) + " " + json_snippet(got);
}

}  // namespace

std::optional<std::string> closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

double read_number(const nlohmann::json& value, const std::string& path) {
  if (!value.is_number()) throw JsonInputError(path, expected("a number", value));
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw JsonInputError(path, "expected a finite number, got " + json_snippet(value));
  return x;
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& object, std::string path)
    : object_(object), path_(std::move(path)) {
  if (!object_.is_object()) throw JsonInputError(path_, expected("an object", object_));
}

bool JsonObjectReader::has(const std::string& key) const { return object_.contains(key); }

const nlohmann::json& JsonObjectReader::required(const std::string& key) {
  read_.insert(key);
  if (!object_.contains(key)) throw JsonInputError(child_path(key), "missing; this field is required");
  return object_.at(key);
}

const nlohmann::json* JsonObjectReader::optional(const std::string& key) {
  read_.insert(key);
  return object_.contains(key) ? &object_.at(key) : nullptr;
}

double JsonObjectReader::number(const std::string& key) { return read_number(required(key), child_path(key)); }

double JsonObjectReader::number(const std::string& key, double fallback) {
  const nlohmann::json* v = optional(key);
  return v ? read_number(*v, child_path(key)) : fallback;
}

double JsonObjectReader::positive_number(const std::string& key) {
  const double x = number(key);
  if (!(x > 0)) throw JsonInputError(child_path(key), "expected a number > 0, got " + json_snippet(object_.at(key)));
  return x;
}

double JsonObjectReader::positive_number(const std::string& key, double fallback) {
  return has(key) ? positive_number(key) : (read_.insert(key), fallback);
}

double JsonObjectReader::non_negative_number(const std::string& key, double fallback) {
  const double x = number(key, fallback);
  if (!(x >= 0)) throw JsonInputError(child_path(key), "expected a number >= 0, got " + json_snippet(object_.at(key)));
  return x;
}

long JsonObjectReader::integer(const std::string& key, long min_value, long max_value) {
  required(key);
  return integer(key, min_value, min_value, max_value);
}

long JsonObjectReader::integer(const std::string& key, long fallback, long min_value, long max_value) {
  const nlohmann::json* v = optional(key);
  if (!v) return fallback;
  const std::string range = "an integer in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "]";
  // Written as an integer (1, not 1.0), as every integer field of every file must be.
  if (!v->is_number_integer()) throw JsonInputError(child_path(key), expected(range, *v));
  const double x = v->get<double>();
  if (x < static_cast<double>(min_value) || x > static_cast<double>(max_value)) {
    throw JsonInputError(child_path(key), "expected " + range + ", got " + json_snippet(*v));
  }
  return static_cast<long>(x);
}

bool JsonObjectReader::boolean(const std::string& key, bool fallback) {
  const nlohmann::json* v = optional(key);
  if (!v) return fallback;
  if (!v->is_boolean()) throw JsonInputError(child_path(key), expected("true or false", *v));
  return v->get<bool>();
}

std::string JsonObjectReader::string(const std::string& key) {
  const nlohmann::json& v = required(key);
  if (!v.is_string()) throw JsonInputError(child_path(key), expected("a string", v));
  return v.get<std::string>();
}

std::string JsonObjectReader::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : (read_.insert(key), fallback);
}

std::string JsonObjectReader::choice(const std::string& key, const std::vector<std::string>& allowed,
                                     const std::string& fallback) {
  const std::string value = fallback.empty() ? string(key) : string(key, fallback);
  if (std::find(allowed.begin(), allowed.end(), value) != allowed.end()) return value;
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  std::string message = "unknown value \"" + value + "\"; expected one of: " + list;
  if (auto near = closest_match(value, allowed)) message += " (did you mean \"" + *near + "\"?)";
  throw JsonInputError(child_path(key), message);
}

std::vector<double> JsonObjectReader::numbers(const std::string& key, std::size_t expected_size) {
  const nlohmann::json& v = required(key);
  const std::string what = "an array of " + std::to_string(expected_size) + " numbers";
  if (!v.is_array()) throw JsonInputError(child_path(key), expected(what, v));
  if (v.size() != expected_size) {
    throw JsonInputError(child_path(key), "expected " + what + ", got " + std::to_string(v.size()) + " elements");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    out.push_back(read_number(v[i], child_path(key) + "[" + std::to_string(i) + "]"));
  return out;
}

JsonObjectReader JsonObjectReader::object(const std::string& key) {
  return JsonObjectReader(required(key), child_path(key));
}

void JsonObjectReader::finish() const {
  std::vector<std::string> known(read_.begin(), read_.end());
  for (const auto& [key, value] : object_.items()) {
    if (read_.count(key)) continue;
    std::string message = "unknown key \"" + key + "\"";
    if (auto near = closest_match(key, known)) message += " (did you mean \"" + *near + "\"?)";
    throw JsonInputError(child_path(key), message);
  }
}

}  // namespace stobench
