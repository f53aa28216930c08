#pragma once
// Numbers as text with a given count of significant digits, exactly as
// std::to_chars(first, last, value, std::chars_format::general, digits)
// writes them (printf's %.<digits>g), about three times faster: an output
// of a simulation holds hundreds of thousands of them.

namespace octoarm::io {

// Writes `value` (finite) to `out` (at least 32 chars) with `digits` in
// [1, 15] significant digits; returns the end of the text.
char* FormatSignificant(double value, int digits, char* out);

}  // namespace octoarm::io
