#include "app/world/world_node.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace cosmos {

std::string Problem::format() const {
  std::string s = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    s += ':';
    s += std::to_string(where.line);
    if (where.column > 0) {
      s += ':';
      s += std::to_string(where.column);
    }
  }
  s += ": ";
  s += message;
  return s;
}

namespace {

std::string joinProblems(const std::vector<Problem>& problems) {
  std::vector<std::string> lines;
  for (const Problem& p : problems) lines.push_back(p.format());
  return joinList(lines, "\n");
}

}  // namespace

std::size_t invalidUtf8At(std::string_view text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t k = 0; k < n;) {
    const unsigned char c = b[k];
    // Length of the sequence and the range of its second byte (RFC 3629, table 3-7 of Unicode:
    // no overlong forms, no surrogates, nothing above U+10FFFF).
    std::size_t len = 1;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c < 0x80) {
      ++k;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return k;
    }
    if (k + len > n || b[k + 1] < lo || b[k + 1] > hi) return k;
    for (std::size_t j = 2; j < len; ++j)
      if (b[k + j] < 0x80 || b[k + j] > 0xBF) return k;
    k += len;
  }
  return std::string_view::npos;
}

WorldError::WorldError(std::vector<Problem> problems)
    : LoadError(problems.empty() ? std::string() : problems.front().where.file,
                problems.empty() ? 0 : problems.front().where.line, "",
                problems.empty() ? std::string("no problem") : problems.front().message),
      problems_(std::move(problems)),
      text_(joinProblems(problems_)) {}

void Problems::add(const SourceLocation& where, std::string message) {
  // Control characters from the file (a key holding a carriage return) would rewrite the
  // terminal line the message is printed on: shown escaped, as C writes them.
  std::string shown;
  for (const char c : message) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7F) {
      shown += c;
    } else if (c == '\n') {
      shown += "\\n";
    } else if (c == '\r') {
      shown += "\\r";
    } else if (c == '\t') {
      shown += "\\t";
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02X", byte);
      shown += escaped;
    }
  }
  list_.push_back({where.file.empty() ? SourceLocation{file_, 0, 0} : where, std::move(shown)});
}

void Problems::throwIfAny() const {
  if (list_.empty()) return;
  // In file order, so that a user can walk down the file; problems found at the same place keep
  // the order they were found in.
  std::vector<Problem> sorted = list_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Problem& a, const Problem& b) {
    return std::tie(a.where.file, a.where.line, a.where.column) <
           std::tie(b.where.file, b.where.line, b.where.column);
  });
  throw WorldError(std::move(sorted));
}

const WorldNode* WorldNode::find(const std::string& key) const {
  if (kind != Kind::Map) return nullptr;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k] == key) return &items[k];
  }
  return nullptr;
}

std::string WorldNode::describe() const {
  switch (kind) {
    case Kind::Null:
      return "null";
    case Kind::Scalar:
      return (quoted ? "the string '" : "'") + scalar + "'";
    case Kind::Sequence:
      return "a sequence";
    case Kind::Map:
      return "a map";
  }
  return "?";
}

