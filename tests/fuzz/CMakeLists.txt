# libFuzzer targets over the request path (clang only; PUSHMOG_BUILD_FUZZERS). See README.md.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PUSHMOG_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++-14")
endif()

# libFuzzer steers by the coverage of the code under test, not of the target alone: the
# libraries a request goes through carry its instrumentation (the rest of the build does not
# pay for it).
foreach(pushmog_fuzzed IN ITEMS pushmog_geometry_exact pushmog_planner pushmog_perception pushmog_drawing pushmog_api
                               pushmog_server)
  target_compile_options(${pushmog_fuzzed} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

add_executable(request_fuzz request_fuzz.cpp)
target_compile_options(request_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(request_fuzz PRIVATE -fsanitize=fuzzer)
# The routes' functions are the server's own, declared in its private headers.
target_include_directories(request_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
target_link_libraries(request_fuzz PRIVATE pushmog_server pushmog_sim_camera PkgConfig::HTTPLIB)

# Every seed once under the sanitizers (scripts/sanitize.sh fuzzes for longer). -runs=0 only
# replays: nothing is written into the corpus.
add_test(NAME request_fuzz_corpus
         COMMAND request_fuzz -runs=0 -timeout=10 -rss_limit_mb=2048
                 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(request_fuzz_corpus PROPERTIES LABELS fuzz TIMEOUT 300)
