# The live scope (obsctl log --scope) and its offline twin (obsctl plot): the page, its data
# and the HTTP server. The page's own code is compiled in; Chart.js is Debian's
# libjs-chart.js, read from its installed path (chart_js.hpp).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(page_sources)
foreach(asset scope.html scope.js)
  string(MAKE_C_IDENTIFIER "k_${asset}" name)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/page_${name}.cpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/page/${asset} -DOUT=${out} -DNAME=${name}
            -DNAMESPACE=obsctl::scope::assets -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS page/${asset} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    COMMENT "Embedding the scope's ${asset}")
  list(APPEND page_sources ${out})
endforeach()
obsctl_module(obsctl_scope
  SOURCES scope_feed.cpp bind_policy.cpp page_data.cpp page.cpp scope_server.cpp scope_session.cpp offline_page.cpp ${page_sources}
  DEPS obsctl_log obsctl_trajectory obsctl_util obsctl_spec)
target_link_libraries(obsctl_scope PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
