// Recoverable failures are values (LLVM's Expected<T>): what a user or the world gets
// wrong comes back as Result<T>; a broken invariant is RA_CHECK (check.h).
#pragma once

#include <expected>
#include <string>
#include <string_view>
#include <utility>

namespace ra {

// Broad category; the service maps it to an HTTP status in exactly one place.
enum class ErrorKind {
  kInvalidArgument,  // bad config value, bad CLI flag, out-of-range budget
  kParse,            // malformed text: DSL source, JSON
  kNotFound,         // unknown id, missing file
  kConflict,         // state does not allow the operation
  kLimit,            // size or budget over a documented cap
  kIo,               // file system, database
  kSolver,           // a numerical solve that did not produce a usable answer
  kCancelled,        // work stopped on request
  kUnavailable,      // queue full, shutting down
  kInternal,         // a library threw something we did not expect
};

struct Span {
  int line = 0;  // 1-based; 0 when the error has no source position
  int col = 0;   // 1-based column in bytes
};

struct Error {
  ErrorKind kind = ErrorKind::kInvalidArgument;
  std::string code;     // stable machine-readable code, e.g. "unknown_identifier"
  std::string message;  // human sentence: what was expected, what was found
  Span span;            // source position for DSL errors
  std::string field;    // offending config field ("env.speed") when there is one
};

template <class T>
using Result = std::expected<T, Error>;

// Status-only result.
using Status = std::expected<void, Error>;

std::unexpected<Error> MakeError(ErrorKind kind, std::string code, std::string message);
std::unexpected<Error> FieldError(std::string field, std::string message);

std::string_view ErrorKindName(ErrorKind kind);

// "code: message" plus the position or field when present; for logs and CLI output.
std::string Describe(const Error& error);

}  // namespace ra

// Propagation (Abseil's RETURN_IF_ERROR / ASSIGN_OR_RETURN), in a function that returns
// a Result or a Status:
//   RA_TRY(expr);                       returns expr's error when it failed
//   RA_ASSIGN_OR_RETURN(auto x, expr);  returns expr's error, or declares x = its value
// expr may be a Result<T> of any T; x is the value itself (not a Result).
#define RA_TRY(expr)                                                                \
  do {                                                                              \
    if (auto&& ra_try_result_ = (expr); !ra_try_result_) {                          \
      return std::unexpected(ra_try_result_.error());                               \
    }                                                                               \
  } while (0)

#define RA_ASSIGN_OR_RETURN(decl, expr) \
  RA_ASSIGN_OR_RETURN_IMPL_(RA_ERROR_CONCAT_(ra_result_, __LINE__), decl, expr)
#define RA_ASSIGN_OR_RETURN_IMPL_(tmp, decl, expr)             \
  auto tmp = (expr);                                           \
  if (!tmp) return std::unexpected(std::move(tmp).error());    \
  decl = std::move(*tmp)
#define RA_ERROR_CONCAT_(a, b) RA_ERROR_CONCAT_INNER_(a, b)
#define RA_ERROR_CONCAT_INNER_(a, b) a##b
