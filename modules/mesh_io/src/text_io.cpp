// Whole-file reading and writing, the line-counting tokenizer and number formatting that every
// text format of this module shares.
#include "text_io.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <system_error>

namespace anatomesh::mesh_io_detail {

void fail(const std::filesystem::path& path, const std::string& message) {
  throw Error(path.string() + ": " + message);
}

std::string read_whole_file(const std::filesystem::path& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) fail(path, "file not found");
  if (std::filesystem::is_directory(status)) fail(path, "is a folder, not a file");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) fail(path, "cannot open the file for reading");
  stream.seekg(0, std::ios::end);
  const std::streamoff size = stream.tellg();
  if (size < 0) fail(path, "cannot determine the file size");
  stream.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !stream.read(bytes.data(), size)) fail(path, "read error");
  return bytes;
}

void write_whole_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  if (!stream) fail(path, "cannot open the file for writing");
  stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  stream.flush();
  if (!stream) fail(path, "write error (disk full?)");
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::string join(const std::vector<std::string>& items) {
  std::string joined;
  for (const std::string& item : items) {
    if (!joined.empty()) joined += ", ";
    joined += item;
  }
  return joined;
}

void require_count_fits(std::uint64_t count, std::uint64_t bytes_each, std::uint64_t available, const std::filesystem::path& path,
                        std::string_view what) {
  if (bytes_each > 0 && count > available / bytes_each) {
    fail(path, "the header claims " + std::to_string(count) + " " + std::string(what) + ", more than the " + std::to_string(available) +
                   " bytes of data left can hold");
  }
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

void append_point(std::string& out, const Vector3& p) {
  append_number(out, p.x);
  out += ' ';
  append_number(out, p.y);
  out += ' ';
  append_number(out, p.z);
}

void append_integer(std::string& out, std::int64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

// ----- TextScanner ----------------------------------------------------------------------------

void TextScanner::skip_space() {
  while (position_ < text_.size()) {
    const char c = text_[position_];
    if (c == '\n') {
      ++line_;
      ++position_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++position_;
    } else if (comment_ != '\0' && c == comment_) {
      while (position_ < text_.size() && text_[position_] != '\n') ++position_;
    } else {
      return;
    }
  }
}

static bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

std::string_view TextScanner::next_token() {
  skip_space();
  token_line_ = line_;
  const std::size_t start = position_;
  while (position_ < text_.size() && !is_space(text_[position_])) ++position_;
  return text_.substr(start, position_ - start);
}

std::string_view TextScanner::peek_token() {
  skip_space();
  std::size_t end = position_;
  while (end < text_.size() && !is_space(text_[end])) ++end;
  return text_.substr(position_, end - position_);
}

bool TextScanner::next_line(std::string_view& line) {
  while (position_ < text_.size()) {
    const std::size_t start = position_;
    std::size_t end = text_.find('\n', start);
    if (end == std::string_view::npos) end = text_.size();
    token_line_ = line_;
    position_ = end < text_.size() ? end + 1 : end;
    if (end < text_.size()) ++line_;
    std::string_view candidate = text_.substr(start, end - start);
    if (comment_ != '\0') {
      const std::size_t comment_start = candidate.find(comment_);
      if (comment_start != std::string_view::npos) candidate = candidate.substr(0, comment_start);
    }
    while (!candidate.empty() && is_space(candidate.back())) candidate.remove_suffix(1);
    while (!candidate.empty() && is_space(candidate.front())) candidate.remove_prefix(1);
    if (!candidate.empty()) {
      line = candidate;
      return true;
    }
  }
  return false;
}

void TextScanner::skip_rest_of_line() {
  while (position_ < text_.size() && text_[position_] != '\n') ++position_;
}

double TextScanner::next_double(std::string_view what) { return parse_double(next_token(), what); }

std::int64_t TextScanner::next_integer(std::string_view what) { return parse_integer(next_token(), what); }

double TextScanner::parse_double(std::string_view token, std::string_view what) const {
  if (token.empty()) fail_at_line("missing " + std::string(what));
  const char* begin = token.data();
  const char* end = begin + token.size();
  // from_chars rejects the leading '+' that some writers emit.
  if (*begin == '+' && token.size() > 1) ++begin;
  double value = 0.0;
  const auto result = std::from_chars(begin, end, value);
  if (result.ec == std::errc::result_out_of_range) {
    fail_at_line("number '" + std::string(token) + "' out of range for " + std::string(what));
  }
  if (result.ec != std::errc() || result.ptr != end) {
    fail_at_line("malformed number '" + std::string(token) + "' for " + std::string(what));
  }
  return value;
}

std::int64_t TextScanner::parse_integer(std::string_view token, std::string_view what) const {
  if (token.empty()) fail_at_line("missing " + std::string(what));
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (*begin == '+' && token.size() > 1) ++begin;
  std::int64_t value = 0;
  const auto result = std::from_chars(begin, end, value);
  if (result.ec != std::errc() || result.ptr != end) {
    fail_at_line("malformed integer '" + std::string(token) + "' for " + std::string(what));
  }
  return value;
}

void TextScanner::fail_at_line(const std::string& message) const {
  fail(source_, "line " + std::to_string(token_line_) + ": " + message);
}

}  // namespace anatomesh::mesh_io_detail
