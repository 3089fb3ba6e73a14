// The replay page's HTML shell, generated at build time by app/output/replay_page/embed.mjs into
// replay_page_assets.cpp (build directory): replay.html with replay.css and the page script
// (replay.js bundled with three.js and OrbitControls by esbuild, minified, one classic script)
// inlined. Only compiled when Node.js and npm were found at configure time.
#pragma once

#include <string>

namespace cosmos::replay_page {

/// The page with two markers left for writeReplayHtml: @COSMOS_TITLE@ (HTML-escaped text) and
/// @COSMOS_DATA@ (the scene JSON, "</" escaped), each appearing once, before the script.
std::string htmlShell();

/// The three.js version embedded (from its package.json), e.g. "0.187.0".
const char* threeVersion();

}  // namespace cosmos::replay_page
