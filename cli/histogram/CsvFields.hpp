#pragma once
// The data lines of a small text table (the histogram and angle files of
// `granlc compare-experiment`; docs/plots.md): `#` starts a comment (whole line or trailing),
// blank lines are skipped, fields are separated by ',' or ';' (the first of the two the line
// holds) or else by whitespace. Line numbers are 1-based and count every line of the file.
#include <string>
#include <vector>

namespace granlc::cli::histogram {

struct CsvLine {
  int number = 0;
  std::vector<std::string> fields;  // trimmed
};

// Every data line of `path`; an unreadable file is an InputError "<path>: cannot open the
// <what> file".
std::vector<CsvLine> readCsvLines(const std::string& path, const std::string& what);

// The whole field as a double (strtod syntax, so "nan" and "inf" parse); false otherwise.
bool parseNumber(const std::string& s, double& v);

}  // namespace granlc::cli::histogram
