#include "core/io/json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <set>

#include "core/io/nesting.h"

namespace dal {

using nlohmann::json;
using text::num;

JsonReader::JsonReader(std::string source, JsonPolicy policy)
    : source_(std::move(source)), policy_(std::move(policy)) {}

void JsonReader::fail(const std::string& path, const std::string& problem) const {
  throw Error(message({path, problem}));
}

void JsonReader::warn(const std::string& path, const std::string& problem) { findings_.push_back({path, problem}); }

void JsonReader::keyProblem(KeyPolicy policy, const std::string& path, const std::string& problem,
                            const std::string& if_warned, const std::string& if_failed) {
  if (policy == KeyPolicy::Fail) fail(path, problem + if_failed);
  warn(path, problem + if_warned);
}

std::string JsonReader::message(const JsonFinding& f) const {
  return source_ + ": " + (f.path.empty() ? policy_.root : f.path) + f.problem;
}

std::vector<std::string> JsonReader::messages() const {
  std::vector<std::string> out;
  for (const JsonFinding& f : findings_) out.push_back(message(f));
  return out;
}

namespace {

// JSON objects keep only the last of repeated keys; a hand-edited file with two "gain"s
// would silently lose one, so the text parse reports them with their path.
class DuplicateKeyFinder {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        frames_.push_back({event == E::object_start, {}, "", 0});
        break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) found.push_back(pathHere());
        break;
      }
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        elementDone();
        break;
      case E::value:
        elementDone();
        break;
    }
    return true;
  }
  std::vector<std::string> found;  ///< paths of the keys written twice

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;  // object: key of the member being read
    size_t count;     // array: elements read so far
  };
  // Built only for a finding: storing a path per frame costs O(depth^2) on deep input.
  std::string pathHere() const {
    std::string p;
    for (const Frame& f : frames_) p = f.object ? member(p, f.key) : idx(p, f.count);
    return p;
  }
  void elementDone() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().count;
  }
  std::vector<Frame> frames_;
};

// nlohmann's message without its "[json.exception.parse_error.101] " tag.
std::string untagged(const std::string& what) {
  const auto k = what.find("] ");
  return what.rfind("[json.exception", 0) == 0 && k != std::string::npos ? what.substr(k + 2) : what;
}

}  // namespace

json parseJsonText(const std::string& text, JsonReader& r) {
  checkJsonNesting(text, r.source());  // before the parse: copying a deep document overflows the stack
  json j;
  DuplicateKeyFinder duplicates;
  try {
    j = json::parse(text, std::ref(duplicates));
  } catch (const json::parse_error& e) {
    std::string what = untagged(e.what());  // keeps line and column
    // The word the lexer stopped in: NaN, Infinity, inf are common in files written by
    // other tools, and the plain message ("invalid literal") does not say why.
    const auto alpha = [&](size_t k) { return k < text.size() && std::isalpha(static_cast<unsigned char>(text[k])); };
    size_t b = e.byte > 0 ? e.byte - 1 : 0, end = b;
    while (b > 0 && alpha(b - 1)) --b;
    while (alpha(end)) ++end;
    std::string word = end > b ? text.substr(b, end - b) : "";
    for (char& ch : word) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (word == "nan" || word == "inf" || word == "infinity") what += " (NaN and Infinity are not JSON numbers)";
    throw Error(r.source() + ": not valid JSON: " + what);
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    throw Error(r.source() + ": not valid JSON: " + untagged(e.what()));
  }
  for (const std::string& path : duplicates.found)
    r.keyProblem(r.policy().duplicate, path, ": duplicate key", " (the last value is used)");
  return j;
}

JsonObject::JsonObject(JsonReader& r, const json& j, std::string path) : r_(r), j_(j), path_(std::move(path)) {
  if (!j.is_object()) r.fail(path_, " must be an object, got " + jsonType(j));
}

const json* JsonObject::opt(const std::string& key) {
  if (asked_set_.insert(key).second) asked_.push_back(key);
  const auto it = j_.find(key);
  return it == j_.end() || it->is_null() ? nullptr : &*it;
}

const json& JsonObject::req(const std::string& key) {
  const json* v = opt(key);
  if (!v) r_.fail(at(key), ": required field is missing");
  return *v;
}

