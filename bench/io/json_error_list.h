#pragma once
// The errors of a document's independent sections, so that one reader serves both `stobench run`,
// which stops at the first error, and `stobench validate`, which lists every error it can find at
// once. The reader wraps the reading of each section in check(SECTION, NEEDS, read):
//   - kStopAtFirst: read() runs and its error propagates, as if there were no check;
//   - kListAll: read() runs unless its section, or a section it needs (whose values it uses), already
//     has an error; an error it throws (std::invalid_argument: bad input) is kept as its section's,
//     and reading goes on with the next section.
// A section is named by its JSON path without the document's prefix ("plant", "estimators[1]"), so
// the grid points of a sweep share their sections: the base scenario's error in a section is listed
// once, not once per grid point, and a section keeps its first error only.

#include <algorithm>
#include <initializer_list>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace stobench {

class JsonErrorList {
 public:
  enum class Mode { kStopAtFirst, kListAll };

  explicit JsonErrorList(Mode mode) : mode_(mode) {}

  /// Reads one section (see above); false when it was skipped or had an error (kListAll).
  template <class Read>
  bool check(const std::string& section, std::initializer_list<std::string_view> needs, Read&& read) {
    if (mode_ == Mode::kStopAtFirst) {
      read();
      return true;
    }
    if (failed(section) || std::any_of(needs.begin(), needs.end(), [&](std::string_view s) { return failed(s); })) {
      return false;
    }
    try {
      read();
      return true;
    } catch (const std::invalid_argument& e) {
      failed_.emplace(section);
      messages_.emplace_back(e.what());
      return false;
    }
  }

  template <class Read>
  bool check(const std::string& section, Read&& read) {
    return check(section, {}, read);
  }

  bool failed(std::string_view section) const { return failed_.find(section) != failed_.end(); }

  /// Every error kept, in the order the reader met them: "<file>: <JSON path>: <what to change>".
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  Mode mode_;
  std::set<std::string, std::less<>> failed_;
  std::vector<std::string> messages_;
};

}  // namespace stobench
