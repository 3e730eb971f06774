# animcurve_plot: pictures of channels: the SVG plot and the interactive HTML view.
# Not part of the runtime: a program that only samples curves does not link it.
animcurve_library(animcurve_plot DEPS animcurve_channels)

# The HTML view's page (plot/src/view/page.*) compiled in as string literals.
set(view_page_files ${CMAKE_CURRENT_SOURCE_DIR}/src/view/page.html
    ${CMAKE_CURRENT_SOURCE_DIR}/src/view/page.css ${CMAKE_CURRENT_SOURCE_DIR}/src/view/page.js
    ${CMAKE_CURRENT_SOURCE_DIR}/src/view/edit.js)
string(REPLACE ";" "|" view_page_list "${view_page_files}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp
          "-DFILES=${view_page_list}" -P ${CMAKE_CURRENT_SOURCE_DIR}/src/view/embed.cmake
  DEPENDS ${view_page_files} ${CMAKE_CURRENT_SOURCE_DIR}/src/view/embed.cmake
  COMMENT "Embedding the view's page" VERBATIM)
target_sources(animcurve_plot PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp)
