# The page `animcurve view` writes, tested in headless Chromium (Debian's chromium) through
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
else()
  add_test(NAME browser.view
           COMMAND ${CMAKE_COMMAND} "-DMESSAGE=node (Node.js) is not installed: run scripts/setup"
                   -P ${browser_dir}/fail.cmake)
endif()
set_tests_properties(browser.view PROPERTIES LABELS browser TIMEOUT 300)
