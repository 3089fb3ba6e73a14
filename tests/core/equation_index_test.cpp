// The equation index doc/EQUATIONS.md against the code (issue 12): citations of the seed papers
// in one form, `khatib (27)`, `khatib (20-21)`, `nakanishi (74-79)`, `khatib (13, 16)`; every one
// listed in the index; every file the index names exists, names the paper and cites the
// equation; every function it names is in those files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = COSMOS_SOURCE_DIR;
const char* const kDirs[] = {"core", "collision", "fields", "planner", "app", "tests"};
const std::regex kCitation(R"(\b(khatib|nakanishi|mistry|abiko) \(([0-9][^)]*)\))");
const std::regex kGroup(R"(\(([0-9]+(?:-[0-9]+)?(?:, [0-9]+(?:-[0-9]+)?)*)\))");
const std::regex kList(R"([0-9]+(?:-[0-9]+)?(?:, [0-9]+(?:-[0-9]+)?)*)");
// Other forms: "eq. 27", "eqs. 13-14", "khatib 20-21", "nakanishi (46), (60)".
const std::regex kOtherForm(
    R"(\beqs?\.|\b(khatib|nakanishi|mistry|abiko) [0-9]|\b(khatib|nakanishi|mistry|abiko) \([0-9][^)]*\), \()");

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The equation numbers of "13-14, 27" → {13, 14, 27}.
std::set<int> numbers(const std::string& list) {
  std::set<int> out;
  std::istringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    const std::size_t dash = item.find('-');
    const int first = std::stoi(item.substr(0, dash));
    const int last = dash == std::string::npos ? first : std::stoi(item.substr(dash + 1));
    for (int n = first; n <= last; ++n) out.insert(n);
  }
  return out;
}

// Each line followed by the comment text of the next, so that a citation broken over two comment
// lines is seen whole; only matches starting on the line itself count.
struct SourceLine {
  std::string file;
  int number;
  std::string text;
  std::size_t length;
};

std::vector<SourceLine> sourceLines() {
  std::vector<SourceLine> out;
  for (const char* dir : kDirs) {
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".hpp" && ext != ".cpp" && ext != ".md") continue;
      if (entry.path().filename() == "equation_index_test.cpp") continue;  // holds the patterns
      const std::vector<std::string> text = lines(readFile(entry.path()));
      const std::string file = fs::relative(entry.path(), kRoot).string();
      for (std::size_t i = 0; i < text.size(); ++i) {
        std::string next = i + 1 < text.size() ? text[i + 1] : "";
        next.erase(0, next.find_first_not_of(" /!<"));
        out.push_back({file, static_cast<int>(i + 1), text[i] + " " + next, text[i].size()});
      }
    }
  }
  return out;
}

struct IndexRow {
  int line;
  std::string paper;
  std::set<int> equations;
  std::vector<std::string> files;
  std::vector<std::string> functions;
};

// The table rows "| paper (N…) | what | `file`, … | function, … |" of doc/EQUATIONS.md.
std::vector<IndexRow> indexRows() {
  std::vector<IndexRow> rows;
  const std::vector<std::string> text = lines(readFile(kRoot / "doc/EQUATIONS.md"));
  for (std::size_t i = 0; i < text.size(); ++i) {
    std::vector<std::string> cells;
    std::istringstream in(text[i]);
    for (std::string cell; std::getline(in, cell, '|');) cells.push_back(cell);
    std::smatch m;
    if (cells.size() < 5 || !std::regex_search(cells[1], m, kCitation)) continue;
    IndexRow row{static_cast<int>(i + 1), m[1], numbers(m[2]), {}, {}};
    const std::regex file("`([^`]+)`");
    for (auto it = std::sregex_iterator(cells[3].begin(), cells[3].end(), file);
         it != std::sregex_iterator(); ++it)
      row.files.push_back((*it)[1]);
    const std::regex function(R"(([A-Za-z_][A-Za-z_0-9:]*))");
    std::istringstream names(cells[4]);
    for (std::string name; std::getline(names, name, ',');)
      if (std::regex_search(name, m, function)) row.functions.push_back(m[1]);
    rows.push_back(row);
  }
  return rows;
}

TEST(EquationIndex, CitationsHaveOneForm) {
  for (const SourceLine& line : sourceLines()) {
    std::smatch m;
    if (std::regex_search(line.text, m, kOtherForm) &&
        static_cast<std::size_t>(m.position(0)) < line.length)
      ADD_FAILURE() << line.file << ":" << line.number << ": citation not in the form "
                    << "'paper (N)': " << line.text.substr(0, line.length);
  }
}

TEST(EquationIndex, EveryCitationIsIndexed) {
  std::map<std::string, std::set<int>> indexed;
  for (const IndexRow& row : indexRows())
    indexed[row.paper].insert(row.equations.begin(), row.equations.end());
  ASSERT_FALSE(indexed.empty()) << "doc/EQUATIONS.md: no table rows";
  for (const SourceLine& line : sourceLines()) {
    for (auto it = std::sregex_iterator(line.text.begin(), line.text.end(), kCitation);
         it != std::sregex_iterator(); ++it) {
      if (static_cast<std::size_t>(it->position(0)) >= line.length) continue;
      const std::string list = (*it)[2];
      if (!std::regex_match(list, kList)) continue;  // malformed: CitationsHaveOneForm's
      for (int n : numbers(list))
        EXPECT_TRUE(indexed[(*it)[1]].count(n))
            << line.file << ":" << line.number << ": " << (*it)[1] << " (" << n
            << ") is not in doc/EQUATIONS.md";
    }
  }
}

TEST(EquationIndex, IndexedFilesCiteTheirEquations) {
  for (const IndexRow& row : indexRows()) {
    const std::string where = "doc/EQUATIONS.md:" + std::to_string(row.line) + ": ";
    EXPECT_FALSE(row.files.empty()) << where << "no file";
    std::string all;
    for (const std::string& file : row.files) {
      const fs::path path = kRoot / file;
      if (!fs::is_regular_file(path)) {
        ADD_FAILURE() << where << file << " does not exist";
        continue;
      }
      const std::string text = readFile(path);
      all += text;
      std::string lower = text;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      EXPECT_NE(lower.find(row.paper), std::string::npos)
          << where << file << " never names " << row.paper;
      // A citation (N…) of one of the row's equations; bare (N) in a block naming the paper.
      bool cited = false;
      for (auto it = std::sregex_iterator(text.begin(), text.end(), kGroup);
           it != std::sregex_iterator() && !cited; ++it)
        for (int n : numbers((*it)[1])) cited = cited || row.equations.count(n) > 0;
      EXPECT_TRUE(cited) << where << file << " cites none of the row's equations";
    }
    for (const std::string& function : row.functions) {
      const std::string name = function.substr(function.rfind(':') + 1);
      EXPECT_NE(all.find(name), std::string::npos)
          << where << function << " is in none of the row's files";
    }
  }
}

}  // namespace
