# The training mode: session logic without sockets (unit tests), then the real server and page in
# headless Chromium driven by Playwright (browser test; npm ci from the committed lockfile).
ersa_test_seconds(timeout_300 300)
ersa_test_seconds(timeout_600 600)
ersa_test_seconds(timeout_900 900)
ersa_test_seconds(timeout_1200 1200)
ersa_test_seconds(timeout_1800 1800)
add_executable(train_tests test_protocol.cpp test_hint_words.cpp test_pacer_tutorial.cpp test_train_session.cpp test_replay_session.cpp
                           test_page_messages.cpp test_live_replay.cpp)
target_link_libraries(train_tests PRIVATE ersa_train GTest::gtest_main)
target_compile_definitions(train_tests PRIVATE ERSA_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output/train")
gtest_discover_tests(train_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_900} ENVIRONMENT "LP_NUM_THREADS=1")

find_program(ERSA_NPM npm)
find_program(ERSA_NODE node)
set(ERSA_CHROMIUM /usr/bin/chromium)
set(_node_dir ${CMAKE_BINARY_DIR}/tests/train/node)
add_test(NAME train_browser_npm_ci
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/npm_ci.sh ${CMAKE_CURRENT_SOURCE_DIR}/node ${_node_dir})
set_tests_properties(train_browser_npm_ci PROPERTIES FIXTURES_SETUP train_node TIMEOUT ${timeout_600})
add_test(NAME train_browser
         COMMAND ${ERSA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
                 --ersa $<TARGET_FILE:ersa> --node-modules ${_node_dir}/node_modules --chromium ${ERSA_CHROMIUM}
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/dip_or_place.yaml
                 --golden ${CMAKE_CURRENT_SOURCE_DIR}/golden/initial_view.png
                 --schema ${CMAKE_SOURCE_DIR}/docs/schemas/page-messages.schema.json
                 --work ${CMAKE_BINARY_DIR}/tests/train/browser_out)
# A person's hand in real time: alone on the machine within ctest (a busy core makes the page's
# mouse events arrive late and the server drop its backlog, docs/training.md).
set_tests_properties(train_browser PROPERTIES FIXTURES_REQUIRED train_node TIMEOUT ${timeout_1200} RUN_SERIAL TRUE ENVIRONMENT "LP_NUM_THREADS=1")
# A scripted trainee teaches the dip case through the page, then Score (minutes: wall-clock paced).
add_test(NAME train_browser_dip
         COMMAND ${ERSA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_dip_test.mjs
                 --ersa $<TARGET_FILE:ersa> --node-modules ${_node_dir}/node_modules --chromium ${ERSA_CHROMIUM}
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/dip_or_place.yaml
                 --schema ${CMAKE_SOURCE_DIR}/docs/schemas/page-messages.schema.json
                 --work ${CMAKE_BINARY_DIR}/tests/train/browser_dip_out)
set_tests_properties(train_browser_dip PROPERTIES FIXTURES_REQUIRED train_node TIMEOUT ${timeout_1800} RUN_SERIAL TRUE ENVIRONMENT "LP_NUM_THREADS=1")
# What a first-time trainee sees at 1280x800 and 1920x1080: the hint, the newest feedback and the
# score in view without scrolling, the height readout, a too-small pin answered (screenshots kept).
add_test(NAME train_browser_view
         COMMAND ${ERSA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_view_test.mjs
                 --ersa $<TARGET_FILE:ersa> --node-modules ${_node_dir}/node_modules --chromium ${ERSA_CHROMIUM}
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/dip_or_place.yaml
                 --schema ${CMAKE_SOURCE_DIR}/docs/schemas/page-messages.schema.json
                 --work ${CMAKE_BINARY_DIR}/tests/train/browser_view_out)
set_tests_properties(train_browser_view PROPERTIES FIXTURES_REQUIRED train_node TIMEOUT ${timeout_1200} RUN_SERIAL TRUE ENVIRONMENT "LP_NUM_THREADS=1")
# The gesture interface in the page: keypad, reminders and tutorial follow system.interface; tap
# twice, wiggle and nod made through the page are heard as branch, variable and point.
add_test(NAME train_browser_gestures
         COMMAND ${ERSA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_gestures_test.mjs
                 --ersa $<TARGET_FILE:ersa> --node-modules ${_node_dir}/node_modules --chromium ${ERSA_CHROMIUM}
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/dip_or_place.yaml
                 --schema ${CMAKE_SOURCE_DIR}/docs/schemas/page-messages.schema.json
                 --work ${CMAKE_BINARY_DIR}/tests/train/browser_gestures_out)
set_tests_properties(train_browser_gestures PROPERTIES FIXTURES_REQUIRED train_node TIMEOUT ${timeout_900} RUN_SERIAL TRUE ENVIRONMENT "LP_NUM_THREADS=1")
# The server -> page messages: docs/schemas/page-messages.schema.json is what the declarations
# generate, a valid JSON Schema, every message is named in docs/training.md and handled by the page.
add_test(NAME train_page_schema COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/page_schema_test.sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR})
set_tests_properties(train_page_schema PROPERTIES TIMEOUT ${timeout_300})
add_test(NAME train_cli_bad_input
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:ersa> ${CMAKE_SOURCE_DIR}/scenarios/dip_or_place.yaml
                 ${CMAKE_BINARY_DIR}/tests/train/cli_out)
set_tests_properties(train_cli_bad_input PROPERTIES TIMEOUT ${timeout_300} ENVIRONMENT "LP_NUM_THREADS=1")
# A recorded run replayed in the page: ersa run --motion, ersa replay, seek/play/pause.
add_test(NAME train_browser_replay
         COMMAND ${ERSA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_replay_test.mjs
                 --ersa $<TARGET_FILE:ersa> --node-modules ${_node_dir}/node_modules --chromium ${ERSA_CHROMIUM}
                 --scenario ${CMAKE_SOURCE_DIR}/scenarios/dip_or_place.yaml
                 --program ${CMAKE_SOURCE_DIR}/scenarios/programs/dip_or_place.json
                 --schema ${CMAKE_SOURCE_DIR}/docs/schemas/page-messages.schema.json
                 --work ${CMAKE_BINARY_DIR}/tests/train/browser_replay_out)
set_tests_properties(train_browser_replay PROPERTIES FIXTURES_REQUIRED train_node TIMEOUT ${timeout_900} RUN_SERIAL TRUE ENVIRONMENT "LP_NUM_THREADS=1")
