// The one exception type of the library. Every failure the library reports is an mfgp::Error with
// a kind (what went wrong, which decides the exit code of the apps), a context (file:line:token or
// a JSON path) and a message.
#pragma once

#include <stdexcept>
#include <string>

namespace mfgp {

enum class ErrorKind {
  kUsage,     // a caller passed arguments that make no sense together
  kParse,     // a malformed input file (ASF, AMC, JSON syntax)
  kConfig,    // a well-formed file whose content is wrong (clip list, config, missing data)
  kModel,     // a model file that does not fit (shape, schema, labels)
  kNumeric,   // a numerical failure (non-finite value, failed factorisation)
  kIo,        // the file system refused (cannot read or write)
  kInternal,  // a broken invariant inside the library (a bug; shapes a caller inside mfgp got wrong)
};

// What is wrong with the field an error names (its context), so that a front end can map the
// error to its own flags without reading the message: a value that is invalid, or one that is
// missing and must be given.
enum class ErrorProblem { kInvalid, kMissing };

const char* ErrorKindName(ErrorKind kind);

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string context, std::string message, ErrorProblem problem = ErrorProblem::kInvalid);

  ErrorKind kind() const { return kind_; }
  ErrorProblem problem() const { return problem_; }
  const std::string& context() const { return context_; }
  const std::string& message() const { return message_; }

 private:
  ErrorKind kind_;
  ErrorProblem problem_;
  std::string context_;
  std::string message_;
};

// "file:line" or "file:line: near 'token'" for error contexts. Unprintable bytes of the token are
// shown as \xNN so that binary garbage yields a readable message.
std::string FileLine(const std::string& file, int line);
std::string FileLineToken(const std::string& file, int line, const std::string& token);
std::string Printable(const std::string& text, std::size_t max_length = 40);

}  // namespace mfgp
