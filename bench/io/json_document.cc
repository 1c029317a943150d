#include "bench/io/json_document.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <utility>
#include <vector>

#include "bench/io/json_reader.h"

namespace stobench {
namespace {

/// Builds the document from nlohmann's event parser (which does not recurse), refusing a value
/// nested deeper than kMaxJsonDepth and a repeated key, and keeping the JSON path of the value
/// being read for the error message.
class BoundedDocumentBuilder : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit BoundedDocumentBuilder(std::string root_path) : root_path_(std::move(root_path)) {}

  bool null() override { return add(nullptr); }
  bool boolean(bool v) override { return add(v); }
  bool number_integer(number_integer_t v) override { return add(v); }
  bool number_unsigned(number_unsigned_t v) override { return add(v); }
  bool number_float(number_float_t v, const string_t&) override { return add(v); }
  bool string(string_t& v) override { return add(std::move(v)); }
  bool binary(binary_t&) override { return fail("binary values are not JSON"); }
  bool start_object(std::size_t) override { return open(nlohmann::json::object()); }
  bool start_array(std::size_t) override { return open(nlohmann::json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    const bool repeated = open_.back()->contains(k);
    keys_.back() = std::move(k);
    return repeated ? fail("the key appears twice in its object; keep one") : true;
  }

  bool parse_error(std::size_t, const std::string& last_token, const nlohmann::json::exception& e) override {
    constexpr int kNumberOverflow = 406;  // nlohmann's out_of_range.406: a number beyond a double's range
    if (e.id == kNumberOverflow) {
      return fail("the number " + last_token +
                  " is out of the range of a double (magnitude at most about 1.8e308); give a finite number");
    }
    return fail(std::string("not valid JSON: ") + e.what());
  }

  /// The document, or the JsonInputError of the first problem.
  nlohmann::json take() {
    if (error_) throw *error_;
    return std::move(root_);
  }

 private:
  bool add(nlohmann::json v) {
    if (open_.empty()) {
      root_ = std::move(v);
    } else {
      insert(std::move(v));
    }
    return true;
  }

  nlohmann::json* insert(nlohmann::json v) {
    nlohmann::json& parent = *open_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return &parent.back();
    }
    return &(parent[keys_.back()] = std::move(v));
  }

  bool open(nlohmann::json container) {
    if (open_.size() >= kMaxJsonDepth) {
      return fail(std::string("arrays and objects nested more than ")
                      .append(std::to_string(kMaxJsonDepth))
                      .append(" levels deep; no stobench file needs more than about 8"));
    }
    nlohmann::json* slot = open_.empty() ? &(root_ = std::move(container)) : insert(std::move(container));
    open_.push_back(slot);
    keys_.emplace_back();
    return true;
  }

  bool close() {
    open_.pop_back();
    keys_.pop_back();
    return true;
  }

  /// The path of the value being read: in an array, the index of the open element (or, at the
  /// innermost level, of the next one).
  std::string current_path() const {
    std::string path = root_path_;
    for (std::size_t level = 0; level < open_.size(); ++level) {
      // Appended piece by piece: g++ 12 warns (wrongly) on the temporaries of operator+ here.
      if (open_[level]->is_array()) {
        const std::size_t size = open_[level]->size();
        path.append("[").append(std::to_string(level + 1 < open_.size() ? size - 1 : size)).append("]");
      } else {
        path.append(".").append(keys_[level]);
      }
    }
    return path;
  }

  bool fail(const std::string& message) {
    if (!error_) error_.emplace(current_path(), message);
    return false;
  }

  std::string root_path_;
  nlohmann::json root_;
  std::vector<nlohmann::json*> open_;  ///< the arrays and objects being read, outermost first
  std::vector<std::string> keys_;      ///< per open object, the key of the value being read
  std::optional<JsonInputError> error_;
};

std::invalid_argument too_large(const std::string& source_name) {
  return std::invalid_argument(source_name + ": larger than the " + std::to_string(kMaxJsonBytes >> 20) +
                               " MiB a stobench JSON file may have");
}

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& source_name) {
  if (text.size() > kMaxJsonBytes) throw too_large(source_name);
  BoundedDocumentBuilder builder(source_name + ": $");
  nlohmann::json::sax_parse(text, &builder);
  return builder.take();
}

nlohmann::json read_json_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw std::invalid_argument(path + ": is a directory, not a JSON file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open the file (" + std::strerror(errno) + ")");
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxJsonBytes) throw too_large(path);
  }
  return parse_json_text(text, path);
}

}  // namespace stobench
