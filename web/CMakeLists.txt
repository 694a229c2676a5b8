# web: the page `topomatch serve` answers at "/". Its files and the two three.js
# modules it imports (web/node_modules, installed from web/package-lock.json
# by `make setup`) are embedded in the executable by embed_assets.py, so the
# binary and the Docker image carry the page with nothing installed beside them.
set(three_build ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/three/build)
if(NOT EXISTS ${three_build}/three.module.js OR NOT EXISTS ${three_build}/three.core.js)
  message(FATAL_ERROR "web/node_modules/three is missing: run `make setup` (it runs npm ci in web/)")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

file(GLOB page_scripts CONFIGURE_DEPENDS js/*.js)
set(page_files index.html style.css favicon.svg)
set(pairs "/=${CMAKE_CURRENT_SOURCE_DIR}/index.html" "/style.css=${CMAKE_CURRENT_SOURCE_DIR}/style.css"
          "/favicon.svg=${CMAKE_CURRENT_SOURCE_DIR}/favicon.svg")
foreach(script ${page_scripts})
  get_filename_component(name ${script} NAME)
  list(APPEND pairs "/js/${name}=${script}")
endforeach()
foreach(module three.module.js three.core.js)
  list(APPEND pairs "/vendor/${module}=${three_build}/${module}")
endforeach()

set(generated ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(OUTPUT ${generated}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.py ${generated} ${pairs}
  DEPENDS embed_assets.py ${page_files} ${page_scripts} ${three_build}/three.module.js ${three_build}/three.core.js
  COMMENT "Embedding the web page (web/ and three.js)")
add_library(topomatch_web OBJECT ${generated})
target_include_directories(topomatch_web PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
target_link_libraries(topomatch_web PRIVATE topomatch_api)
