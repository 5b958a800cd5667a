// Helpers to build DSL errors as values: every compile error has a stable code, a
// message naming what was expected and what was found, and the line:col it refers to.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"

namespace ra::reward {

// A compile error at `span` (ErrorKind::kParse unless the error is a size limit).
inline std::unexpected<Error> SpanError(std::string code, std::string message, Span span,
                                        ErrorKind kind = ErrorKind::kParse) {
  return std::unexpected(Error{kind, std::move(code), std::move(message), span, {}});
}

// Quotes source text for a message: printable ASCII as is, other bytes as \xNN, and
// long text cut so that a 16 KiB identifier cannot flood a terminal.
std::string Quote(std::string_view text);

}  // namespace ra::reward

namespace ra::reward {

// Shortest "%g" text that reads back as the same double (for messages and CLI output).
std::string FormatNumber(double value);

// Six significant digits ("%.6g"), for human-facing ranges where the audit's outward
// rounding (a few ulps) would otherwise show as 1.0000000000000002.
std::string FormatShort(double value);

// The candidate closest to `name` by edit distance (transpositions count one), if it is
// close enough to be a plausible typo; empty otherwise.
std::string ClosestName(std::string_view name, const std::vector<std::string_view>& candidates);

}  // namespace ra::reward
