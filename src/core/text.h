// Small text helpers shared by the ASF and AMC parsers: a line cursor that tracks line numbers and
// strips CR, white-space tokenisation without allocation, and strict number parsing.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mfgp {

// Iterates over the lines of a text, numbering them from 1 and removing a trailing '\r'.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}
  // Next line into `line`; false at the end of the text.
  bool Next(std::string_view* line);
  int line_number() const { return line_number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_number_ = 0;
};

// Splits on blanks (space, tab, and any characters in `extra_separators`). Empty tokens dropped.
void Tokenize(std::string_view line, std::vector<std::string_view>* tokens, std::string_view extra_separators = "");

// Strict number parsing: the whole token must be a number. Returns false otherwise. `inf`, `nan`
// parse (callers decide whether a non-finite value is allowed).
bool ParseDouble(std::string_view token, double* value);
bool ParseInt(std::string_view token, long* value);

// True when the text holds a NUL byte or other control characters typical of binary data.
bool LooksBinary(std::string_view text);

std::string ToLower(std::string_view text);

// printf into a std::string of whatever length the result needs. (Fixed buffers truncated silently:
// a BVH value of 1e80 m came out as a cut-off number and the frame lost a channel; found by the
// round-trip fuzz target.)
std::string StringPrintf(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace mfgp
