# The batch runner of `ersa study` (headless/cmd_study.cpp): study files, participant processes,
# scoring, summary, merge. The report step is study/report/make_report.py (Python, matplotlib).
file(GLOB ERSA_BATCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ersa_batch STATIC ${ERSA_BATCH_SOURCES})
# "batch/..." from the repository's study/; "study/pacu.hpp" from the repository root.
target_include_directories(ersa_batch PUBLIC ${CMAKE_SOURCE_DIR}/study ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(ersa_batch PUBLIC ersa_core ersa_config ersa_study ersa_operator nlohmann_json::nlohmann_json yaml-cpp)
