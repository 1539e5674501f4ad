#include "forager/json_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

namespace forager {

using nlohmann::json;

bool ParseJsonText(std::string_view text, const std::string& source, json* out,
                   std::string* error) {
  try {
    *out = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    *error = source + ": not valid JSON: " + e.what();
    return false;
  }
  return true;
}

std::string JsonNumberText(double d) {
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  if (std::isnan(d)) return "nan";
  char buf[40];
  if (d == std::floor(d) && std::fabs(d) < 1e15) {
    std::snprintf(buf, sizeof(buf), "%.0f", d);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, d);
    if (std::strtod(buf, nullptr) == d) break;
  }
  return buf;
}

namespace {

// A value as messages show it: its JSON text, cut after 80 bytes.
std::string Shown(const json& v) {
  std::string text = v.dump();
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  return text;
}

}  // namespace

JsonReader::JsonReader(const json& j, std::string source, std::string path, std::string* error)
    : j_(j), source_(std::move(source)), path_(std::move(path)), error_(error) {}

JsonReader JsonReader::Child(const json& j, const std::string& key) const {
  return JsonReader(j, source_, Path(key), error_);
}

std::string JsonReader::Path(const std::string& key) const {
  return path_.empty() ? key : key.empty() ? path_ : path_ + "." + key;
}

bool JsonReader::Fail(const std::string& key, const std::string& why) {
  if (ok_) {
    const std::string where = Path(key);
    *error_ = (source_.empty() ? "" : source_ + ": ") + (where.empty() ? "" : where + ": ") + why;
  }
  ok_ = false;
  return false;
}

bool JsonReader::IsObject() {
  if (!ok_) return false;
  if (j_.is_object()) return true;
  return Fail("", "expected an object, got " + Shown(j_));
}

const json* JsonReader::Find(const std::string& key) {
  if (!ok_) return nullptr;
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  if (!j_.is_object()) return nullptr;
  auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

bool JsonReader::Has(const std::string& key) const {
  return j_.is_object() && j_.find(key) != j_.end();
}

bool JsonReader::Required(const std::string& key) {
  if (!ok_) return false;
  return Has(key) || Fail(key, "required");
}

bool JsonReader::Number(const std::string& key, double* out, double min, double max,
                        bool min_open, bool max_open) {
  const json* v = Find(key);
  if (v == nullptr) return ok_;
  if (!v->is_number()) return Fail(key, "expected a number, got " + Shown(*v));
  const double d = v->get<double>();
  const bool above = min_open ? d > min : d >= min;
  const bool below = max_open ? d < max : d <= max;
  if (!std::isfinite(d) || !above || !below) {
    std::string range;
    if (std::isinf(max) && std::isinf(min)) {
      range = "a finite number";
    } else if (std::isinf(max)) {
      range = std::string("a number ") + (min_open ? "> " : ">= ") + JsonNumberText(min);
    } else if (std::isinf(min)) {
      range = std::string("a number ") + (max_open ? "< " : "<= ") + JsonNumberText(max);
    } else {
      range = std::string("a number in ") + (min_open ? "(" : "[") + JsonNumberText(min) + ", " +
              JsonNumberText(max) + (max_open ? ")" : "]");
    }
    return Fail(key, "expected " + range + ", got " + Shown(*v));
  }
  *out = d;
  return true;
}

bool JsonReader::Int(const std::string& key, int* out, int min, int max) {
  const json* v = Find(key);
  if (v == nullptr) return ok_;
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!v->is_number_integer()) {
    return Fail(key, "expected an integer in " + range + ", got " + Shown(*v));
  }
  // Unsigned values past int64 compare as large, not as negative.
  const bool too_large = v->is_number_unsigned() && v->get<uint64_t>() > uint64_t{INT64_MAX};
  const int64_t i = too_large ? INT64_MAX : v->get<int64_t>();
  if (i < min || i > max) {
    return Fail(key, "expected an integer in " + range + ", got " + Shown(*v));
  }
  *out = static_cast<int>(i);
  return true;
}

