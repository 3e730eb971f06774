# The animcurve command: eval, check, plot, view.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(animcurve_cli ${cli_sources})
set_target_properties(animcurve_cli PROPERTIES OUTPUT_NAME animcurve)
target_link_libraries(animcurve_cli PRIVATE animcurve::animcurve animcurve::animcurve_plot CLI11::CLI11
                      animcurve_warnings)
target_compile_definitions(animcurve_cli PRIVATE ANIMCURVE_VERSION="${PROJECT_VERSION}")
install(TARGETS animcurve_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
