# The runtime component from an installed package (ctest entry runtime_only_install): installs
# the build into a scratch prefix, builds samples/runtime_only against it with find_package(animcurve
# COMPONENTS runtime) while glm, nlohmann_json, TinyGLTF, assimp and TBB cannot be found, runs it
# on a walk cycle baked by the command, and checks with nm and ldd that nothing of JSON, glTF,
# assimp, TBB or animcurve's channels and io is in the executable.
# Arguments: BUILD_DIR SOURCE_DIR CLI WORK_DIR CXX GENERATOR.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/samples/runtime_only -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_DISABLE_FIND_PACKAGE_glm=TRUE -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=TRUE
    -DCMAKE_DISABLE_FIND_PACKAGE_TinyGLTF=TRUE -DCMAKE_DISABLE_FIND_PACKAGE_assimp=TRUE
    -DCMAKE_DISABLE_FIND_PACKAGE_TBB=TRUE)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
set(exe ${WORK_DIR}/build/sample_runtime_only)

run(${CLI} bake ${SOURCE_DIR}/samples/walk_cycle.json -o ${WORK_DIR}/walk.acb)
run(${exe} ${WORK_DIR}/walk.acb)
set(sampled "${out}")
# The same header and frames as the command's eval of the baked file.
run(${CLI} eval --runtime ${WORK_DIR}/walk.acb)
set(evaluated "${out}")
string(REGEX MATCH "^[^\n]*" sampled_header "${sampled}")
string(REGEX MATCH "^[^\n]*" evaluated_header "${evaluated}")
if(NOT sampled_header STREQUAL evaluated_header OR NOT sampled_header MATCHES "^time,hips")
  message(FATAL_ERROR "header '${sampled_header}', eval prints '${evaluated_header}'")
endif()
string(REGEX MATCHALL "\n" sampled_lines "${sampled}")
string(REGEX MATCHALL "\n" evaluated_lines "${evaluated}")
list(LENGTH sampled_lines a)
list(LENGTH evaluated_lines b)
if(NOT a EQUAL b OR a LESS 3)
  message(FATAL_ERROR "${a} lines sampled, eval prints ${b}")
endif()

run(nm -C ${exe})
string(TOLOWER "${out}" symbols)
if(NOT symbols MATCHES "animcurve::sampler::load")
  message(FATAL_ERROR "nm finds no animcurve::Sampler::load in ${exe}")
endif()
foreach(forbidden nlohmann tinygltf assimp tbb "animcurve::channel" "animcurve::samplerbuilder"
        "animcurve::scene" "animcurve::load_" "animcurve::build_channels" "animcurve::evaluate")
  string(FIND "${symbols}" "${forbidden}" at)
  if(NOT at EQUAL -1)
    string(SUBSTRING "${symbols}" ${at} 120 context)
    message(FATAL_ERROR "${exe} links '${forbidden}': ${context}")
  endif()
endforeach()
run(ldd ${exe})
string(TOLOWER "${out}" libraries)
foreach(forbidden tbb tinygltf assimp nlohmann animcurve)
  if(libraries MATCHES "${forbidden}")
    message(FATAL_ERROR "${exe} loads ${forbidden}:\n${out}")
  endif()
endforeach()
message(STATUS "runtime-only sample: ${a} lines, no JSON, glTF, assimp, TBB, channels or io symbol")
