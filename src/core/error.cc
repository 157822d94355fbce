#include "core/error.h"

#include <cstdio>

namespace mfgp {

const char* ErrorKindName(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kUsage:
      return "usage error";
    case ErrorKind::kParse:
      return "parse error";
    case ErrorKind::kConfig:
      return "config error";
    case ErrorKind::kModel:
      return "model error";
    case ErrorKind::kNumeric:
      return "numerical error";
    case ErrorKind::kIo:
      return "i/o error";
    case ErrorKind::kInternal:
      return "internal error";
  }
  return "error";
}

namespace {
std::string Compose(const std::string& context, const std::string& message) {
  return context.empty() ? message : context + ": " + message;
}
}  // namespace

Error::Error(ErrorKind kind, std::string context, std::string message, ErrorProblem problem)
    : std::runtime_error(Compose(context, message)),
      kind_(kind),
      problem_(problem),
      context_(std::move(context)),
      message_(std::move(message)) {}

std::string Printable(const std::string& text, std::size_t max_length) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < max_length; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (text.size() > max_length) out += "...";
  return out;
}

std::string FileLine(const std::string& file, int line) { return file + ":" + std::to_string(line); }

std::string FileLineToken(const std::string& file, int line, const std::string& token) {
  return FileLine(file, line) + ": near '" + Printable(token) + "'";
}

}  // namespace mfgp
