#include "forager/csv.h"

namespace forager {

std::string CsvCell(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

CsvReader::Status CsvReader::Next(std::vector<std::string>* fields, std::string* error) {
  fields->clear();
  if (pos_ >= text_.size()) return Status::kEnd;
  const size_t start = pos_;
  line_ = next_line_;
  auto fail = [&](const std::string& why) {
    *error = why;
    line_ = next_line_;
    pos_ = text_.size();
    return Status::kError;
  };
  std::string field;
  bool quoted = false;   // inside a quoted field
  bool was_quoted = false;  // the current field was a quoted one (now closed)
  size_t end = text_.size();  // end of the record's raw text
  size_t i = pos_;
  for (; i < text_.size(); ++i) {
    const char c = text_[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text_.size() && text_[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
          was_quoted = true;
        }
      } else {
        if (c == '\n') ++next_line_;
        field += c;
      }
      continue;
    }
    const bool crlf = c == '\r' && (i + 1 == text_.size() || text_[i + 1] == '\n');
    if (c == '\n' || crlf) {
      end = i;
      i += crlf && i + 1 < text_.size() ? 2 : 1;
      break;
    }
    if (c == ',') {
      fields->push_back(std::move(field));
      field.clear();
      was_quoted = false;
      continue;
    }
    if (was_quoted) return fail("'" + std::string(1, c) + "' after a closing quote");
    if (c == '"') {
      if (!field.empty()) return fail("a quote inside an unquoted field");
      quoted = true;
      continue;
    }
    field += c;
  }
  if (quoted) return fail("a quoted field opened on line " + std::to_string(line_) +
                          " is never closed");
  fields->push_back(std::move(field));
  raw_ = text_.substr(start, end - start);
  pos_ = i;
  if (end != text_.size()) ++next_line_;
  return Status::kRecord;
}

}  // namespace forager
