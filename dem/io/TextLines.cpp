#include "dem/io/TextLines.hpp"

#include <zlib.h>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace granlc::dem {

TextLines::TextLines(std::string path) : path_(std::move(path)) {
  gz_ = gzopen(path_.c_str(), "rb");
  if (!gz_) throw InputError(fmt::format("{}: cannot open for reading", path_));
}

TextLines::~TextLines() {
  if (gz_) gzclose(static_cast<gzFile>(gz_));
}

bool TextLines::fill() {
  if (eof_) return false;
  char chunk[1 << 16];
  const int n = gzread(static_cast<gzFile>(gz_), chunk, sizeof chunk);
  if (n < 0) {
    int code = 0;
    const char* msg = gzerror(static_cast<gzFile>(gz_), &code);
    throw InputError(fmt::format("{}: read error after line {}: {}", path_, line_, msg ? msg : "unknown"));
  }
  if (n == 0) {
    eof_ = true;
    return false;
  }
  buf_.erase(0, pos_);
  pos_ = 0;
  buf_.append(chunk, static_cast<std::size_t>(n));
  return true;
}

bool TextLines::next(std::string& line) {
  for (;;) {
    const std::size_t nl = buf_.find('\n', pos_);
    if (nl != std::string::npos) {
      line.assign(buf_, pos_, nl - pos_);
      pos_ = nl + 1;
      terminated_ = true;
      break;
    }
    if (!fill()) {
      if (pos_ >= buf_.size()) return false;
      line.assign(buf_, pos_, std::string::npos);  // last line without a newline
      pos_ = buf_.size();
      terminated_ = false;
      break;
    }
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  ++line_;
  return true;
}

bool TextLines::atEnd() {
  while (pos_ >= buf_.size())
    if (!fill()) return true;
  return false;
}

}  // namespace granlc::dem
