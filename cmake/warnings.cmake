# animcurve_warnings: the warning and sanitizer flags every target of the project uses.
# It is an INTERFACE target so the flags follow our own targets, never a consumer's.
add_library(animcurve_warnings INTERFACE)
target_compile_options(animcurve_warnings INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic>
  $<$<AND:$<BOOL:${ANIMCURVE_WERROR}>,$<BUILD_INTERFACE:1>>:-Werror>
  # GCC 12 at -O3 reports -Wrestrict inside libstdc++'s own std::string operator+ (GCC bug
  # 105329, a false positive on code that has no overlapping copy): keep it from failing -Werror.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

if(ANIMCURVE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(ANIMCURVE_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Adds a library for one top-level folder: NAME from FOLDER/src/*.cpp, public headers in
# FOLDER/include/animcurve/FOLDER/.
function(animcurve_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(NOT sources)
    # A folder still without sources (work in progress) stays a valid, empty library.
    set(sources ${CMAKE_CURRENT_BINARY_DIR}/${name}_empty.cpp)
    file(WRITE ${sources} "// no sources yet\n")
  endif()
  add_library(${name} ${sources})
  add_library(animcurve::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:animcurve_warnings>)
  target_compile_features(${name} PUBLIC cxx_std_20)
endfunction()
