# The files `animcurve export` writes, checked by the Khronos glTF-Validator (the npm package
# gltf-validator in tests/gltf/node_modules, installed by scripts/setup) under Node.js: the walk
# cycle as .glb and .gltf, the tracks and robot arm samples and jumps.json, the animated files of
# assimp-testmodels (tests/data/assimp-corpus.txt), and the committed robot arm files (.gltf with
# its .bin, .glb, data URI), each with 0 errors and 0 warnings. Missing tools make the test fail
# with a message saying to run scripts/setup: it is never skipped.
find_program(ANIMCURVE_NODE node)
set(gltf_dir ${CMAKE_CURRENT_SOURCE_DIR})
if(ANIMCURVE_NODE)
  add_test(NAME gltf.validate
           COMMAND ${CMAKE_COMMAND} -DNODE=${ANIMCURVE_NODE} -DCLI=$<TARGET_FILE:animcurve_cli>
                   -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${gltf_dir}/validate.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME gltf.validate
           COMMAND ${CMAKE_COMMAND} "-DMESSAGE=node (Node.js) is not installed: run scripts/setup"
                   -P ${PROJECT_SOURCE_DIR}/tests/browser/fail.cmake)
endif()
set_tests_properties(gltf.validate PROPERTIES LABELS gltf TIMEOUT 300)
