// Settings read from JSON objects: the one reader behind every settings file the project reads
// (controller parameters and their vision section, forager-bupimo's config and doughnut
// calibration, the scripted operator's parameters, a recording's readings).
//
// Each accessor reads one key, checks its type and range, and marks the key known; Finish()
// refuses every key that nothing asked for (a typo guard). The first problem wins and reads
// "<source>: <path>.<key>: <why>" ("<source>: " left out when the source is "", "<path>." at
// the top level); after it every accessor does nothing and returns false (or nullptr). An
// absent key leaves the output untouched (its default) and is not an error unless Required.
#ifndef FORAGER_JSON_READER_H_
#define FORAGER_JSON_READER_H_

#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace forager {

// Parses `text` as JSON. False with *error = "<source>: not valid JSON: <where and why>".
bool ParseJsonText(std::string_view text, const std::string& source, nlohmann::json* out,
                   std::string* error);

// A number as the messages print it: the shortest text that reads back as the same double
// ("0.5", "60", "3.14159265358979"), "inf" and "-inf".
std::string JsonNumberText(double d);

class JsonReader {
 public:
  // Reads the object `j` (not copied: it must outlive the reader). `source` names the file or
  // text in messages ("" for none), `path` the object's key path ("" at the top level).
  JsonReader(const nlohmann::json& j, std::string source, std::string path, std::string* error);

  // A reader of `j`, the object under `key` of this one: same source, path extended.
  JsonReader Child(const nlohmann::json& j, const std::string& key) const;

  bool ok() const { return ok_; }
  const std::string& source() const { return source_; }
  // "<path>.<key>", or key at the top level.
  std::string Path(const std::string& key) const;

  // False (and the error "expected a JSON object, got ...") unless the value is an object.
  bool IsObject();
  // The value of key, or nullptr when absent (or after an error). Marks the key known.
  const nlohmann::json* Find(const std::string& key);
  // True when key is present; does not mark it known.
  bool Has(const std::string& key) const;
  // Fails with "required" when key is absent.
  bool Required(const std::string& key);

  // A number in [min, max]; min_open / max_open exclude the bound. Non-finite values are
  // refused.
  bool Number(const std::string& key, double* out, double min, double max, bool min_open = false,
              bool max_open = false);
  // An integer (JSON integer syntax, no fraction) in [min, max].
  bool Int(const std::string& key, int* out, int min, int max);
  bool Bool(const std::string& key, bool* out);
  // A string; an empty one only when allow_empty.
  bool String(const std::string& key, std::string* out, bool allow_empty = false);
  // A string that is one of `choices`; *out is its index.
  bool Choice(const std::string& key, std::initializer_list<const char*> choices, int* out);
  // A list of non-empty strings (distinct ones when distinct).
  bool Strings(const std::string& key, std::vector<std::string>* out, bool distinct = true);
  // A list of integers in [min, max].
  bool Ints(const std::string& key, std::vector<int>* out, int min, int max);
  // A nested object; nullptr when absent, nullptr and !ok() when not an object.
  const nlohmann::json* Object(const std::string& key);

  // Records the error "<source>: <path>.<key>: <why>" (key "" names the object itself) unless
  // one was recorded already; returns false.
  bool Fail(const std::string& key, const std::string& why);
  // Fails on the first key that no accessor asked for: "<key>: unknown key (known: ...)".
  bool Finish();

 private:
  const nlohmann::json& j_;
  std::string source_;
  std::string path_;
  std::string* error_;
  std::vector<std::string> known_;
  bool ok_ = true;
};

}  // namespace forager

#endif  // FORAGER_JSON_READER_H_