namespace {

SourceLocation locationOf(const YAML::Mark& mark, const std::string& file) {
  if (mark.line < 0) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

// Adds the entries of `from` that `to` does not have (YAML merge-key semantics: the map's own keys
// win, and among several merged maps the first one wins).
void addMissingEntries(WorldNode& to, const WorldNode& from) {
  for (std::size_t k = 0; k < from.keys.size(); ++k) {
    if (to.find(from.keys[k]) != nullptr) continue;
    to.keys.push_back(from.keys[k]);
    to.keyLocations.push_back(from.keyLocations[k]);
    to.items.push_back(from.items[k]);
  }
}

// A problem when `text` (a scalar or key at `at`) is not UTF-8: names and file names reach JSON
// outputs, which must be UTF-8.
void checkUtf8(const std::string& text, const SourceLocation& at, Problems& problems) {
  const std::size_t bad = invalidUtf8At(text);
  if (bad == std::string_view::npos) return;
  char byte[8];
  std::snprintf(byte, sizeof(byte), "0x%02X", static_cast<unsigned char>(text[bad]));
  problems.add(at, std::string("text is not valid UTF-8 (byte ") + byte + " at offset " +
                       std::to_string(bad) + "); save the file as UTF-8");
}

// Limits on one file's tree: its nesting as written, and its size once its aliases are expanded
// (nested aliases expand exponentially).
constexpr int kMaxDepth = 64;
constexpr long kMaxNodes = 1'000'000;
// Maps of at least this many keys find their duplicates through a hash (10⁵ obstacles), smaller
// ones by a search in place (no allocation).
constexpr std::size_t kHashedKeys = 32;

// The located tree built straight from yaml-cpp's parse events, without yaml-cpp's node graph in
// between (building and freeing that graph was most of the time of reading a large world). An
// alias is a copy of its anchor's finished node; an alias inside its own anchor (a node that would
// contain itself) is a problem.
class TreeBuilder : public YAML::EventHandler {
 public:
  TreeBuilder(const std::string& file, Problems& problems) : file_(file), problems_(problems) {
    root_.where = {file, 0, 0};
  }
  WorldNode take() { return std::move(root_); }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    WorldNode n;
    n.where = locationOf(mark, file_);
    admit(n.where);
    finish(std::move(n), anchor, 1);
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    WorldNode n;
    n.where = locationOf(mark, file_);
    if (admit(n.where)) {
      n.kind = WorldNode::Kind::Scalar;
      n.scalar = value;
      n.quoted = tag == "!";
      checkUtf8(n.scalar, n.where, problems_);
    }
    finish(std::move(n), anchor, 1);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    WorldNode n;
    n.where = locationOf(mark, file_);
    const std::size_t a = anchor - 1;
    if (a >= anchorSize_.size() || anchorSize_[a] == 0) {
      problems_.add(n.where,
                    "an alias used inside its own anchor (a node that would contain "
                    "itself)");
    } else if (admit(n.where, anchorSize_[a])) {
      n = anchors_[a];
    }
    add(std::move(n));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, WorldNode::Kind::Sequence);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, WorldNode::Kind::Map);
  }
  void OnMapEnd() override { close(); }

 private:
  // A sequence or map being read.
  struct Open {
    WorldNode node;  ///< null when dropped past the limits: its items are then dropped too
    YAML::anchor_t anchor = YAML::NullAnchor;
    long nodesBefore = 0;           ///< nodes_ when it opened: its size, for its aliases
    std::optional<WorldNode> key;   ///< a map's key whose value comes next
    std::vector<WorldNode> merged;  ///< a map's merge-key maps (`<<: *base`)
    std::unordered_map<std::string, std::size_t> index;  ///< a large map's key → entry
  };

  // Counts `nodes` values (map keys are not counted) against the limits; false past them
  // (reported once; the rest is dropped).
  bool admit(const SourceLocation& at, long nodes = 1) {
    if (exceeded_) return false;
    const bool key = !open_.empty() && open_.back().node.isMap() && !open_.back().key;
    const bool deep = open_.size() >= static_cast<std::size_t>(kMaxDepth);
    if (!deep && (key || (nodes_ += nodes) <= kMaxNodes)) return true;
    exceeded_ = true;
    problems_.add(at, deep ? "nested deeper than " + std::to_string(kMaxDepth) + " levels"
                           : "more than " + std::to_string(kMaxNodes) +
                                 " values once its aliases are expanded");
    return false;
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, WorldNode::Kind kind) {
    Open o;
    o.node.where = locationOf(mark, file_);
    if (admit(o.node.where)) o.node.kind = kind;
    o.anchor = anchor;
    o.nodesBefore = nodes_;
    open_.push_back(std::move(o));
  }

  void close() {
    Open o = std::move(open_.back());
    open_.pop_back();
    for (const WorldNode& m : o.merged) addMissingEntries(o.node, m);
    finish(std::move(o.node), o.anchor, nodes_ - o.nodesBefore + 1);
  }

  // A finished node: kept for its anchor's aliases, then added to its parent.
  void finish(WorldNode n, YAML::anchor_t anchor, long size) {
    if (anchor != YAML::NullAnchor) {
      if (anchors_.size() < anchor) {
        anchors_.resize(anchor);
        anchorSize_.resize(anchor, 0);
      }
      anchors_[anchor - 1] = n;
      anchorSize_[anchor - 1] = size;
    }
    add(std::move(n));
  }

  void add(WorldNode n) {
    if (open_.empty()) {
      root_ = std::move(n);
      return;
    }
    Open& parent = open_.back();
    if (parent.node.isSequence()) {
      parent.node.items.push_back(std::move(n));
    } else if (parent.node.isMap()) {
      if (!parent.key) {
        parent.key = std::move(n);
      } else {
        WorldNode key = std::move(*parent.key);
        parent.key.reset();
        entry(parent, std::move(key), std::move(n));
      }
    }
  }

  void entry(Open& map, WorldNode key, WorldNode value) {
    if (exceeded_) return;
    if (!key.isScalar()) {
      problems_.add(key.where, "map keys must be plain names");
      return;
    }
    if (key.scalar == "<<" && !key.quoted) {
      if (value.isMap()) {
        map.merged.push_back(std::move(value));
      } else if (value.isSequence() && std::all_of(value.items.begin(), value.items.end(),
                                                   [](const WorldNode& n) { return n.isMap(); })) {
        for (WorldNode& m : value.items) map.merged.push_back(std::move(m));
      } else {
        problems_.add(key.where,
                      "the merge key '<<' needs a map or a sequence of maps (an alias such as "
                      "*base), got " +
                          value.describe());
      }
      return;
    }
    const std::size_t seen = keyIndex(map, key.scalar);
    WorldNode& w = map.node;
    if (seen != kNone) {
      problems_.add(key.where, "key '" + key.scalar + "' written twice in one map (first at line " +
                                   std::to_string(w.keyLocations[seen].line) + ")");
      return;
    }
    w.keys.push_back(std::move(key.scalar));
    w.keyLocations.push_back(std::move(key.where));
    w.items.push_back(std::move(value));
  }

  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  // The entry of `key` in the map so far, or kNone (then recorded as the next entry).
  static std::size_t keyIndex(Open& map, const std::string& key) {
    const std::vector<std::string>& keys = map.node.keys;
    if (keys.size() < kHashedKeys) {
      const auto at = std::find(keys.begin(), keys.end(), key);
      return at == keys.end() ? kNone : static_cast<std::size_t>(at - keys.begin());
    }
    if (map.index.empty()) {
      for (std::size_t k = 0; k < keys.size(); ++k) map.index.emplace(keys[k], k);
    }
    const auto [at, added] = map.index.emplace(key, keys.size());
    return added ? kNone : at->second;
  }

  const std::string& file_;
  Problems& problems_;
  WorldNode root_;
  std::vector<Open> open_;
  std::vector<WorldNode> anchors_;  ///< by anchor id − 1: the finished node
  std::vector<long> anchorSize_;    ///< its node count; 0 while it is still open
  long nodes_ = 0;
  bool exceeded_ = false;
};

