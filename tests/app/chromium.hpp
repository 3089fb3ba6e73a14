// Looking at a replay page as a person would, for the browser tests: headless Chromium (fresh
// profile, the flags of issue 7, software WebGL) renders a page at a time of the slider
// (`#t=SECONDS`), its DOM and a screenshot are read back, and the canvas is checked for content
// and change (PNG decoded with libpng). Also: the scene JSON embedded in a written page.
#pragma once

#include <gtest/gtest.h>
#include <png.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"

namespace cosmos::test {

/// The Chromium found when CMake ran (COSMOS_CHROMIUM), empty when none was.
inline std::string chromiumPath() { return COSMOS_CHROMIUM; }

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

inline Image readPng(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    ADD_FAILURE() << path << ": " << png.message;
    return {};
  }
  png.format = PNG_FORMAT_RGB;
  Image image{static_cast<int>(png.width), static_cast<int>(png.height), {}};
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    ADD_FAILURE() << path << ": " << png.message;
    return {};
  }
  return image;
}

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
};

/// Variance of the grey level inside r: 0 for a blank (one-colour) canvas.
inline double greyVariance(const Image& im, const Rect& r) {
  double sum = 0, sum2 = 0;
  long n = 0;
  for (int y = r.y; y < r.y + r.h && y < im.height; ++y)
    for (int x = r.x; x < r.x + r.w && x < im.width; ++x) {
      const unsigned char* p = &im.rgb[3 * (static_cast<std::size_t>(y) * im.width + x)];
      const double g = (p[0] + p[1] + p[2]) / 3.0;
      sum += g;
      sum2 += g * g;
      ++n;
    }
  return n ? sum2 / n - (sum / n) * (sum / n) : 0.0;
}

/// Fraction of the pixels inside r whose colour differs between a and b.
inline double changedFraction(const Image& a, const Image& b, const Rect& r) {
  long changed = 0, n = 0;
  for (int y = r.y; y < r.y + r.h && y < a.height && y < b.height; ++y)
    for (int x = r.x; x < r.x + r.w && x < a.width && x < b.width; ++x) {
      const std::size_t at = 3 * (static_cast<std::size_t>(y) * a.width + x);
      changed += a.rgb[at] != b.rgb[at] || a.rgb[at + 1] != b.rgb[at + 1] ||
                 a.rgb[at + 2] != b.rgb[at + 2];
      ++n;
    }
  return n ? static_cast<double>(changed) / n : 0.0;
}

struct BrowserRun {
  std::string out, err;
  double seconds = 0;
};

/// One headless Chromium with a fresh profile, the flags of the issue plus: software WebGL opted
/// into explicitly (no GPU here), logging of the page's console to stderr, and a time limit.
inline BrowserRun runChromium(const std::filesystem::path& dir, const std::string& name,
                              const std::string& action, const std::string& url) {
  const std::filesystem::path profile = dir / ("profile_" + name);
  std::filesystem::create_directories(profile);
  const std::filesystem::path out = dir / (name + ".out"), err = dir / (name + ".err");
  const std::string command =
      "timeout 120 '" + chromiumPath() +
      "' --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking"
      " --disable-component-update --disable-sync --enable-unsafe-swiftshader"
      " --hide-scrollbars --enable-logging=stderr --v=0 --window-size=1200,900"
      " --user-data-dir='" +
      profile.string() + "' " + action + " '" + url + "' > '" + out.string() + "' 2> '" +
      err.string() + "'";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  BrowserRun run{readText(out), readText(err),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
  EXPECT_EQ(status, 0) << command << "\n" << run.err;
  return run;
}

/// The page's console messages as Chromium logs them: `…:CONSOLE…] "TEXT", source: …`.
inline std::vector<std::string> consoleMessages(const std::string& err) {
  std::vector<std::string> messages;
  const std::regex line(R"re(:CONSOLE[^\]]*\] "(.*)", source: )re");
  std::istringstream in(err);
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (std::regex_search(l, m, line)) messages.push_back(m[1]);
  }
  return messages;
}

/// The first group of `pattern` in `dom`, empty when it does not match.
inline std::string attribute(const std::string& dom, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex(pattern))) return {};
  return m[1];
}

/// A page as shown at one time: its DOM after the script ran and a screenshot.
struct PageShot {
  double time = 0.0;
  std::string dom;
  Image image;
};

/// Renders `page` at `#t=time` (--dump-dom and --screenshot in one run) and checks what every
/// shot must show: no console errors (none caught by the page — uncaught errors, rejections,
/// console.error — and none logged by Chromium as uncaught), the page ready, and the time shown
/// within one 50 Hz view frame below `time`.
inline PageShot shootPage(const std::filesystem::path& dir, const std::filesystem::path& page,
                          double time) {
  std::ostringstream hash, name;
  hash << "#t=" << time;
  name << "t" << static_cast<int>(time * 10);
  const std::filesystem::path png = dir / (name.str() + ".png");
  const BrowserRun run =
      runChromium(dir, name.str(), "--dump-dom --screenshot='" + png.string() + "'",
                  std::string("file://").append(page.string()).append(hash.str()));
  std::cout << page.filename().string() << hash.str() << ": ready "
            << attribute(run.out, R"re(<html[^>]*data-load-ms="([0-9]+)")re")
            << " ms after navigation; Chromium start to exit " << run.seconds << " s\n";
  for (const std::string& m : consoleMessages(run.err))
    EXPECT_EQ(m.find("Uncaught"), std::string::npos) << m;
  EXPECT_EQ(attribute(run.out, R"re(<html[^>]*data-errors="([0-9]+)")re"), "0")
      << run.out.substr(0, 4000);
  EXPECT_EQ(attribute(run.out, R"re(<html[^>]*data-ready="([a-z]+)")re"), "true");
  const std::string shown = attribute(run.out, R"re(<html[^>]*data-time="([-0-9.e]+)")re");
  EXPECT_FALSE(shown.empty());
  if (!shown.empty()) {
    EXPECT_NEAR(std::stod(shown), time, 0.021);
  }
  return {time, run.out, readPng(png)};
}

/// Where the page says its 3-D canvas is (data-rect of #view-canvas).
inline Rect canvasRect(const std::string& dom) {
  const std::string rect = attribute(dom, R"re(id="view-canvas"[^>]*data-rect="([0-9,]+)")re");
  Rect r;
  EXPECT_EQ(std::sscanf(rect.c_str(), "%d,%d,%d,%d", &r.x, &r.y, &r.w, &r.h), 4) << rect;
  return r;
}

/// The scene JSON of a written replay page (the #replay-data element).
inline nlohmann::json replayData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"replay-data\">";
  const std::size_t begin = html.find(open);
  if (begin == std::string::npos) {
    ADD_FAILURE() << "no #replay-data in the page";
    return nullptr;
  }
  const std::size_t from = begin + open.size();
  return nlohmann::json::parse(html.substr(from, html.find("</script>", from) - from));
}

}  // namespace cosmos::test
