# The animcurve command: eval, check, plot, view. Everything but main() is the static library
# animcurve_command, which the tests and the command-line fuzz target also link.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(animcurve_command STATIC ${cli_sources})
target_include_directories(animcurve_command PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(animcurve_command PUBLIC animcurve::animcurve animcurve::animcurve_plot
                      CLI11::CLI11 PRIVATE animcurve_warnings)
# The editor's local server: cpp-httplib, a compiled library found through pkg-config only
# (Debian's libcpp-httplib-dev); its Cflags say how it was built (OpenSSL, zlib, brotli).
find_package(PkgConfig REQUIRED)
pkg_check_modules(cpp_httplib REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(animcurve_command PRIVATE PkgConfig::cpp_httplib nlohmann_json::nlohmann_json)
target_compile_definitions(animcurve_command PRIVATE ANIMCURVE_VERSION="${PROJECT_VERSION}")
add_executable(animcurve_cli src/main.cpp)
set_target_properties(animcurve_cli PROPERTIES OUTPUT_NAME animcurve)
target_link_libraries(animcurve_cli PRIVATE animcurve_command animcurve_warnings)
install(TARGETS animcurve_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
