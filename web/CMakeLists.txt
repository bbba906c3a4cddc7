# The page template of `acuav replay` (docs/replay.md): web/replay/ bundled with three.js by
# esbuild into ${PROJECT_BINARY_DIR}/replay/replay_template.html, where the acuav program finds it
# (<dir of acuav>/replay/). `npm ci` installs the pinned packages (package-lock.json) into
# ${CMAKE_CURRENT_BINARY_DIR}/replay/node_modules, never into the source tree; it needs the npm
# registry once (then npm's cache). scripts/test_browser.sh reuses those node_modules.
find_program(ACUAV_NODE_EXECUTABLE node)
find_program(ACUAV_NPM_EXECUTABLE npm)
if(NOT ACUAV_NODE_EXECUTABLE OR NOT ACUAV_NPM_EXECUTABLE)
  message(STATUS "acuav: node or npm not found: the replay page is not built (`acuav replay` will say so)")
  return()
endif()

set(_src ${CMAKE_CURRENT_SOURCE_DIR}/replay)
set(_npm_dir ${CMAKE_CURRENT_BINARY_DIR}/replay)
set(_stamp ${_npm_dir}/node_modules/.package-lock.json)  # written by npm ci
set(ACUAV_REPLAY_TEMPLATE ${PROJECT_BINARY_DIR}/replay/replay_template.html)
set(ACUAV_REPLAY_TEMPLATE ${ACUAV_REPLAY_TEMPLATE} PARENT_SCOPE)
set(ACUAV_REPLAY_NODE_MODULES ${_npm_dir}/node_modules PARENT_SCOPE)

add_custom_command(OUTPUT ${_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_npm_dir}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_src}/package.json ${_src}/package-lock.json ${_npm_dir}
  COMMAND ${ACUAV_NPM_EXECUTABLE} ci --no-audit --no-fund --loglevel=error --prefix ${_npm_dir}
  DEPENDS ${_src}/package.json ${_src}/package-lock.json
  COMMENT "npm ci (web/replay: three, esbuild, puppeteer-core)"
  VERBATIM)

file(GLOB _replay_js CONFIGURE_DEPENDS ${_src}/src/*.js)
add_custom_command(OUTPUT ${ACUAV_REPLAY_TEMPLATE}
  COMMAND ${ACUAV_NODE_EXECUTABLE} ${_src}/build.mjs --out ${ACUAV_REPLAY_TEMPLATE}
          --modules ${_npm_dir}/node_modules
  DEPENDS ${_stamp} ${_src}/build.mjs ${_src}/template.html ${_replay_js}
  COMMENT "esbuild: the replay page template"
  VERBATIM)
add_custom_target(acuav_replay_page ALL DEPENDS ${ACUAV_REPLAY_TEMPLATE})
# Building the acuav program builds its page template too, so that a built `acuav` can always
# `replay` and no second target has to be known (`acuav --version` says where it found it).
if(TARGET acuav_cli)
  add_dependencies(acuav_cli acuav_replay_page)
endif()
# OPTIONAL: an install from a build without node and npm still succeeds.
install(FILES ${ACUAV_REPLAY_TEMPLATE} DESTINATION ${CMAKE_INSTALL_DATADIR}/acuav/replay OPTIONAL)
