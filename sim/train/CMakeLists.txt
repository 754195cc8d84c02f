# The training mode (docs/training.md): a person guides the simulated arm from a web page.
# ersa_train is the session logic (no sockets, unit-tested); ersa_train_server the HTTP/WebSocket
# plumbing on Boost.Beast (Debian libboost-dev, header-only).
add_library(ersa_train STATIC protocol.cpp pacer.cpp tutorial.cpp page_messages.cpp wrist_image.cpp train_session.cpp replay_session.cpp hint_words.cpp)
target_include_directories(ersa_train PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(ersa_train PUBLIC ersa_operator ersa_cell ersa_config yaml-cpp nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)

find_package(Boost 1.74 REQUIRED)
add_library(ersa_train_server STATIC server.cpp)
target_link_libraries(ersa_train_server PUBLIC ersa_train Boost::headers Threads::Threads)
