#include "app/output/atomic_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>

#include "core/error.hpp"

namespace cosmos {

namespace {

namespace fs = std::filesystem;

constexpr const char* kTemporaryMark = ".tmp-cosmos";

// Whether process `pid` still runs (kill with signal 0 only checks; EPERM: it runs as another
// user).
bool processRuns(long pid) {
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

// The pid of a temporary's writer from its name (`….tmp-cosmos-PID`); 0 when the name has none
// (temporaries of earlier versions, always stale).
long writerOf(const std::string& name) {
  const std::size_t at = name.rfind(kTemporaryMark);
  const std::string rest = name.substr(at + std::strlen(kTemporaryMark));
  if (rest.size() < 2 || rest[0] != '-') return 0;
  long pid = 0;
  for (std::size_t k = 1; k < rest.size(); ++k) {
    if (rest[k] < '0' || rest[k] > '9' || pid > 1'000'000'000L) return 0;
    pid = pid * 10 + (rest[k] - '0');
  }
  return pid;
}

// Removes the temporaries in `folder` left by processes that no longer run, once per folder.
void removeStaleTemporaries(const fs::path& folder) {
  static std::mutex mutex;
  static std::set<std::string> swept;
  const std::lock_guard<std::mutex> lock(mutex);
  std::error_code ec;
  const std::string key = fs::weakly_canonical(folder.empty() ? "." : folder, ec).string();
  if (!swept.insert(key).second) return;
  for (fs::directory_iterator it(folder.empty() ? "." : folder, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.find(kTemporaryMark) == std::string::npos || !it->is_regular_file(ec)) continue;
    if (!processRuns(writerOf(name))) fs::remove(it->path(), ec);
  }
}

fs::path temporaryFor(const fs::path& target) {
  fs::path tmp = target;
  tmp += std::string(kTemporaryMark) + "-" + std::to_string(::getpid());
  return tmp;
}

// Writes `text` to the temporary of `path`; removes it and throws LoadError on failure.
fs::path writeTemporary(const std::string& path, const std::string& text) {
  const fs::path target(path);
  removeStaleTemporaries(target.parent_path());
  const fs::path tmp = temporaryFor(target);
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) throw LoadError(path, 0, "", std::string("cannot write: ") + std::strerror(errno));
  out << text;
  out.flush();
  if (!out) {
    out.close();
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw LoadError(path, 0, "", "write failed (disk full?)");
  }
  return tmp;
}

void renameInto(const fs::path& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw LoadError(path, 0, "", "cannot replace the file: " + ec.message());
  }
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& text) {
  renameInto(writeTemporary(path, text), path);
}

void writeFileSetAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<fs::path> temporaries;
  try {
    for (const auto& [path, text] : files) temporaries.push_back(writeTemporary(path, text));
    if (files.empty()) return;
    std::error_code ec;
    fs::remove(files.front().first, ec);
    for (std::size_t k = 1; k < files.size(); ++k) renameInto(temporaries[k], files[k].first);
    renameInto(temporaries.front(), files.front().first);
  } catch (...) {
    std::error_code ignored;
    for (const fs::path& tmp : temporaries) fs::remove(tmp, ignored);
    throw;
  }
}

}  // namespace cosmos