// `over` merged onto `base` (include semantics, see the header); `over`'s nodes are moved, not
// copied (a world's obstacles may be 10⁵ maps).
void mergeOver(WorldNode& base, WorldNode&& over) {
  if (!base.isMap() || !over.isMap()) {
    base = std::move(over);
    return;
  }
  for (std::size_t k = 0; k < over.keys.size(); ++k) {
    std::string& key = over.keys[k];
    WorldNode& value = over.items[k];
    const auto at = std::find(base.keys.begin(), base.keys.end(), key);
    if (at == base.keys.end()) {
      if (value.isNull()) continue;
      base.keys.push_back(std::move(key));
      base.keyLocations.push_back(std::move(over.keyLocations[k]));
      base.items.push_back(std::move(value));
      continue;
    }
    const std::size_t i = static_cast<std::size_t>(at - base.keys.begin());
    if (value.isNull()) {
      base.keys.erase(base.keys.begin() + static_cast<long>(i));
      base.keyLocations.erase(base.keyLocations.begin() + static_cast<long>(i));
      base.items.erase(base.items.begin() + static_cast<long>(i));
      continue;
    }
    base.keyLocations[i] = std::move(over.keyLocations[k]);
    mergeOver(base.items[i], std::move(value));
  }
  base.where = std::move(over.where);
}

WorldNode parseStream(std::istream& in, const std::string& file, Problems& problems) {
  try {
    YAML::Parser parser(in);
    TreeBuilder builder(file, problems);
    parser.HandleNextDocument(builder);
    return builder.take();
  } catch (const YAML::Exception& e) {
    problems.add(locationOf(e.mark, file), "YAML syntax: " + e.msg);
    return {};
  }
}

// Limits on a world's includes: every file may include several, so a chain of them can expand
// exponentially (each including the next twice).
constexpr std::size_t kMaxIncludeDepth = 16;
constexpr int kMaxIncludedFiles = 256;

struct IncludeBudget {
  int files = 0;
  bool exceeded = false;
};

