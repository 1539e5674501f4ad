// CSV as the project writes and reads it (events.csv, and every other table it writes):
// RFC 4180. Fields are separated by ',' and records by "\n" (a "\r\n" is read as "\n"); a field
// holding a comma, a quote, a carriage return or a line break is written between double quotes,
// with each quote inside doubled, and may then span lines.
#ifndef FORAGER_CSV_H_
#define FORAGER_CSV_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace forager {

// One field, quoted when it needs to be: `green` -> green, `a,"b"` -> "a,""b""".
std::string CsvCell(std::string_view text);

// Reads records one at a time from a whole text.
class CsvReader {
 public:
  enum class Status { kRecord, kEnd, kError };

  explicit CsvReader(std::string_view text) : text_(text) {}

  // Reads the next record into *fields (one empty field for an empty line). kEnd when the text
  // is used up; kError, with *error saying why and line() where, on a quote inside an unquoted
  // field, anything but a comma or a line end after a closing quote, or a quoted field still
  // open at the end of the text. After kError, Next returns kEnd.
  Status Next(std::vector<std::string>* fields, std::string* error);

  // The first line (1-based) of the record Next returned, or the line of its error.
  int line() const { return line_; }
  // The raw text of the record Next returned, without its line end (for messages).
  std::string_view raw() const { return raw_; }
  // True when nothing is left after the record Next returned.
  bool at_end() const { return pos_ >= text_.size(); }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int next_line_ = 1;
  int line_ = 0;
  std::string_view raw_;
};

}  // namespace forager

#endif  // FORAGER_CSV_H_
