# web: the page `topomatch serve` answers at "/". Its files and the two three.js
# modules it imports (web/node_modules, installed from web/package-lock.json
# by `make setup`) are embedded in the executable by embed_assets.py, so the
# binary and the Docker image carry the page with nothing installed beside them.
#
# Without web/node_modules (npm never ran) the server still builds, with a
# page at "/" that says how to get the real one; the glob below notices when
# `make setup` has installed three.js and configures again.
# TOPOMATCH_REQUIRE_WEB=ON (the Docker image) makes that an error instead.
option(TOPOMATCH_REQUIRE_WEB "Fail when web/node_modules/three is missing instead of serving a placeholder page" OFF)
set(three_build ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/three/build)
file(GLOB three_modules CONFIGURE_DEPENDS ${three_build}/three.module.js ${three_build}/three.core.js)
list(LENGTH three_modules three_found)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(page_files style.css favicon.svg)
set(pairs "/style.css=${CMAKE_CURRENT_SOURCE_DIR}/style.css" "/favicon.svg=${CMAKE_CURRENT_SOURCE_DIR}/favicon.svg")
if(three_found EQUAL 2)
  file(GLOB page_scripts CONFIGURE_DEPENDS js/*.js)
  list(APPEND page_files index.html ${page_scripts})
  list(APPEND pairs "/=${CMAKE_CURRENT_SOURCE_DIR}/index.html")
  foreach(script ${page_scripts})
    get_filename_component(name ${script} NAME)
    list(APPEND pairs "/js/${name}=${script}")
  endforeach()
  foreach(module ${three_modules})
    get_filename_component(name ${module} NAME)
    list(APPEND pairs "/vendor/${name}=${module}")
  endforeach()
elseif(TOPOMATCH_REQUIRE_WEB)
  message(FATAL_ERROR "web/node_modules/three is missing: run `make setup` (it runs npm ci in web/)")
else()
  message(WARNING "web/node_modules/three is missing: `topomatch serve` will answer a page that says to run "
                  "`make setup`; the JSON API is unaffected")
  list(APPEND page_files unbuilt.html)
  list(APPEND pairs "/=${CMAKE_CURRENT_SOURCE_DIR}/unbuilt.html")
endif()

set(generated ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(OUTPUT ${generated}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.py ${generated} ${pairs}
  DEPENDS embed_assets.py ${page_files} ${three_modules}
  COMMENT "Embedding the web page (web/ and three.js)")
add_library(topomatch_web OBJECT ${generated})
target_include_directories(topomatch_web PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
target_link_libraries(topomatch_web PRIVATE topomatch_api)
