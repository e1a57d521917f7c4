# Load and scale-out tests of the real pushmog-server (wrk, nginx): see soak.sh and scale_out.sh.
# RUN_SERIAL: they saturate the machine, and whatever ran beside them would be measured with them
# (and slowed by them).
set(PUSHMOG_SOAK_SECONDS 60 CACHE STRING "Seconds of saturating wrk load in the load_soak test")

if(TARGET pushmog-server)
  add_test(NAME load_soak
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/soak.sh $<TARGET_FILE:pushmog-server> $<TARGET_FILE:pushmog>
                   ${PUSHMOG_SOAK_SECONDS})
  # The soak, its 12 s ramp, and a minute and a half to spare for the set-up and the checks.
  math(EXPR pushmog_soak_timeout "${PUSHMOG_SOAK_SECONDS} + 12 + 90")
  set_tests_properties(load_soak PROPERTIES TIMEOUT ${pushmog_soak_timeout} LABELS load RUN_SERIAL TRUE)

  add_test(NAME load_scale_out
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scale_out.sh $<TARGET_FILE:pushmog-server> $<TARGET_FILE:pushmog>)
  set_tests_properties(load_scale_out PROPERTIES TIMEOUT 120 LABELS load RUN_SERIAL TRUE)
endif()