WorldNode loadTree(const std::string& path, Problems& problems, std::vector<std::string>& stack,
                   IncludeBudget& budget, const SourceLocation& includedFrom) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string canonical = fs::weakly_canonical(fs::path(path), ec).string();
  if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
    problems.add(includedFrom, "include cycle: '" + path + "' is already being included");
    return {};
  }
  if (!includedFrom.file.empty() &&
      (budget.exceeded || stack.size() >= kMaxIncludeDepth || ++budget.files > kMaxIncludedFiles)) {
    if (!budget.exceeded) {
      problems.add(includedFrom, stack.size() >= kMaxIncludeDepth
                                     ? "include: nested deeper than " +
                                           std::to_string(kMaxIncludeDepth) + " files"
                                     : "include: more than " + std::to_string(kMaxIncludedFiles) +
                                           " files included in all (do includes include each "
                                           "other several times?)");
    }
    budget.exceeded = true;  // one message; the rest of the includes are not read
    return {};
  }
  const SourceLocation place =
      includedFrom.file.empty() ? SourceLocation{path, 0, 0} : includedFrom;
  if (fs::is_directory(path, ec)) {
    problems.add(place, "'" + path + "' is a folder, not a world file");
    return {};
  }
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) {
    problems.add(place, "'" + path + "' is not a regular file (a device or a pipe?)");
    return {};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    problems.add(place, "cannot open world file '" + path + "'");
    return {};
  }
  WorldNode root = parseStream(in, path, problems);
  if (!root.isMap()) {
    if (!root.isNull()) {
      problems.add(root.where, "a world file must be a map of sections");
    } else if (!includedFrom.file.empty()) {
      problems.add(place, "included file '" + path + "' is empty");
    }
    return {};
  }
  const WorldNode* include = root.find("include");
  if (include == nullptr) return root;
  std::vector<const WorldNode*> files;
  if (include->isScalar()) {
    files.push_back(include);
  } else if (include->isSequence()) {
    for (const WorldNode& item : include->items) {
      if (item.isScalar()) {
        files.push_back(&item);
      } else {
        problems.add(item.where, "include: expected a file name, got " + item.describe());
      }
    }
  } else if (!include->isNull()) {
    problems.add(include->where,
                 "include: expected a file name or a list of them, got " + include->describe());
  }
  stack.push_back(canonical);
  WorldNode merged;
  for (const WorldNode* f : files) {
    const fs::path target = fs::path(path).parent_path() / f->scalar;
    WorldNode included =
        loadTree(target.lexically_normal().string(), problems, stack, budget, f->where);
    if (merged.isNull()) {
      merged = std::move(included);
    } else if (included.isMap()) {
      mergeOver(merged, std::move(included));
    }
  }
  stack.pop_back();
  const auto at = std::find(root.keys.begin(), root.keys.end(), "include");
  const long i = at - root.keys.begin();
  root.keys.erase(at);
  root.keyLocations.erase(root.keyLocations.begin() + i);
  root.items.erase(root.items.begin() + i);
  if (!merged.isMap()) return root;
  mergeOver(merged, std::move(root));
  return merged;
}

}  // namespace

WorldNode loadWorldTree(const std::string& path, Problems& problems) {
  std::vector<std::string> stack;
  IncludeBudget budget;
  return loadTree(path, problems, stack, budget, {});
}

WorldNode parseWorldText(const std::string& text, const std::string& file, Problems& problems) {
  std::istringstream in(text);
  return parseStream(in, file, problems);
}

std::string joinList(const std::vector<std::string>& items, const std::string& separator) {
  std::string s;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (k > 0) s += separator;
    s += items[k];
  }
  return s;
}

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  // Levenshtein distance by the two-row dynamic programme (Wagner & Fischer 1974).
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> previous(b.size() + 1), current(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      current[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t substitute = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
        current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitute});
      }
      std::swap(previous, current);
    }
    return previous[b.size()];
  };
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  std::string best;
  std::size_t bestDistance = limit + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = distance(word, c);
    if (d < bestDistance) {
      bestDistance = d;
      best = c;
    }
  }
  return best;
}

MapReader::MapReader(const WorldNode& node, std::string context, Problems& problems)
    : node_(node), context_(std::move(context)), problems_(problems) {
  if (!node.isMap() && !node.isNull()) {
    problems_.add(node.where, context_ + ": expected a map of keys, got " + node.describe());
  }
}

const WorldNode* MapReader::get(const std::string& key) {
  known_.push_back(key);
  const WorldNode* value = node_.find(key);
  return value != nullptr && !value->isNull() ? value : nullptr;
}

