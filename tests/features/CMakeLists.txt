file(GLOB MOP_FEATURES_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
mop_add_test(features SOURCES ${MOP_FEATURES_TEST_SOURCES} DEPENDS mop::features)
target_include_directories(test_features PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(test_features PRIVATE mop::io mop::bench)  # bench_*_test.cpp
