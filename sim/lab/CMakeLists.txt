# `ersa lab` and `ersa questionnaire` (docs/lab.md): questionnaires as data files and their
# scoring, the study protocol file, and the lab session that runs a protocol around the training
# session (consent to thank-you, the researcher's console). No sockets here but the server's.
add_library(ersa_lab STATIC questionnaire.cpp protocol_file.cpp lab_messages.cpp lab_session.cpp)
target_include_directories(ersa_lab PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(ersa_lab PUBLIC ersa_train ersa_core ersa_config yaml-cpp nlohmann_json::nlohmann_json)
