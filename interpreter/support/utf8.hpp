// Checking and quoting text that comes from outside (files, the command line,
// environment lines, REPL input): only well-formed UTF-8 may reach the
// interpreter, because every name can end up in JSON output.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace pg::support {

// Byte offset of the first byte that does not belong to a well-formed UTF-8
// sequence (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF), or
// npos when `s` is well-formed. A NUL byte counts as ill-formed: no input
// format of pgolog allows it.
size_t invalid_utf8_at(std::string_view s);

// A short, printable quotation of `s` for a message: at most `max` bytes of
// it (cut at a character boundary, "..." appended when cut), with control
// characters and bytes of ill-formed sequences written \xHH. The result is
// well-formed UTF-8 whatever `s` holds.
std::string quote_prefix(std::string_view s, size_t max = 80);

// "byte 0xFF": the byte at offset i of s, for "not valid UTF-8" messages.
std::string describe_byte(std::string_view s, size_t i);

}  // namespace pg::support
