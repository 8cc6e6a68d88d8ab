// Internal helpers shared by the format readers and writers: whole-file reading, a fast
// line-counting tokenizer over std::from_chars, number formatting and error phrasing.
#pragma once

#include "anatomesh/core/vector3.h"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "anatomesh/core/error.h"

namespace anatomesh::mesh_io_detail {

// "<path>: <message>", the shape of every error this module throws.
[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message);

// The whole file as bytes; throws Error naming the file when it is missing or unreadable.
std::string read_whole_file(const std::filesystem::path& path);
// Writes `bytes` to `path` (a temporary chosen by write_file_atomically); throws on failure.
void write_whole_file(const std::filesystem::path& path, std::string_view bytes);

// Lower-case extension with its dot (".stl"), "" when there is none.
std::string lower_extension(const std::filesystem::path& path);
// "a, b, c", for error messages listing the supported extensions.
std::string join(const std::vector<std::string>& items);

bool equals_ignoring_case(std::string_view a, std::string_view b);

// A header's count, checked before anything is allocated for it: `count` items of at least
// `bytes_each` bytes must fit in the `available` bytes of the file, else Error naming the file
// (a PLY claiming 300 million vertices in 200 bytes made the reader take 7 GB before it failed).
void require_count_fits(std::uint64_t count, std::uint64_t bytes_each, std::uint64_t available, const std::filesystem::path& path,
                        std::string_view what);

// Shortest text that reads back to the same double (std::to_chars), appended to `out`.
void append_number(std::string& out, double value);
// The three coordinates of p, separated by spaces (no newline).
void append_point(std::string& out, const Vector3& p);
void append_integer(std::string& out, std::int64_t value);

// Whitespace-separated tokens over a text held in memory, with the line number of the last
// token returned, so malformed input can be reported as "<file>: line N: ...".
class TextScanner {
 public:
  // `comment` starts a comment that runs to the end of the line ('\0' = none).
  TextScanner(std::string_view text, const std::filesystem::path& source, char comment = '\0',
              std::size_t first_line = 1)
      : text_(text), source_(source), comment_(comment), line_(first_line), token_line_(first_line) {}

  // Next token, or an empty view at the end of the text.
  std::string_view next_token();
  std::string_view peek_token();
  bool at_end() { return peek_token().empty(); }
  // The next non-blank, non-comment line without its end-of-line characters; false at the end.
  bool next_line(std::string_view& line);
  // Moves past the end of the current line (after the last token returned).
  void skip_rest_of_line();

  double next_double(std::string_view what);
  std::int64_t next_integer(std::string_view what);
  // Parses a token already taken; `what` names the field in the error message.
  double parse_double(std::string_view token, std::string_view what) const;
  std::int64_t parse_integer(std::string_view token, std::string_view what) const;

  std::size_t line() const { return token_line_; }
  std::size_t text_size() const { return text_.size(); }
  const std::filesystem::path& source() const { return source_; }
  [[noreturn]] void fail_at_line(const std::string& message) const;

 private:
  void skip_space();

  std::string_view text_;
  const std::filesystem::path& source_;
  char comment_;
  std::size_t position_ = 0;
  std::size_t line_;        // line of position_
  std::size_t token_line_;  // line of the last token returned
};

// Little-endian or big-endian scalar decoding from raw bytes (memcpy: no alignment needs).
template <class T>
T load_scalar(const char* bytes, bool big_endian) {
  char buffer[sizeof(T)];
  std::memcpy(buffer, bytes, sizeof(T));
  const bool host_big = std::endian::native == std::endian::big;
  if (big_endian != host_big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(buffer[i], buffer[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, buffer, sizeof(T));
  return value;
}

// Appends the little-endian bytes of `value`.
template <class T>
void append_little_endian(std::string& out, T value) {
  char buffer[sizeof(T)];
  std::memcpy(buffer, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(buffer[i], buffer[sizeof(T) - 1 - i]);
  }
  out.append(buffer, sizeof(T));
}

}  // namespace anatomesh::mesh_io_detail
