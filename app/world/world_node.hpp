// The parsed text of a world file, before its meaning is checked: a tree of maps, sequences and
// scalars in which every node remembers the file, line and column it was written at, so that every
// problem found later can be reported as `file:line:column: message`.
//
// Reading a world file (loadWorldTree):
// - YAML 1.2 through yaml-cpp's parse events (kept inside world_node.cpp); anchors and aliases
//   (&name, *name) work as YAML defines them (an alias inside its own anchor, a node containing
//   itself, is a problem; so is a tree of more than 10⁶ values once aliases are expanded), and
//   the merge key `<<: *name` (YAML 1.1 merge-key type, which yaml-cpp 0.7 does not implement)
//   is applied here: the keys of the merged map(s) are added where the map does not set them
//   itself.
// - `include: FILE` or `include: [FILE, …]` at the top level merges other world files (paths
//   relative to the including file) underneath this one: included files in order, each later one
//   over the earlier, and the including file over all of them. Maps merge key by key, recursively;
//   any other value replaces; a key set to null (`key: ~`) removes the key. Include cycles are
//   errors.
// - A key written twice in one map is an error (YAML forbids it; yaml-cpp would keep both).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace cosmos {

/// Where a node was written: 1-based line and column; line 0 when unknown (the whole file).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// One problem of a world file.
struct Problem {
  SourceLocation where;
  std::string message;
  /// "file:line:column: message" (or "file: message" without a line).
  std::string format() const;
};

/// Every problem found in a world file, in the order found. A LoadError whose what() lists them
/// one per line; LoadError::file() and line() are those of the first.
class WorldError : public LoadError {
 public:
  explicit WorldError(std::vector<Problem> problems);
  const char* what() const noexcept override { return text_.c_str(); }
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  std::vector<Problem> problems_;
  std::string text_;
};

/// A collector of problems: loading goes on after a problem so that a user sees all of them.
class Problems {
 public:
  /// `file`: named by the problems found without a place of their own (e.g. after includes were
  /// merged), instead of "<input>".
  explicit Problems(std::string file = {}) : file_(std::move(file)) {}
  void add(const SourceLocation& where, std::string message);
  bool empty() const { return list_.empty(); }
  const std::vector<Problem>& list() const { return list_; }
  /// Throws WorldError with every problem when there is any.
  void throwIfAny() const;

 private:
  std::string file_;
  std::vector<Problem> list_;
};

/// A node of the tree.
struct WorldNode {
  enum class Kind { Null, Scalar, Sequence, Map };
  Kind kind = Kind::Null;
  std::string scalar;                        ///< the text of a scalar
  bool quoted = false;                       ///< a scalar written in quotes: always a string
  std::vector<WorldNode> items;              ///< sequence items, or map values in document order
  std::vector<std::string> keys;             ///< map keys, parallel to items
  std::vector<SourceLocation> keyLocations;  ///< where each map key was written
  SourceLocation where;                      ///< where the value was written

  bool isMap() const { return kind == Kind::Map; }
  bool isSequence() const { return kind == Kind::Sequence; }
  bool isScalar() const { return kind == Kind::Scalar; }
  bool isNull() const { return kind == Kind::Null; }
  /// The value of `key` in a map, or nullptr.
  const WorldNode* find(const std::string& key) const;
  /// "a map", "a sequence", "a scalar 'text'" or "null", for messages.
  std::string describe() const;
};

/// Reads `path` (and its includes) into one merged tree. YAML syntax errors, unreadable files and
/// include cycles go to `problems`; the tree is then whatever could be read (possibly null).
WorldNode loadWorldTree(const std::string& path, Problems& problems);

/// Parses YAML text (no includes) as if read from `file`; for tests and embedded worlds.
WorldNode parseWorldText(const std::string& text, const std::string& file, Problems& problems);

/// The items separated by `separator`.
std::string joinList(const std::vector<std::string>& items, const std::string& separator = ", ");

/// The closest of `candidates` to `word` by edit distance, or "" when none is close enough to be a
/// likely typo (distance ≤ max(2, |word| / 3)).
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);

/// The offset of the first byte of `text` that does not start a valid UTF-8 sequence (overlong
/// forms, surrogates and code points above U+10FFFF are invalid), or std::string_view::npos.
std::size_t invalidUtf8At(std::string_view text);

/// Reads the entries of one map and reports, at finish(), every key that was never asked for as
/// "unknown key 'k' in CONTEXT (did you mean 'x'?)". A non-map node is reported as a wrong type at
/// construction and then behaves as an empty map.
class MapReader {
 public:
  /// `context` names the map in messages, e.g. "simulation" or "obstacles.box".
  MapReader(const WorldNode& node, std::string context, Problems& problems);
  /// The value of `key` (nullptr when absent or null); the key becomes known.
  const WorldNode* get(const std::string& key);
  /// Like get(), reporting "missing required key" at the map when the key is absent.
  const WorldNode* require(const std::string& key);
  /// Reports the unknown keys. Called by the destructor when not called before.
  void finish();
  ~MapReader();
  MapReader(const MapReader&) = delete;
  MapReader& operator=(const MapReader&) = delete;

  const std::string& context() const { return context_; }
  /// `context.key`.
  std::string path(const std::string& key) const;
  const WorldNode& node() const { return node_; }

 private:
  const WorldNode& node_;
  std::string context_;
  Problems& problems_;
  std::vector<std::string> known_;
  bool finished_ = false;
};

// Typed scalar reading: each reports "NAME: expected …, got …" at the node and returns nullopt-like
// failure through the bool result; `name` is the dotted key path used in the message.
/// The finite number `node` holds, silently (false otherwise: readNumber reports why); for readers
/// that build a value's name only for its message.
bool finiteNumber(const WorldNode& node, double& out);
bool readNumber(const WorldNode& node, const std::string& name, Problems& problems, double& out);
bool readInteger(const WorldNode& node, const std::string& name, Problems& problems, long& out);
bool readBool(const WorldNode& node, const std::string& name, Problems& problems, bool& out);
bool readString(const WorldNode& node, const std::string& name, Problems& problems,
                std::string& out);
/// A sequence of numbers; `size` ≥ 0 demands that many ("expected 3 numbers").
bool readNumbers(const WorldNode& node, const std::string& name, Problems& problems,
                 std::vector<double>& out, int size = -1);

}  // namespace cosmos
