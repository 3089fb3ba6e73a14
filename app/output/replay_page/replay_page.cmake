# The replay page (included from app/CMakeLists.txt after cosmos_app is defined).
#
# With Node.js and npm: `npm ci` installs the versions pinned in package-lock.json (three.js, and
# esbuild as a build tool) into the build directory, esbuild bundles replay.js with three.js and
# OrbitControls into one minified classic script, and embed.mjs turns replay.html + replay.css +
# that bundle into replay_page_assets.cpp, compiled into cosmos_app: the binary writes
# self-contained pages and needs nothing at run time. Without them the rest still builds, and
# writeReplayHtml reports that the page is not available.
set(COSMOS_REPLAY_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/output/replay_page)
set(COSMOS_REPLAY_BUILD ${CMAKE_CURRENT_BINARY_DIR}/replay_page)

target_sources(cosmos_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/output/replay.cpp)
target_link_libraries(cosmos_app PUBLIC cosmos_collision)

option(COSMOS_REPLAY_PAGE "Embed the browser replay page (needs Node.js and npm to build)" ON)
find_program(COSMOS_NODE node)
find_program(COSMOS_NPM npm)
if(COSMOS_REPLAY_PAGE AND COSMOS_NODE AND COSMOS_NPM)
  set(COSMOS_REPLAY_STAMP ${COSMOS_REPLAY_BUILD}/node_modules/.package-lock.json)
  set(COSMOS_REPLAY_BUNDLE ${COSMOS_REPLAY_BUILD}/replay.bundle.js)
  set(COSMOS_REPLAY_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/replay_page_assets.cpp)
  # --ignore-scripts: nothing needs an install script (esbuild finds its platform binary, an
  # optional dependency in the lockfile, by itself). --prefer-offline: the npm cache is enough
  # when it holds the pinned versions.
  add_custom_command(
    OUTPUT ${COSMOS_REPLAY_STAMP}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${COSMOS_REPLAY_BUILD}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${COSMOS_REPLAY_SOURCE}/package.json
            ${COSMOS_REPLAY_SOURCE}/package-lock.json ${COSMOS_REPLAY_BUILD}
    COMMAND ${CMAKE_COMMAND} -E chdir ${COSMOS_REPLAY_BUILD} ${COSMOS_NPM} ci --prefer-offline
            --ignore-scripts --no-audit --no-fund --loglevel=error
    DEPENDS ${COSMOS_REPLAY_SOURCE}/package.json ${COSMOS_REPLAY_SOURCE}/package-lock.json
    COMMENT "Installing the replay page's pinned npm packages (npm ci)"
    VERBATIM)
  # The page script is copied beside node_modules so that esbuild resolves 'three' there.
  add_custom_command(
    OUTPUT ${COSMOS_REPLAY_BUNDLE}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${COSMOS_REPLAY_SOURCE}/replay.js
            ${COSMOS_REPLAY_SOURCE}/forces.js ${COSMOS_REPLAY_BUILD}
    COMMAND ${COSMOS_REPLAY_BUILD}/node_modules/.bin/esbuild
            ${COSMOS_REPLAY_BUILD}/replay.js --bundle --format=iife --minify --target=es2020
            --legal-comments=inline --log-level=warning --outfile=${COSMOS_REPLAY_BUNDLE}
    DEPENDS ${COSMOS_REPLAY_STAMP} ${COSMOS_REPLAY_SOURCE}/replay.js
            ${COSMOS_REPLAY_SOURCE}/forces.js
    COMMENT "Bundling the replay page script with three.js (esbuild)"
    VERBATIM)
  add_custom_command(
    OUTPUT ${COSMOS_REPLAY_ASSETS}
    COMMAND ${COSMOS_NODE} ${COSMOS_REPLAY_SOURCE}/embed.mjs ${COSMOS_REPLAY_SOURCE}/replay.html
            ${COSMOS_REPLAY_SOURCE}/replay.css ${COSMOS_REPLAY_BUNDLE}
            ${COSMOS_REPLAY_BUILD}/node_modules/three/package.json ${COSMOS_REPLAY_ASSETS}
    DEPENDS ${COSMOS_REPLAY_BUNDLE} ${COSMOS_REPLAY_SOURCE}/embed.mjs
            ${COSMOS_REPLAY_SOURCE}/replay.html ${COSMOS_REPLAY_SOURCE}/replay.css
    COMMENT "Embedding the replay page into replay_page_assets.cpp"
    VERBATIM)
  target_sources(cosmos_app PRIVATE ${COSMOS_REPLAY_ASSETS})
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/output/replay.cpp PROPERTIES
                              COMPILE_DEFINITIONS COSMOS_HAVE_REPLAY_PAGE)
  set(COSMOS_HAVE_REPLAY_PAGE ON CACHE INTERNAL "the replay page is embedded (tests/)")
  message(STATUS "Replay page: embedded (built with ${COSMOS_NODE} and ${COSMOS_NPM})")
else()
  set(COSMOS_HAVE_REPLAY_PAGE OFF CACHE INTERNAL "the replay page is embedded (tests/)")
  if(NOT COSMOS_REPLAY_PAGE)
    message(STATUS "Replay page: disabled by COSMOS_REPLAY_PAGE=OFF")
  else()
    message(STATUS "Replay page: disabled, Node.js or npm not found (install the Debian packages "
                   "nodejs and npm, then run cmake again) — cosmos builds without --html")
  endif()
endif()
