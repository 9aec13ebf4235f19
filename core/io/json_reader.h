#pragma once
// The one JSON reader of the program (issue 25): scenes, robot models and a plain CSV
// trajectory's metadata are read through it, in the window and headless alike.
//
// - One text parse (parseJsonText): the nesting bound, syntax errors worded once
//   ("<source>: not valid JSON: parse error at line L, column C: ...", with a hint for NaN
//   and Infinity), and keys written twice in one object.
// - One path syntax in every message, the one `--set` takes: keys joined by '.', array
//   elements as [i] (`arms[1].links[2].length`, `joints[0].dh.a`).
// - One mechanism for keys a format does not know and keys written twice: each format
//   chooses, in its JsonPolicy, to warn (scenes: a hand-edited file still opens) or to fail
//   (robot models, trajectory metadata: a misspelt key would silently fall back to a default).
//
// Every message is "<source>: <path>: <problem>" or "<source>: <path> must be ...".
#include <nlohmann/json.hpp>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include "core/model/message_text.h"
#include "core/model/types.h"

namespace dal {

/// What a format does with a key it does not know (or does not use at that place), or one
/// written twice in an object.
enum class KeyPolicy { Warn, Fail };

struct JsonPolicy {
  std::string root = "the file";  ///< what a message calls the whole document
  KeyPolicy unknown = KeyPolicy::Warn;
  KeyPolicy duplicate = KeyPolicy::Warn;
  /// Keys any object may carry for people ("comment"), accepted everywhere and never read.
  std::vector<std::string> comment_keys;
};

/// A warning, before it is worded with its source.
struct JsonFinding {
  std::string path;     ///< "tasks[1].gain"; "" is the document
  std::string problem;  ///< starts with ": " or " "
};

/// JSON path of an object member: member("sim", "dt") = "sim.dt", member("", "sim") = "sim".
/// Array elements: text::idx("arms", 1) = "arms[1]".
inline std::string member(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}
using text::idx;

/// One document being read: its source (the file, or the name messages start with), its
/// policy and the warnings found so far.
class JsonReader {
 public:
  explicit JsonReader(std::string source, JsonPolicy policy = {});
  const std::string& source() const { return source_; }
  const JsonPolicy& policy() const { return policy_; }

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const;
  void warn(const std::string& path, const std::string& problem);
  /// A key problem under `policy`: a warning ending in `if_warned`, or an error ending in
  /// `if_failed`.
  void keyProblem(KeyPolicy policy, const std::string& path, const std::string& problem,
                  const std::string& if_warned, const std::string& if_failed = "");

  const std::vector<JsonFinding>& findings() const { return findings_; }
  std::vector<JsonFinding> takeFindings() { return std::move(findings_); }
  /// "<source>: <path><problem>", the form every message has.
  std::string message(const JsonFinding& f) const;
  std::vector<std::string> messages() const;

 private:
  std::string source_;
  JsonPolicy policy_;
  std::vector<JsonFinding> findings_;
};

/// Parses JSON text: refuses nesting deeper than kMaxNestingDepth, words syntax errors as
/// above, and reports keys written twice (the last value is kept) by the policy of `r`.
nlohmann::json parseJsonText(const std::string& text, JsonReader& r);

/// One JSON object being read: hands out its members by name and, at finish(), reports
/// every member nobody asked for by the reader's unknown-key policy. `known_elsewhere`
/// lists keys the format knows at this place but does not use in this variant (a path on a
/// relative task), reported as "not used by <variant>".
class JsonObject {
 public:
  JsonObject(JsonReader& r, const nlohmann::json& j, std::string path);
  std::string at(const std::string& key) const { return member(path_, key); }
  const std::string& path() const { return path_; }
  /// The member, or nullptr when absent or null (null means "use the default").
  const nlohmann::json* opt(const std::string& key);
  /// The member; an error when absent or null.
  const nlohmann::json& req(const std::string& key);
  /// Keys the format writes for people or other tools and does not read back.
  void skip(std::initializer_list<const char*> keys);
  void finish(std::initializer_list<const char*> known_elsewhere = {}, const std::string& variant = "");

 private:
  JsonReader& r_;
  const nlohmann::json& j_;
  std::string path_;
  std::vector<std::string> asked_;  ///< in the order asked (the "expected one of" list)
  std::set<std::string> asked_set_;
};

/// Typed values: each fails with the path and what the value must be.
std::string jsonType(const nlohmann::json& v);
double readDouble(JsonReader& r, const nlohmann::json& v, const std::string& path);  ///< finite
int readInt(JsonReader& r, const nlohmann::json& v, const std::string& path);
bool readBool(JsonReader& r, const nlohmann::json& v, const std::string& path);
std::string readString(JsonReader& r, const nlohmann::json& v, const std::string& path);
const nlohmann::json& readArray(JsonReader& r, const nlohmann::json& v, const std::string& path);
std::vector<double> readNumbers(JsonReader& r, const nlohmann::json& v, const std::string& path);
/// Exactly `count` numbers.
std::vector<double> readNumbers(JsonReader& r, const nlohmann::json& v, const std::string& path, size_t count);
std::vector<int> readInts(JsonReader& r, const nlohmann::json& v, const std::string& path);
std::vector<std::string> readStrings(JsonReader& r, const nlohmann::json& v, const std::string& path);
Vec3 readVec3(JsonReader& r, const nlohmann::json& v, const std::string& path);

/// Optional members: `out` keeps its value (the default) when the key is absent or null.
void readString(JsonReader& r, JsonObject& o, const char* key, std::string& out);
void readDouble(JsonReader& r, JsonObject& o, const char* key, double& out);
void readBool(JsonReader& r, JsonObject& o, const char* key, bool& out);

/// Enum spellings: one table per enum serves the reader, the writer and the messages.
template <class E>
struct Spelling {
  const char* word;
  E value;
};

template <class E, size_t N>
const char* wordOf(const Spelling<E> (&table)[N], E v) {
  for (const auto& s : table)
    if (s.value == v) return s.word;
  throw Error("JSON writer: enum value without a spelling");
}

template <class E, size_t N>
E readEnum(JsonReader& r, const nlohmann::json& v, const std::string& path, const Spelling<E> (&table)[N]) {
  const std::string w = readString(r, v, path);
  std::string choices;
  for (const auto& s : table) {
    if (w == s.word) return s.value;
    choices += (choices.empty() ? "" : ", ") + std::string(s.word);
  }
  r.fail(path, ": \"" + w + "\" is not one of " + choices);
}

template <class E, size_t N>
void readEnum(JsonReader& r, JsonObject& o, const char* key, E& out, const Spelling<E> (&table)[N]) {
  if (const nlohmann::json* v = o.opt(key)) out = readEnum(r, *v, o.at(key), table);
}

}  // namespace dal
