// The bounded JSON entry point: any text is a document or a std::invalid_argument naming the
// source and the JSON path; nesting, size, number range and repeated keys are checked without
// recursion.

#include "bench/io/json_document.h"

#include <gtest/gtest.h>

#include <string>

#include "bench/io/json_reader.h"

namespace stobench {
namespace {

/// The message of parse_json_text's error on text (fails the test if it parses).
std::string error_of(const std::string& text) {
  try {
    parse_json_text(text, "f.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text.substr(0, 80);
  return "";
}

TEST(JsonDocument, ReadsWhatNlohmannReads) {
  const std::string text =
      R"({"a": [1, -2, 3.5, 18446744073709551615, "x", true, null, {"b": {}}, []], "c": {"d": [[]]}})";
  EXPECT_EQ(parse_json_text(text, "f.json"), nlohmann::json::parse(text));
  EXPECT_EQ(parse_json_text("7", "f.json"), nlohmann::json(7));
}

TEST(JsonDocument, DeepNestingIsRefusedWithItsPathWithoutRecursing) {
  // 100 000 levels: the old reader's error snippet recursed on it and overflowed the stack.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string message = error_of(deep);
  EXPECT_NE(message.find("nested more than 64 levels deep"), std::string::npos) << message.substr(0, 300);
  std::string path = "f.json: $";
  for (int level = 0; level < 63; ++level) path += "[0]";
  EXPECT_EQ(message.rfind(path + "[0]: ", 0), 0u) << message.substr(0, 300);
  // Exactly at the limit is fine; one more level inside any value is not.
  EXPECT_NO_THROW(parse_json_text(std::string(64, '[') + std::string(64, ']'), "f.json"));
  const std::string in_value = R"({"a": {"b": )" + std::string(63, '[') + std::string(63, ']') + "}}";
  EXPECT_EQ(error_of(in_value).rfind("f.json: $.a.b", 0), 0u) << error_of(in_value).substr(0, 100);
}

TEST(JsonDocument, ANumberBeyondADoubleNamesItsPath) {
  EXPECT_EQ(error_of(R"({"sampling": {"delta": 1e-4, "duration": 1e400}})"),
            "f.json: $.sampling.duration: the number 1e400 is out of the range of a double (magnitude at most "
            "about 1.8e308); give a finite number");
  EXPECT_EQ(error_of("[0, 1, -1e999]").rfind("f.json: $[2]: the number -1e999", 0), 0u);
}

TEST(JsonDocument, SyntaxErrorsNameThePathAndThePosition) {
  const std::string message = error_of(R"({"a": [1, 2, x]})");
  EXPECT_EQ(message.rfind("f.json: $.a[2]: not valid JSON: ", 0), 0u) << message;
  EXPECT_NE(message.find("line 1, column 14"), std::string::npos) << message;
  EXPECT_NE(error_of("").find("f.json: $: not valid JSON"), std::string::npos);
  EXPECT_NE(error_of("{} {}").find("f.json: $: not valid JSON"), std::string::npos);
}

TEST(JsonDocument, ARepeatedKeyIsRefused) {
  EXPECT_EQ(error_of(R"({"a": {"b": 1, "b": 2}})"), "f.json: $.a.b: the key appears twice in its object; keep one");
}

TEST(JsonDocument, TooLargeAndUnreadableFilesAreClearErrors) {
  const std::string message = error_of(std::string(kMaxJsonBytes + 1, ' '));
  EXPECT_EQ(message, "f.json: larger than the 256 MiB a stobench JSON file may have");
  try {
    read_json_file("/no/such/file.json");
    ADD_FAILURE() << "a missing file was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "/no/such/file.json: cannot open the file (No such file or directory)");
  }
  EXPECT_THROW(read_json_file("/tmp"), std::invalid_argument);  // a directory
}

}  // namespace
}  // namespace stobench