const WorldNode* MapReader::require(const std::string& key) {
  const WorldNode* value = get(key);
  if (value == nullptr && (node_.isMap() || node_.isNull())) {
    problems_.add(node_.where, context_.empty()
                                   ? "missing required section '" + key + "'"
                                   : context_ + ": missing required key '" + key + "'");
  }
  return value;
}

std::string MapReader::path(const std::string& key) const {
  return context_.empty() ? key : context_ + "." + key;
}

void MapReader::finish() {
  if (finished_) return;
  finished_ = true;
  for (std::size_t k = 0; k < node_.keys.size(); ++k) {
    const std::string& key = node_.keys[k];
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string message =
        "unknown key '" + key + "'" + (context_.empty() ? std::string() : " in " + context_);
    const std::string guess = closestMatch(key, known_);
    if (!guess.empty()) {
      message += " (did you mean '" + guess + "'?)";
    } else {
      std::vector<std::string> sorted = known_;
      std::sort(sorted.begin(), sorted.end());
      sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
      message += " (known: " + joinList(sorted) + ")";
    }
    problems_.add(node_.keyLocations[k], message);
  }
}

MapReader::~MapReader() { finish(); }

namespace {

bool parseDouble(std::string text, double& out) {
  if (!text.empty() && text.front() == '+') text.erase(0, 1);
  const char* begin = text.data();
  const char* end = begin + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end && !text.empty();
}

}  // namespace

bool finiteNumber(const WorldNode& node, double& out) {
  double value = 0.0;
  if (!node.isScalar() || node.quoted || !parseDouble(node.scalar, value) || !std::isfinite(value))
    return false;
  out = value;
  return true;
}

bool readNumber(const WorldNode& node, const std::string& name, Problems& problems, double& out) {
  if (finiteNumber(node, out)) return true;
  double value = 0.0;
  if (!node.isScalar() || node.quoted || !parseDouble(node.scalar, value)) {
    problems.add(node.where, name + ": expected a number, got " + node.describe());
  } else {
    problems.add(node.where, name + ": must be a finite number, got " + node.scalar);
  }
  return false;
}

bool readInteger(const WorldNode& node, const std::string& name, Problems& problems, long& out) {
  long value = 0;
  bool ok = node.isScalar() && !node.quoted && !node.scalar.empty();
  if (ok) {
    const char* begin = node.scalar.data();
    const char* end = begin + node.scalar.size();
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    ok = ec == std::errc() && ptr == end;
  }
  if (!ok) {
    problems.add(node.where, name + ": expected a whole number, got " + node.describe());
    return false;
  }
  out = value;
  return true;
}

bool readBool(const WorldNode& node, const std::string& name, Problems& problems, bool& out) {
  if (node.isScalar() && !node.quoted) {
    const std::string& s = node.scalar;
    if (s == "true" || s == "True" || s == "TRUE") {
      out = true;
      return true;
    }
    if (s == "false" || s == "False" || s == "FALSE") {
      out = false;
      return true;
    }
  }
  problems.add(node.where, name + ": expected true or false, got " + node.describe());
  return false;
}

bool readString(const WorldNode& node, const std::string& name, Problems& problems,
                std::string& out) {
  if (!node.isScalar()) {
    problems.add(node.where, name + ": expected a name, got " + node.describe());
    return false;
  }
  out = node.scalar;
  return true;
}

bool readNumbers(const WorldNode& node, const std::string& name, Problems& problems,
                 std::vector<double>& out, int size) {
  if (!node.isSequence()) {
    const std::string expected =
        size >= 0 ? "a list of " + std::to_string(size) + " numbers" : "a list of numbers";
    problems.add(node.where, name + ": expected " + expected + ", got " + node.describe());
    return false;
  }
  if (size >= 0 && static_cast<int>(node.items.size()) != size) {
    problems.add(node.where, name + ": expected " + std::to_string(size) + " numbers, got " +
                                 std::to_string(node.items.size()));
    return false;
  }
  std::vector<double> values(node.items.size());
  bool ok = true;
  for (std::size_t k = 0; k < node.items.size(); ++k) {
    // The item's name is built only for its message.
    if (!finiteNumber(node.items[k], values[k])) {
      readNumber(node.items[k], name + "[" + std::to_string(k) + "]", problems, values[k]);
      ok = false;
    }
  }
  if (ok) out = std::move(values);
  return ok;
}

}  // namespace cosmos
