#include "common/error.h"

namespace ra {

std::unexpected<Error> MakeError(ErrorKind kind, std::string code, std::string message) {
  return std::unexpected(Error{kind, std::move(code), std::move(message), {}, {}});
}

std::unexpected<Error> FieldError(std::string field, std::string message) {
  Error e{ErrorKind::kInvalidArgument, "invalid_config", field + ": " + message, {}, field};
  return std::unexpected(std::move(e));
}

std::string_view ErrorKindName(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInvalidArgument: return "invalid_argument";
    case ErrorKind::kParse: return "parse";
    case ErrorKind::kNotFound: return "not_found";
    case ErrorKind::kConflict: return "conflict";
    case ErrorKind::kLimit: return "limit";
    case ErrorKind::kIo: return "io";
    case ErrorKind::kSolver: return "solver";
    case ErrorKind::kCancelled: return "cancelled";
    case ErrorKind::kUnavailable: return "unavailable";
    case ErrorKind::kInternal: return "internal";
  }
  return "unknown";
}

std::string Describe(const Error& error) {
  std::string out;
  if (error.span.line > 0) {
    out += std::to_string(error.span.line) + ":" + std::to_string(error.span.col) + ": ";
  }
  out += error.message;
  return out;
}

}  // namespace ra
