# The page at GET / in Debian's headless Chromium (packages chromium and chromium-driver), driven
# over the W3C WebDriver protocol by a standard-library Python test against the real
# pushmog-server. Screenshots are kept in the build tree as artefacts. Without Chromium the test
# fails, naming the packages: CI installs them (scripts/debian-packages.txt). RUN_SERIAL: Chromium
# takes a core and more, and an end-to-end cell run beside it once logged a fault it does not log alone.
if(TARGET pushmog-server AND TARGET pushmog)
  find_program(PUSHMOG_CHROMIUM NAMES chromium PATHS /usr/bin)
  find_program(PUSHMOG_CHROMEDRIVER NAMES chromedriver PATHS /usr/bin)
  add_test(NAME browser_page COMMAND ${PUSHMOG_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/page_test.py --verbose)
  set_tests_properties(browser_page PROPERTIES
    LABELS browser
    TIMEOUT 600
    RUN_SERIAL TRUE
    ENVIRONMENT "PYTHONPYCACHEPREFIX=${CMAKE_CURRENT_BINARY_DIR}/pycache;PUSHMOG_SERVER=$<TARGET_FILE:pushmog-server>;PUSHMOG_CLI=$<TARGET_FILE:pushmog>;PUSHMOG_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data;PUSHMOG_CHROMIUM=${PUSHMOG_CHROMIUM};PUSHMOG_CHROMEDRIVER=${PUSHMOG_CHROMEDRIVER};PUSHMOG_BROWSER_ARTIFACTS=${CMAKE_BINARY_DIR}/artifacts/browser")
endif()
