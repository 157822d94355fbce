// The one exception type of the library. Every failure the library reports is an mfgp::Error with
// a kind (what went wrong, which decides the exit code of the apps), a context (file:line:token or
// a JSON path) and a message.
#pragma once

#include <stdexcept>
#include <string>

namespace mfgp {

enum class ErrorKind {
  kUsage,    // a caller passed arguments that make no sense together
  kParse,    // a malformed input file (ASF, AMC, JSON syntax)
  kConfig,   // a well-formed file whose content is wrong (clip list, config, missing data)
  kModel,    // a model file that does not fit (shape, schema, labels)
  kNumeric,  // a numerical failure (non-finite value, failed factorisation)
  kIo,       // the file system refused (cannot read or write)
};

const char* ErrorKindName(ErrorKind kind);

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string context, std::string message);

  ErrorKind kind() const { return kind_; }
  const std::string& context() const { return context_; }
  const std::string& message() const { return message_; }

 private:
  ErrorKind kind_;
  std::string context_;
  std::string message_;
};

// "file:line" or "file:line: near 'token'" for error contexts. Unprintable bytes of the token are
// shown as \xNN so that binary garbage yields a readable message.
std::string FileLine(const std::string& file, int line);
std::string FileLineToken(const std::string& file, int line, const std::string& token);
std::string Printable(const std::string& text, std::size_t max_length = 40);

}  // namespace mfgp