void JsonObject::skip(std::initializer_list<const char*> keys) {
  for (const char* k : keys) opt(k);
}

void JsonObject::finish(std::initializer_list<const char*> known_elsewhere, const std::string& variant) {
  const std::vector<std::string>& comments = r_.policy().comment_keys;
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    const std::string& k = it.key();
    if (asked_set_.count(k) || std::find(comments.begin(), comments.end(), k) != comments.end()) continue;
    if (std::find_if(known_elsewhere.begin(), known_elsewhere.end(), [&](const char* e) { return k == e; }) !=
        known_elsewhere.end()) {
      r_.keyProblem(r_.policy().unknown, at(k), ": not used by " + variant, " (ignored)");
      continue;
    }
    std::string expected;  // only an error lists them (a warning per key stays short)
    if (r_.policy().unknown == KeyPolicy::Fail)
      for (const std::string& a : asked_) expected += (expected.empty() ? "" : ", ") + a;
    r_.keyProblem(r_.policy().unknown, at(k), ": unknown key", " (ignored)",
                  expected.empty() ? " (this object has no keys)" : " (expected one of: " + expected + ")");
  }
}

std::string jsonType(const json& v) { return std::string(v.type_name()); }

double readDouble(JsonReader& r, const json& v, const std::string& path) {
  if (!v.is_number()) r.fail(path, " must be a number, got " + jsonType(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) r.fail(path, " must be a finite number");
  return d;
}

int readInt(JsonReader& r, const json& v, const std::string& path) {
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max())
      r.fail(path, " = " + std::to_string(i) + " is out of range");
    return static_cast<int>(i);
  }
  if (v.is_number_unsigned()) r.fail(path, " is out of range");
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 1e9) return static_cast<int>(d);
    r.fail(path, " must be an integer, got " + num(d));
  }
  r.fail(path, " must be an integer, got " + jsonType(v));
}

bool readBool(JsonReader& r, const json& v, const std::string& path) {
  if (!v.is_boolean()) r.fail(path, " must be true or false, got " + jsonType(v));
  return v.get<bool>();
}

std::string readString(JsonReader& r, const json& v, const std::string& path) {
  if (!v.is_string()) r.fail(path, " must be a string, got " + jsonType(v));
  return v.get<std::string>();
}

const json& readArray(JsonReader& r, const json& v, const std::string& path) {
  if (!v.is_array()) r.fail(path, " must be an array, got " + jsonType(v));
  return v;
}

std::vector<double> readNumbers(JsonReader& r, const json& v, const std::string& path) {
  std::vector<double> out;
  for (size_t i = 0; i < readArray(r, v, path).size(); ++i) out.push_back(readDouble(r, v[i], idx(path, i)));
  return out;
}

std::vector<double> readNumbers(JsonReader& r, const json& v, const std::string& path, size_t count) {
  if (readArray(r, v, path).size() != count)
    r.fail(path, " must have " + std::to_string(count) + " values, got " + std::to_string(v.size()));
  return readNumbers(r, v, path);
}

std::vector<int> readInts(JsonReader& r, const json& v, const std::string& path) {
  std::vector<int> out;
  for (size_t i = 0; i < readArray(r, v, path).size(); ++i) out.push_back(readInt(r, v[i], idx(path, i)));
  return out;
}

std::vector<std::string> readStrings(JsonReader& r, const json& v, const std::string& path) {
  std::vector<std::string> out;
  for (size_t i = 0; i < readArray(r, v, path).size(); ++i) out.push_back(readString(r, v[i], idx(path, i)));
  return out;
}

Vec3 readVec3(JsonReader& r, const json& v, const std::string& path) {
  const std::vector<double> p = readNumbers(r, v, path, 3);
  return Vec3(p[0], p[1], p[2]);
}

void readString(JsonReader& r, JsonObject& o, const char* key, std::string& out) {
  if (const json* v = o.opt(key)) out = readString(r, *v, o.at(key));
}
void readDouble(JsonReader& r, JsonObject& o, const char* key, double& out) {
  if (const json* v = o.opt(key)) out = readDouble(r, *v, o.at(key));
}
void readBool(JsonReader& r, JsonObject& o, const char* key, bool& out) {
  if (const json* v = o.opt(key)) out = readBool(r, *v, o.at(key));
}

}  // namespace dal
