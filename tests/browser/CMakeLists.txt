# The page `animcurve view` writes and the editor `animcurve edit` serves, tested in headless Chromium (Debian's chromium) through
# puppeteer-core (tests/browser/node_modules, installed by scripts/setup). Missing tools make
# the test fail with a message saying to run scripts/setup: it is never skipped.
find_program(ANIMCURVE_NODE node)
set(ANIMCURVE_CHROMIUM /usr/bin/chromium CACHE FILEPATH "The Chromium the browser tests drive")
set(browser_dir ${CMAKE_CURRENT_SOURCE_DIR})
if(ANIMCURVE_NODE)
  add_test(NAME browser.view
           COMMAND ${ANIMCURVE_NODE} ${browser_dir}/view_test.mjs
                   --cli $<TARGET_FILE:animcurve_cli> --chromium ${ANIMCURVE_CHROMIUM}
                   --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The editor: the server on copies of samples, driven by real mouse and keyboard input.
  add_test(NAME browser.edit
           COMMAND ${ANIMCURVE_NODE} ${browser_dir}/edit_test.mjs
                   --cli $<TARGET_FILE:animcurve_cli> --chromium ${ANIMCURVE_CHROMIUM}
                   --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  foreach(name browser.view browser.edit)
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} "-DMESSAGE=node (Node.js) is not installed: run scripts/setup"
                     -P ${browser_dir}/fail.cmake)
  endforeach()
endif()
set_tests_properties(browser.view PROPERTIES LABELS browser TIMEOUT 300)
# Serial: it measures an edit's round trip and the frame rate while dragging.
set_tests_properties(browser.edit PROPERTIES LABELS browser TIMEOUT 600 RUN_SERIAL TRUE)
