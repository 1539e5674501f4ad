// UTF-8 checks for text that crosses a boundary: what a controller library returns, what a log
// file holds. nlohmann::json refuses (throws on) strings that are not UTF-8, so text bound for a
// JSON file must be checked or cleaned first.
#ifndef FORAGER_UTF8_H_
#define FORAGER_UTF8_H_

#include <cstddef>
#include <string>
#include <string_view>

namespace forager {

// The length of the well-formed UTF-8 sequence at the start of s (1 to 4), or 0 when there is
// none (a stray continuation byte, a cut sequence, an overlong form, a surrogate, past
// U+10FFFF). s must not be empty.
size_t Utf8SequenceLength(std::string_view s);

// True when all of s is well-formed UTF-8.
bool IsUtf8(std::string_view s);

// s with every byte that starts no well-formed sequence replaced by '?'.
std::string ToUtf8(std::string_view s);

}  // namespace forager

#endif  // FORAGER_UTF8_H_