bool JsonReader::Bool(const std::string& key, bool* out) {
  const json* v = Find(key);
  if (v == nullptr) return ok_;
  if (!v->is_boolean()) return Fail(key, "expected true or false, got " + Shown(*v));
  *out = v->get<bool>();
  return true;
}

bool JsonReader::String(const std::string& key, std::string* out, bool allow_empty) {
  const json* v = Find(key);
  if (v == nullptr) return ok_;
  if (!v->is_string() || (!allow_empty && v->get_ref<const std::string&>().empty())) {
    return Fail(key, std::string(allow_empty ? "expected a string" : "expected a non-empty string") +
                         ", got " + Shown(*v));
  }
  *out = v->get<std::string>();
  return true;
}

bool JsonReader::Choice(const std::string& key, std::initializer_list<const char*> choices,
                        int* out) {
  const json* v = Find(key);
  if (v == nullptr) return ok_;
  std::string all;
  int i = 0;
  for (const char* c : choices) {
    if (v->is_string() && v->get_ref<const std::string&>() == c) {
      *out = i;
      return true;
    }
    all += std::string(all.empty() ? "" : ", ") + "\"" + c + "\"";
    ++i;
  }
  return Fail(key, "expected one of " + all + ", got " + Shown(*v));
}

bool JsonReader::Strings(const std::string& key, std::vector<std::string>* out, bool distinct) {
  const json* v = Find(key);
  if (v == nullptr) return ok_;
  if (!v->is_array()) return Fail(key, "expected a list of strings, got " + Shown(*v));
  std::vector<std::string> result;
  std::set<std::string> seen;
  for (size_t i = 0; i < v->size(); ++i) {
    const json& e = (*v)[i];
    const std::string at = key + "[" + std::to_string(i) + "]";
    if (!e.is_string() || e.get_ref<const std::string&>().empty()) {
      return Fail(at, "expected a non-empty string, got " + Shown(e));
    }
    if (distinct && !seen.insert(e.get<std::string>()).second) {
      return Fail(at, "duplicate entry " + Shown(e));
    }
    result.push_back(e.get<std::string>());
  }
  *out = std::move(result);
  return true;
}

bool JsonReader::Ints(const std::string& key, std::vector<int>* out, int min, int max) {
  const json* v = Find(key);
  if (v == nullptr) return ok_;
  if (!v->is_array()) return Fail(key, "expected a list of integers, got " + Shown(*v));
  std::vector<int> result;
  for (size_t i = 0; i < v->size(); ++i) {
    const json& e = (*v)[i];
    const bool in_range = e.is_number_integer() && !(e.is_number_unsigned() &&
                                                     e.get<uint64_t>() > uint64_t{INT64_MAX}) &&
                          e.get<int64_t>() >= min && e.get<int64_t>() <= max;
    if (!in_range) {
      return Fail(key + "[" + std::to_string(i) + "]", "expected an integer in [" +
                                                           std::to_string(min) + ", " +
                                                           std::to_string(max) + "], got " +
                                                           Shown(e));
    }
    result.push_back(static_cast<int>(e.get<int64_t>()));
  }
  *out = std::move(result);
  return true;
}

const json* JsonReader::Object(const std::string& key) {
  const json* v = Find(key);
  if (v == nullptr) return nullptr;
  if (!v->is_object()) {
    Fail(key, "expected an object, got " + Shown(*v));
    return nullptr;
  }
  return v;
}

bool JsonReader::Finish() {
  if (!ok_) return false;
  if (!j_.is_object()) return true;
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    if (std::find(known_.begin(), known_.end(), it.key()) == known_.end()) {
      std::string all;
      for (const std::string& k : known_) all += (all.empty() ? "" : ", ") + k;
      return Fail(it.key(), "unknown key (known: " + all + ")");
    }
  }
  return true;
}

}  // namespace forager
