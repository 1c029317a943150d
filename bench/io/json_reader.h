#pragma once
// Checked reading of JSON input (scenario files, result tables): every value is read through a
// reader that knows its JSON path, so an error says where it is and what was expected:
//   $.estimators[1].params.alpha: expected a number > 0, got "fast"
// Unknown keys are errors too, with a "did you mean" for near misses (a misspelt key must never
// be silently ignored).

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace stobench {

/// Bad input at a JSON path. what() = "<path>: <message>".
class JsonInputError : public std::invalid_argument {
 public:
  JsonInputError(const std::string& path, const std::string& message)
      : std::invalid_argument(path + ": " + message), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// A short rendering of a JSON value for messages (long values are cut).
std::string json_snippet(const nlohmann::json& value);

/// The closest of candidates to word by edit distance, if close enough to be a likely typo.
std::optional<std::string> closest_match(const std::string& word, const std::vector<std::string>& candidates);

/// Reads one JSON object; call finish() after the last read to reject keys that were not read.
class JsonObjectReader {
 public:
  JsonObjectReader(const nlohmann::json& object, std::string path);

  const std::string& path() const { return path_; }
  std::string child_path(const std::string& key) const { return path_ + "." + key; }
  bool has(const std::string& key) const;

  /// The raw value of a key (marks it read); throws if missing.
  const nlohmann::json& required(const std::string& key);
  /// The raw value, or nullptr when absent (marks it read).
  const nlohmann::json* optional(const std::string& key);

  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  double positive_number(const std::string& key);
  double positive_number(const std::string& key, double fallback);
  double non_negative_number(const std::string& key, double fallback);
  long integer(const std::string& key, long fallback, long min_value, long max_value);
  long integer(const std::string& key, long min_value, long max_value);  ///< required
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  /// One of the allowed strings; the error lists them (with a "did you mean").
  std::string choice(const std::string& key, const std::vector<std::string>& allowed, const std::string& fallback);
  std::vector<double> numbers(const std::string& key, std::size_t expected_size);
  JsonObjectReader object(const std::string& key);

  /// Throws on the first key that was never read.
  void finish() const;

 private:
  const nlohmann::json& object_;
  std::string path_;
  std::set<std::string> read_;
};

/// Checks one value: a finite number (the message names path and the value found).
double read_number(const nlohmann::json& value, const std::string& path);

}  // namespace stobench
