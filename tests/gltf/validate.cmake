# gltf.validate: exports samples and the animated files of assimp-testmodels with `animcurve
# export` and validates every file, and the committed robot arm samples, with validate.mjs
# (0 errors, 0 warnings). The validator itself must refuse a broken file, so a validator that
# checks nothing cannot pass the test.
# cmake -DNODE=... -DCLI=... -DSOURCE=... -DOUT=... -P validate.cmake
set(validate ${SOURCE}/tests/gltf/validate.mjs)
if(NOT EXISTS ${SOURCE}/tests/gltf/node_modules/gltf-validator)
  message(FATAL_ERROR "tests/gltf/node_modules/gltf-validator is missing: run scripts/setup")
endif()

set(files)
# The samples, and tests/gltf/jumps.json (STEP and LINEAR exact, jumps, easing, a dual-valued
# Euler key); robot_arm.glb exports its STEP, LINEAR and CUBICSPLINE samplers exactly.
foreach(job "samples/walk_cycle.json;walk_cycle.glb" "samples/walk_cycle.json;walk_cycle.gltf"
            "samples/tracks.json;tracks.glb" "samples/tracks.json;tracks.gltf"
            "samples/robot_arm.glb;robot_arm.gltf" "tests/gltf/jumps.json;jumps.glb")
  list(GET job 0 scene)
  list(GET job 1 out)
  if(NOT EXISTS ${SOURCE}/${scene})
    message(FATAL_ERROR "${scene} is missing")
  endif()
  file(REMOVE ${OUT}/${out})
  execute_process(COMMAND ${CLI} export ${SOURCE}/${scene} -o ${OUT}/${out}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE report ERROR_VARIABLE errors)
  message(STATUS "animcurve export ${scene} -o ${out}:\n${report}${errors}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "animcurve export ${scene} failed with ${rc}")
  endif()
  list(APPEND files ${OUT}/${out})
endforeach()

# The animated files of assimp-testmodels (tests/data/assimp-corpus.txt) that export: each as
# .glb; a file whose export is refused must exit 2 with the listed reason.
set(models /usr/share/assimp/models)
file(STRINGS ${SOURCE}/tests/data/assimp-corpus.txt corpus REGEX "^[^#].* \\| ")
file(REMOVE_RECURSE ${OUT}/assimp)
file(MAKE_DIRECTORY ${OUT}/assimp)
set(exported 0)
foreach(line IN LISTS corpus)
  string(REGEX MATCH "^(.*) \\| (.*) \\| (.*)$" parsed "${line}")
  set(model "${CMAKE_MATCH_1}")
  set(export_outcome "${CMAKE_MATCH_3}")
  if(export_outcome STREQUAL "-")
    continue()
  endif()
  string(REGEX REPLACE "[^A-Za-z0-9_.-]" "_" out "${model}")
  execute_process(COMMAND ${CLI} export ${models}/${model} -o ${OUT}/assimp/${out}.glb
                  RESULT_VARIABLE rc OUTPUT_VARIABLE report ERROR_VARIABLE errors)
  if(export_outcome STREQUAL "ok")
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "animcurve export ${model} failed with ${rc}:\n${errors}")
    endif()
    list(APPEND files ${OUT}/assimp/${out}.glb)
    math(EXPR exported "${exported} + 1")
  else()
    string(REGEX REPLACE "^refused: " "" reason "${export_outcome}")
    string(FIND "${errors}" "${reason}" at)
    if(NOT rc EQUAL 2 OR at EQUAL -1)
      message(FATAL_ERROR "animcurve export ${model}: exit ${rc}, expected 2 with '${reason}':\n${errors}")
    endif()
  endif()
endforeach()
if(exported LESS 50)
  message(FATAL_ERROR "only ${exported} files of tests/data/assimp-corpus.txt exported")
endif()
message(STATUS "exported ${exported} files of assimp-testmodels")

# The committed glTF files as they are: the robot arm as .gltf with its .bin, as .glb, and
# with its buffer a data URI.
list(APPEND files ${SOURCE}/samples/robot_arm.gltf ${SOURCE}/samples/robot_arm.glb
                  ${SOURCE}/tests/data/gltf/robot_arm_embedded.gltf)

execute_process(COMMAND ${NODE} ${validate} ${files} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the glTF-Validator found errors or warnings (exit ${rc})")
endif()

# A file the validator must refuse: two channels animate one node's translation.
execute_process(COMMAND ${NODE} ${validate} ${SOURCE}/tests/data/bad-gltf/duplicate_target.gltf
                RESULT_VARIABLE rc OUTPUT_VARIABLE shown)
message(STATUS "a broken file, which must fail: ${shown}")
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "validate.mjs accepted tests/data/bad-gltf/duplicate_target.gltf (exit ${rc})")
endif()
