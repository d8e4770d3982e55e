#pragma once
// Line-by-line reading of a text file that may be gzip-compressed (zlib's gzread reads
// both plain and .gz files transparently), with the line number for messages. Used by the
// trajectory readers (dem/io/LammpsDumpReader.hpp, dem/io/MercuryDataReader.hpp).
#include <cstddef>
#include <string>

namespace granlc::dem {

class TextLines {
 public:
  // InputError naming the file if it cannot be opened.
  explicit TextLines(std::string path);
  ~TextLines();
  TextLines(const TextLines&) = delete;
  TextLines& operator=(const TextLines&) = delete;

  // The next line without its end-of-line characters; false at the end of the file.
  // InputError on a read error (a corrupt gzip stream).
  bool next(std::string& line);
  // Number of the line last returned (1-based).
  std::size_t lineNumber() const { return line_; }
  // True when the line last returned was the file's last one.
  bool atEnd();
  // False when the line last returned ended the file without an end-of-line: a file cut
  // short while it was written (every engine ends its lines).
  bool terminated() const { return terminated_; }
  const std::string& path() const { return path_; }

 private:
  bool fill();
  std::string path_;
  void* gz_ = nullptr;  // gzFile
  std::string buf_;
  std::size_t pos_ = 0;
  bool eof_ = false;
  std::size_t line_ = 0;
  bool terminated_ = true;
};

}  // namespace granlc::dem
