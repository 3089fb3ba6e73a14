#include "app/output/json_file.hpp"

#include <fstream>

#include "core/error.hpp"

namespace cosmos {

nlohmann::json readJsonFile(const std::string& path, const std::string& openHint,
                            const std::string& parseHint) {
  std::ifstream in(path);
  if (!in) throw LoadError(path, 0, "", "cannot open file", openHint);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw LoadError(path, 0, "", std::string("malformed JSON: ") + e.what(), parseHint);
  }
}

}  // namespace cosmos
