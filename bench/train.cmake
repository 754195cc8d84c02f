# Training-mode benchmark: the server's step loop against real time, state message throughput.
if(TARGET ersa_train)
  add_executable(train_bench ${CMAKE_CURRENT_LIST_DIR}/train_bench.cpp)
  target_link_libraries(train_bench PRIVATE ersa_train)
endif()
